#pragma once
// The messages that cross the boundary between the world (sim/) and the
// robot (core/). Everything core/ knows of the world arrives as one of these.
//
// Frames (REP-103): W world (x forward, y left, z up); B body (FLU);
// H head, the servo's rotating link (FLU, z along the hinge); C camera link
// (FLU: x along the optical axis). Pixel (u, v): u to the right, v down,
// origin at the top-left pixel's corner; a point p_C = (x, y, z) in C
// projects to u = cx - fx * y / x, v = cy - fy * z / x.
// Depth values are along the optical axis (x of C), in metres.

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace asaa::core {

/// Pinhole intrinsics of the depth camera (pixels).
struct CameraIntrinsics {
  int width = 320;
  int height = 240;
  double fx = 0.0;  // focal length along u (px)
  double fy = 0.0;  // focal length along v (px)
  double cx = 0.0;  // principal point u (px)
  double cy = 0.0;  // principal point v (px)

  /// Square pixels, principal point at the centre, from a horizontal FOV (rad).
  static CameraIntrinsics FromFov(int width, int height, double hfov_rad);
  /// Horizontal field of view (rad).
  [[nodiscard]] double HorizontalFov() const;
  /// Project p_C (camera link frame, x forward); false if behind the camera.
  [[nodiscard]] bool Project(const Eigen::Vector3d& p_C, Eigen::Vector2d* uv) const;
  /// Back-project pixel (u, v) with depth x (m, along the optical axis) to p_C.
  [[nodiscard]] Eigen::Vector3d BackProject(double u, double v, double depth_m) const;
};

/// A depth frame as the stereo driver delivers it.
struct DepthImage {
  double stamp_s = 0.0;  // driver stamp: arrival time (capture + delay)
  CameraIntrinsics K;
  std::vector<float> depth_m;  // (height x width), row-major; <= 0 or NaN: no depth
  [[nodiscard]] float At(int u, int v) const { return depth_m[static_cast<size_t>(v) * K.width + u]; }
};

/// One 2-D detection box (pixels), label 0 = person.
struct BoundingBox {
  double u_min = 0.0, v_min = 0.0, u_max = 0.0, v_max = 0.0;
  int label = 0;
  double score = 1.0;
};

/// The detector's output for one image; arrives late (about 180 ms).
struct Detections {
  double image_stamp_s = 0.0;  // stamp of the depth image the boxes belong to
  double arrival_s = 0.0;      // when the detector delivered them
  std::vector<BoundingBox> boxes;
};

/// Body pose estimate from the flight controller (100 Hz).
struct PoseStamped {
  double stamp_s = 0.0;
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();   // position (m)
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_WB = Eigen::Vector3d::Zero();   // velocity in W (m/s)
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();    // body rates in B (rad/s)
};

/// Head (servo) encoder reading (50 Hz), hinge angle of H relative to B.
struct HeadAngleStamped {
  double stamp_s = 0.0;
  double angle_rad = 0.0;
};

/// Robot -> world: rotor speed setpoints for the four motors (rad/s).
struct RotorCommand {
  std::array<double, 4> omega_rad_s{0.0, 0.0, 0.0, 0.0};
};

/// Robot -> world: head hinge velocity setpoint (rad/s) for the servo's
/// inner velocity loop; the servo applies it under its torque limit.
struct HeadCommand {
  double rate_rad_s = 0.0;
};

}  // namespace asaa::core
