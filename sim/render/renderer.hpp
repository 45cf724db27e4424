#pragma once
// Off-screen rendering with OSMesa (llvmpipe, OpenGL 3.3 core): one pass
// writes metric depth and an instance id per pixel (or depth alone); a lit,
// textured colour pass serves the stereo mode and videos. Geometry is
// indexed, so llvmpipe shades each vertex once per draw, not once per triangle.
//
// Threads: llvmpipe reads LP_NUM_THREADS once, when the first context of the
// process is created. The Renderer sets it from `threads` (0: rasterize in the
// calling thread, no hand-off to a worker; negative: leave it) only when it is
// not already set, so the first Renderer (or the environment) decides for the
// whole process. Each Renderer owns its OSMesa context and makes it current
// before every call: several may coexist; use each from one thread at a time.

#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/messages.hpp"
#include "sim/config/world_config.hpp"
#include "sim/physics/world_state.hpp"

namespace asaa::sim {

constexpr int kInstanceNone = -1;   // sky
constexpr int kInstanceGround = 0;  // static object i -> 1 + i
constexpr int kInstancePedestrianBase = 1 << 20;  // pedestrian id k -> base + k

inline int StaticInstance(int object_index) { return 1 + object_index; }
inline int PedestrianInstance(int ped_id) { return kInstancePedestrianBase + ped_id; }
inline bool IsPedestrianInstance(int instance) { return instance >= kInstancePedestrianBase; }

/// Truth frame: depth along the optical axis and instance id, row-major,
/// row 0 at the top; `instance` is empty when only depth was rendered.
struct DepthIdFrame {
  int width = 0;
  int height = 0;
  std::vector<float> depth_m;      // (m), 0 where nothing (sky)
  std::vector<int32_t> instance;   // kInstance*, see above
  // rendered without the objects wholly beyond this depth: a pixel whose
  // depth is in (0, cull_depth_m] in this frame or in the frame with every
  // object drawn shows the same surface in both, any other is sky or beyond
  // cull_depth_m in both; but llvmpipe may rasterize an edge pixel
  // differently (its path through clipping depends on the rest of the batch:
  // 1 pixel in 9,100 street frames) (m)
  double cull_depth_m = std::numeric_limits<double>::infinity();
};

/// One part of the pedestrian shape: a unit shape mapped into W by M_WU.
/// Unit cylinder: radius 1, z in [0, 1]; unit sphere: radius 1 at the origin.
struct BodyPart {
  enum class Shape { kCylinder, kSphere };
  Shape shape = Shape::kCylinder;
  Eigen::Affine3d M_WU = Eigen::Affine3d::Identity();
};

/// The simple human shape (two legs swinging with gait_phase, torso, head)
/// within the state's radius and height, facing along its velocity.
std::vector<BodyPart> PedestrianParts(const PedestrianState& ped);

/// The GL projection used by the renderer (C is FLU; rows flipped so that
/// the read-back row 0 is the top of the image). Exposed for tests.
Eigen::Matrix4d ProjectionFromIntrinsics(const core::CameraIntrinsics& K, double near_m,
                                         double far_m);

class Renderer {
 public:
  Renderer(const WorldConfig& world, int width, int height, int threads = 0,
           double near_m = 0.05, double far_m = 30.0);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Pedestrians drawn by the next renders.
  void SetPedestrians(const std::vector<PedestrianState>& peds);
  /// Depth (along x of C) and instance id in one pass, read back once. With
  /// a finite cull_depth_m the objects (static parts and pedestrians) whose
  /// bounding sphere lies wholly beyond it are not drawn, which the frame
  /// records (see DepthIdFrame::cull_depth_m): the same surfaces up to that depth.
  void RenderDepthId(const Eigen::Isometry3d& T_WC, const core::CameraIntrinsics& K,
                     DepthIdFrame* out,
                     double cull_depth_m = std::numeric_limits<double>::infinity());
  /// The same depth without the instance id (out->instance left empty): for
  /// captures no detector looks at.
  void RenderDepth(const Eigen::Isometry3d& T_WC, const core::CameraIntrinsics& K,
                   DepthIdFrame* out,
                   double cull_depth_m = std::numeric_limits<double>::infinity());
  /// Lit colour image (h x w x 3, row 0 at the top), textures by texture id.
  void RenderColor(const Eigen::Isometry3d& T_WC, const core::CameraIntrinsics& K,
                   std::vector<uint8_t>* rgb);

  int Width() const { return width_; }
  int Height() const { return height_; }
  /// Triangles of the static scene (for benchmarks).
  int StaticTriangles() const;
  /// The largest bounding-sphere radius of the pedestrians set (m), 0 without any:
  /// every point of a pedestrian lies within it of the pedestrian's centre.
  double PedestrianBoundRadius() const;

 private:
  void RenderDepthPass(const Eigen::Isometry3d& T_WC, const core::CameraIntrinsics& K,
                       bool with_instance, double cull_depth_m, DepthIdFrame* out);

  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_;
  int height_;
};

}  // namespace asaa::sim
