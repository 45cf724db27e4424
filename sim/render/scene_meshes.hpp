#pragma once
// The renderer's meshes, built on the CPU without GL: the static scene (ground
// tiles, boxes, vertical cylinders) as triangle lists in runs with bounding
// spheres, the pedestrians' unit cylinder and unit sphere, and their
// indexing. Triangles are wound counter-clockwise seen from outside.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "sim/config/world_config.hpp"

namespace asaa::sim {

constexpr int kGroundTexture = 1;         // the ground is textured (asphalt) for stereo
constexpr int kPedestrianTexture = 2;     // clothing
constexpr int kPedCylinderSegments = 12;  // sides of the unit cylinder
constexpr int kPedSphereRings = 6;        // latitude bands of the unit sphere
constexpr int kPedSphereSectors = 10;     // longitude sectors of the unit sphere

/// A vertex of the static scene (the GL vertex layout).
struct StaticVertex {
  float p[3];      // position in W (m)
  float n[3];      // unit normal in W
  float c[3];      // RGB in [0, 1]
  int32_t inst;    // instance id (kInstance*, sim/render/renderer.hpp)
  int32_t tex;     // texture id (0: plain)
};

/// A vertex of a unit mesh (pedestrian parts), in the part's unit frame U.
struct UnitVertex {
  float p[3];  // position in U
  float n[3];  // unit normal in U
};

/// A contiguous run of static vertices (one ground tile or one object) and
/// its bounding sphere, for frustum culling; after indexing (AppendIndexed),
/// first and count are in the index buffer.
struct MeshRange {
  int32_t first = 0;
  int32_t count = 0;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();  // centre of the bounding sphere in W (m)
  double r = 0.0;                               // its radius (m)
};

/// Polygon radius of `segments` sides whose deviation from the circle of
/// radius r is symmetric (+-).
[[nodiscard]] double SymmetricRadius(double r, int segments);

/// The segments of the polygon of a static cylinder of radius_m (m): a
/// deviation of at most ~0.25 mm from the circle, 12 to 128.
[[nodiscard]] int CylinderSegments(double radius_m);

/// The static scene of `world` as a triangle list (3 vertices a triangle)
/// appended to out: the ground in tiles of at most 4 m, then each object;
/// one range per tile and per object appended to ranges.
void BuildStaticScene(const WorldConfig& world, std::vector<StaticVertex>* out, std::vector<MeshRange>* ranges);

/// The unit cylinder (radius 1, z in [0, 1], kPedCylinderSegments sides) and
/// the unit sphere (kPedSphereRings x kPedSphereSectors), triangle lists
/// appended to out: the cylinder's cyl_count vertices, then the sphere's sph_count.
void BuildUnitMeshes(std::vector<UnitVertex>* out, int* cyl_count, int* sph_count);

/// The triangle list soup[first, first + count) as unique vertices appended
/// to verts and indices appended to idx, the same triangles in the same
/// order (llvmpipe then shades each vertex once, not once per triangle);
/// returns the position in idx of the first new index.
size_t AppendIndexed(const std::vector<StaticVertex>& soup, size_t first, size_t count,
                     std::vector<StaticVertex>* verts, std::vector<uint32_t>* idx);
size_t AppendIndexed(const std::vector<UnitVertex>& soup, size_t first, size_t count,
                     std::vector<UnitVertex>* verts, std::vector<uint32_t>* idx);

}  // namespace asaa::sim
