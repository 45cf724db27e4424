#pragma once
// Sense update degree (SUD, paper Sec. III-C): per world-frame yaw direction,
// the log-odds that everything along it was observed lately.

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/units.hpp"
#include "core/serialize.hpp"

namespace asaa::core {

/// A form of the gaze cost and the SUD: "paper" as printed, "authors" as the
/// authors' code (gaze.cost_form, gaze.f2_form, gaze.f3_form).
enum class GazeForm { kPaper, kAuthors };
constexpr std::array<const char*, 2> EnumNames(GazeForm) { return {"paper", "authors"}; }

/// Which directions get l_hit, and how the others are lowered (SudParams).
enum class SudHitRule { kNearest, kHalfFov, kAuthors };
constexpr std::array<const char*, 3> EnumNames(SudHitRule) { return {"nearest", "half_fov", "authors"}; }
enum class SudMissForm { kPaper, kAuthors };
constexpr std::array<const char*, 2> EnumNames(SudMissForm) { return {"paper", "authors"}; }

struct SudParams {
  double resolution_rad = kPi / 8.0;  // delta, spacing of the directions (rad)
  double eps1 = 1.0;                  // weight of horizontal displacement, eq:L (-)
  double eps2 = 1.2;                  // weight of vertical displacement, eq:L (1/m)
  double l_hit = 0.4;                 // increment of a direction in view, eq:hit (-)
  double l_miss = -0.05;              // increment of a direction out of view, eq:hit (-)
  double l_min = 0.0;                 // lower bound, eq:update (-)
  double l_max = 1.0;                 // upper bound, eq:update (-)
  // which directions get l_hit (eq:hit): "nearest" only the direction nearest
  // the camera axis; "half_fov" every d_i with |d_i - xi_0| <= theta_h / 2, as
  // printed; "authors" the nearest and n neighbours on each side, n = (m - 1) / 2
  // with m = floor(theta_h / delta) made odd (the authors' updateHeadBuffer:
  // the nearest only at their 62 deg, one neighbour a side at 80 deg). null:
  // gaze.cost_form's ("paper": nearest, "authors": authors).
  // With theta_h >= 2 delta (80 deg against 22.5 deg) "half_fov"
  // saturates the axis' neighbours too; one step then costs lambda5 delta^2 =
  // 0.062 while f4 saves at most lambda4 = 0.1, only if the neighbour's U is
  // below 0.38: the camera stares instead of scanning, and at speed settles
  // with d_v just outside the FOV (tests/core/gaze/gaze_planner_test.cpp). "nearest"
  // gives the behaviour the paper describes in Sec. III-B, hence the paper form's.
  std::optional<SudHitRule> hit_rule;
  // the update of the directions out of view: "paper" eq:L (displacement
  // terms plus l_miss); "authors" no displacement terms, each one lowered by
  // max(authors_miss_min, authors_miss_per_mps x max(|v_x|, |v_y|)) (the
  // authors' addMissOnePiece). null: gaze.cost_form's.
  std::optional<SudMissForm> miss_form;
  double authors_miss_per_mps = 0.05;  // "authors" miss per m/s of the larger horizontal velocity component (s/m)
  double authors_miss_min = 0.03;      // "authors" miss at least (-)

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("resolution_rad", &resolution_rad, Check().Above(0.0).AtMost(kPi));
    a->Limit("resolution_rad", std::round(2.0 * kPi / resolution_rad), 720.0,
             "SUD directions (2 pi / resolution_rad; 0.5 deg at the finest)");
    a->Visit("eps1", &eps1, Check().NonNegative());
    a->Visit("eps2", &eps2, Check().NonNegative());
    a->Visit("l_hit", &l_hit, Check().NonNegative());
    a->Visit("l_miss", &l_miss, Check().AtMost(0.0));
    a->Visit("l_min", &l_min, Check());
    a->Visit("l_max", &l_max, Check());
    a->Order("l_min", l_min, "l_max", l_max, true);
    a->Visit("hit_rule", &hit_rule);
    a->Visit("miss_form", &miss_form);
    a->Visit("authors_miss_per_mps", &authors_miss_per_mps, Check().In(0.0, 10.0));
    a->Visit("authors_miss_min", &authors_miss_min, Check().In(0.0, 10.0));
  }
};

/// The hit rule and miss form in effect: each key's value, or when null the
/// one of the cost form (gaze.cost_form).
[[nodiscard]] SudHitRule EffectiveHitRule(const SudParams& p, GazeForm cost_form);
[[nodiscard]] SudMissForm EffectiveMissForm(const SudParams& p, GazeForm cost_form);

/// The SUD buffer: one value per direction d_i = i * delta (world yaw), i in [0, N),
/// N = round(2 pi / delta). Values start at zero.
class Sud {
 public:
  /// cost_form ("paper" or "authors") stands in for the null forms of params.
  /// depth_range_m: L_h, the camera's valid depth distance (m), from the robot's calibration.
  explicit Sud(const SudParams& params, GazeForm cost_form = GazeForm::kPaper, double depth_range_m = 10.0);

  /// One calculation period: displacement dp_W (m) since the last update, camera
  /// optical axis yaw in W (rad), horizontal FOV (rad), the robot's horizontal
  /// velocity v_W (m/s; the "authors" miss form only). eq:L, eq:hit, eq:update.
  void Update(const Eigen::Vector3d& dp_W, double camera_yaw_W, double hfov_rad,
              const Eigen::Vector2d& v_W = Eigen::Vector2d::Zero());

  /// U(yaw): value of the direction nearest to yaw_W (no interpolation), eq:f1.
  /// Ties between two directions go to the higher index (std::lround).
  [[nodiscard]] double U(double yaw_W) const { return values_[static_cast<std::size_t>(Index(yaw_W))]; }
  /// Index of the direction nearest to yaw_W.
  [[nodiscard]] int Index(double yaw_W) const;
  [[nodiscard]] int Size() const { return static_cast<int>(values_.size()); }
  /// d_i (rad), in [0, 2 pi).
  [[nodiscard]] double Direction(int i) const { return i * step_; }
  [[nodiscard]] const std::vector<double>& Values() const { return values_; }
  [[nodiscard]] const SudParams& params() const { return params_; }
  /// The increment L(d_i | y_t) of eq:L, before clamping (exposed for tests).
  [[nodiscard]] double Increment(int i, const Eigen::Vector3d& dp_W, double camera_yaw_W,
                                 double hfov_rad, const Eigen::Vector2d& v_W = Eigen::Vector2d::Zero()) const;
  /// True when direction i gets l_hit with the camera axis at camera_yaw_W (eq:hit).
  [[nodiscard]] bool IsHit(int i, double camera_yaw_W, double hfov_rad) const;
  [[nodiscard]] SudHitRule hit_rule() const { return hit_rule_; }
  [[nodiscard]] SudMissForm miss_form() const { return miss_form_; }
  /// Reset all values to zero.
  void Reset();

 private:
  SudParams params_;
  double depth_range_m_;  // L_h (m)
  double step_ = 0.0;  // 2 pi / N (rad), equals delta when it divides 2 pi
  std::vector<double> values_;  // (N)
  std::vector<double> cos_, sin_;  // (N) unit direction vectors
  SudHitRule hit_rule_ = SudHitRule::kNearest;
  SudMissForm miss_form_ = SudMissForm::kPaper;
};

}  // namespace asaa::core
