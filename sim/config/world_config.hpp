#pragma once
// The schema of a world file (worlds/*.yaml): static geometry, pedestrian
// groups, lighting. Loaded through the project's strict YAML archive.

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/serialize.hpp"

namespace asaa::sim {

/// Bounds of scale (docs/ARCHITECTURE.md, "The configuration's life"): no primitive
/// larger than 1 km, at most 1000 pedestrians alive at once in a world
/// (the social-force step is quadratic in them: 1000 run at about 0.2x real time).
inline constexpr double kMaxObjectSize_m = 1000.0;
inline constexpr int kMaxPedestrians = 1000;

enum class ObjectType { kBox, kCylinder };
constexpr std::array<const char*, 2> EnumNames(ObjectType) { return {"box", "cylinder"}; }

/// One static primitive. Boxes and cylinders stand on their centre `position`.
struct ObjectConfig {
  ObjectType type = ObjectType::kBox;
  std::string name;                       // optional label, for messages
  Eigen::Vector3d position{0.0, 0.0, 0.5};  // centre of the primitive in W (m)
  double yaw_deg = 0.0;                   // rotation about z (deg)
  Eigen::Vector3d size{1.0, 1.0, 1.0};    // box: full extents x, y, z (m)
  double radius = 0.2;                    // cylinder radius (m)
  double height = 1.0;                    // cylinder height (m)
  Eigen::Vector3d color{0.6, 0.6, 0.6};   // RGB in [0, 1]
  int texture = 0;                        // texture id for the stereo mode (0: plain)

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("type", &type, Check().Required());
    a->Visit("name", &name);
    a->Visit("position", &position, Check().In(-1e4, 1e4).Required());
    a->Visit("yaw_deg", &yaw_deg, Check().In(-360.0, 360.0));
    a->Visit("size", &size, Check().Positive().AtMost(kMaxObjectSize_m));
    a->Visit("radius", &radius, Check().Positive().AtMost(kMaxObjectSize_m));
    a->Visit("height", &height, Check().Positive().AtMost(kMaxObjectSize_m));
    a->Visit("color", &color, Check().In(0.0, 1.0));
    a->Visit("texture", &texture, Check().In(0, 15));
  }
};

/// An axis-aligned rectangle on the ground (m).
struct RegionConfig {
  Eigen::Vector2d min{0.0, 0.0};
  Eigen::Vector2d max{1.0, 1.0};

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("min", &min, Check().In(-1e4, 1e4).Required());
    a->Visit("max", &max, Check().In(-1e4, 1e4).Required());
    a->Order("min", min, "max", max, true);
  }
};

/// A population of pedestrians sharing spawn area, route and speed range.
struct PedestrianGroupConfig {
  std::string name;
  int count = 10;                      // pedestrians alive at once (-)
  double speed_min_mps = 0.5;          // desired speed range, drawn uniformly (m/s)
  double speed_max_mps = 1.5;
  double radius_m = 0.25;              // body radius (m)
  double height_m = 1.75;              // body height (m)
  RegionConfig spawn;                  // where they appear
  RegionConfig goal;                   // where they leave (then respawn)
  std::vector<Eigen::Vector2d> waypoints;  // intermediate route points (m), may be empty
  double waypoint_jitter_m = 0.5;      // per-pedestrian random offset of each waypoint (m)

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("name", &name);
    a->Visit("count", &count, Check().In(0, kMaxPedestrians).Required());
    a->Visit("speed_min_mps", &speed_min_mps, Check().In(0.0, 5.0));
    a->Visit("speed_max_mps", &speed_max_mps, Check().In(0.0, 5.0));
    a->Order("speed_min_mps", speed_min_mps, "speed_max_mps", speed_max_mps, true);
    a->Visit("radius_m", &radius_m, Check().In(0.05, 2.0));
    a->Visit("height_m", &height_m, Check().In(0.2, 3.0));
    a->Visit("spawn", &spawn, Check().Required());
    a->Visit("goal", &goal, Check().Required());
    a->Visit("waypoints", &waypoints, Check().In(-1e4, 1e4));
    a->Visit("waypoint_jitter_m", &waypoint_jitter_m, Check().In(0.0, 10.0));
  }
};

/// A whole world file.
struct WorldConfig {
  std::string name;
  RegionConfig bounds;                          // the ground's extent (m)
  Eigen::Vector3d ground_color{0.45, 0.45, 0.42};
  Eigen::Vector3d sky_color{0.70, 0.80, 0.95};
  Eigen::Vector3d light_direction{-0.3, -0.2, -1.0};  // direction light travels, W
  std::vector<ObjectConfig> objects;
  std::vector<PedestrianGroupConfig> pedestrian_groups;
  double density_scale = 1.0;                   // multiplies every group's count (-)

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("name", &name, Check().Required());
    a->Visit("bounds", &bounds, Check().Required());
    a->Visit("ground_color", &ground_color, Check().In(0.0, 1.0));
    a->Visit("sky_color", &sky_color, Check().In(0.0, 1.0));
    a->Visit("light_direction", &light_direction, Check().In(-1.0, 1.0));
    a->Visit("objects", &objects);
    a->Visit("pedestrian_groups", &pedestrian_groups);
    a->Visit("density_scale", &density_scale, Check().In(0.0, 10.0));
    a->Limit("pedestrian_groups", TotalPedestrians(), kMaxPedestrians,
             "pedestrians in all groups (each count x density_scale)");
  }

  /// Pedestrians alive at once, as the simulation rounds each group's count.
  [[nodiscard]] double TotalPedestrians() const {
    double n = 0.0;
    for (const PedestrianGroupConfig& g : pedestrian_groups) n += std::round(g.count * density_scale);
    return n;
  }
};

}  // namespace asaa::sim
