#pragma once
// The video's overlays in the style of the paper's figures (FOV wedge,
// trail, primitives, goal, tracks with 2-sigma ellipses, SUD ring, depth
// inset, status line), drawn from an OverlayState alone: pure functions,
// testable without a loop.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "core/messages.hpp"
#include "core/units.hpp"

namespace asaa::sim {

/// A virtual camera for the main view: pose T_WC (C is FLU, x along the
/// optical axis) and pinhole intrinsics, the convention of core/messages.hpp.
struct ViewCamera {
  Eigen::Isometry3d T_WC = Eigen::Isometry3d::Identity();
  core::CameraIntrinsics K;
  /// Pixel of p_W; false when behind the camera (closer than 5 cm along x).
  [[nodiscard]] bool Project(const Eigen::Vector3d& p_W, Eigen::Vector2d* uv) const;
};

/// A look-at camera at eye_W looking at target_W, image up close to up_W.
ViewCamera LookAtCamera(const Eigen::Vector3d& eye_W, const Eigen::Vector3d& target_W,
                        const Eigen::Vector3d& up_W, int width, int height, double hfov_rad);

/// One tracked obstacle as the video shows it.
struct OverlayTrack {
  int id = -1;
  Eigen::Vector3d p_now_W = Eigen::Vector3d::Zero();              // predicted centre now (m)
  Eigen::Vector3d p_next_W = Eigen::Vector3d::Zero();             // predicted centre at +1 s (m)
  Eigen::Matrix2d cov_now = Eigen::Matrix2d::Identity() * 0.01;   // horizontal covariance (m^2)
  Eigen::Matrix2d cov_next = Eigen::Matrix2d::Identity() * 0.01;  // at +1 s (m^2)
  double radius_m = 0.25;
  double ground_z_m = 0.0;  // height of the plane the ellipses are drawn in (m)
  bool faded = false;       // not seen for more than 0.5 s
};

/// A rejected or unchosen planner candidate: a straight line start -> end.
struct OverlayCandidate {
  Eigen::Vector3d end_W = Eigen::Vector3d::Zero();
  enum class Status { kSafe, kUnchecked, kUnsafe } status = Status::kUnchecked;
};

/// Everything the overlays draw, filled from the closed loop by the
/// recorder; DrawFrameOverlays is a pure function of it (testable alone).
struct OverlayState {
  double t_s = 0.0;
  std::string paradigm;
  // robot (truth)
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();
  double body_yaw_rad = 0.0;
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();  // camera position (m)
  double head_yaw_W_rad = 0.0;                     // true camera yaw in W (rad)
  double hfov_rad = core::DegToRad(80.0);
  double fov_length_m = 2.0;  // wedge length (m)
  double speed_mps = 0.0;
  std::vector<Eigen::Vector3d> trail_W;  // last 3 s, oldest first (m)
  // planner
  std::vector<Eigen::Vector3d> chosen_W;  // chosen primitive, sampled (m)
  Eigen::Vector3d candidates_from_W = Eigen::Vector3d::Zero();
  std::vector<OverlayCandidate> candidates;
  bool has_goal = false;
  Eigen::Vector3d goal_W = Eigen::Vector3d::Zero();
  // tracker
  std::vector<OverlayTrack> tracks;
  // SUD: values in [0, 1] at world yaws sud_dirs_rad, each sector sud_step_rad wide
  std::vector<double> sud_values;
  std::vector<double> sud_dirs_rad;
  double sud_step_rad = 0.0;
  // inset: depth (row-major, metres, <= 0 or NaN: none) and the detector's boxes
  int depth_width = 0, depth_height = 0;
  std::vector<float> depth_m;
  std::vector<core::BoundingBox> boxes;
  double max_depth_m = 8.0;  // colour scale (m)
  // status line and flashes
  int collisions = 0;
  int crashes = 0;
  double since_collision_s = -1.0;  // time since the last collision began (s), < 0: none
  double since_crash_s = -1.0;      // time since the last crash began (s), < 0: none
  double flash_s = 0.3;             // flash duration (s)
  bool legend = true;               // a key to the overlays, bottom right
};

/// Colours of the overlays (BGR), exposed for tests.
struct OverlayColors {
  static cv::Scalar Wedge() { return {0, 230, 255}; }
  static cv::Scalar EllipseNow() { return {255, 0, 255}; }
  static cv::Scalar EllipseNext() { return {200, 120, 255}; }
  static cv::Scalar Chosen() { return {255, 255, 0}; }
  static cv::Scalar Goal() { return {60, 20, 220}; }
  static cv::Scalar Collision() { return {0, 140, 255}; }
  static cv::Scalar Crash() { return {0, 0, 255}; }
};

/// World-space overlays (wedge, trail, candidates, chosen primitive, goal,
/// tracks and ellipses, SUD ring, robot marker) drawn onto bgr (CV_8UC3,
/// the view's size) through the view camera.
void DrawWorldOverlays(const OverlayState& s, const ViewCamera& view, cv::Mat* bgr);
/// Screen-space parts: depth inset (top right) with boxes, status line,
/// collision/crash flash border.
void DrawScreenOverlays(const OverlayState& s, cv::Mat* bgr);
/// Both of the above.
void DrawFrameOverlays(const OverlayState& s, const ViewCamera& view, cv::Mat* bgr);

}  // namespace asaa::sim
