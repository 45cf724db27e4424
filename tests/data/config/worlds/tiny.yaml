# a minimal world in a worlds/ folder: `asaa config check` infers the kind
name: tiny
bounds: {min: [0.0, 0.0], max: [4.0, 4.0]}
