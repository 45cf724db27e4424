#include "core/perception/detection_lifting.hpp"

#include <cmath>
#include <algorithm>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "core/units.hpp"

namespace asaa::core {
namespace {

struct Cylinder {
  Eigen::Vector3d centre_W;  // axis point at mid-height
  double radius;
  double height;
};

// ray-cast a vertical cylinder into a depth image (depth along the optical
// axis); the box is the pixel extent of the hits, as a detector would give
DepthImage Render(const Cylinder& cyl, const Eigen::Isometry3d& T_WC, BoundingBox* box) {
  DepthImage img;
  img.stamp_s = 3.0;
  img.K = CameraIntrinsics::FromFov(320, 240, DegToRad(80.0));
  img.depth_m.assign(320 * 240, std::numeric_limits<float>::quiet_NaN());
  const Eigen::Vector3d o = T_WC.translation();
  double u0 = 1e9, u1 = -1e9, v0 = 1e9, v1 = -1e9;
  for (int v = 0; v < img.K.height; ++v) {
    for (int u = 0; u < img.K.width; ++u) {
      const Eigen::Vector3d dir_C = img.K.BackProject(u + 0.5, v + 0.5, 1.0);  // x = 1
      const Eigen::Vector3d d = T_WC.linear() * dir_C;
      // |(o + s d - c)_xy| = r
      const Eigen::Vector2d oc = (o - cyl.centre_W).head<2>();
      const double a = d.head<2>().squaredNorm();
      const double b = 2.0 * oc.dot(d.head<2>());
      const double c = oc.squaredNorm() - cyl.radius * cyl.radius;
      const double disc = b * b - 4 * a * c;
      if (disc < 0.0) continue;
      const double s = (-b - std::sqrt(disc)) / (2 * a);
      if (s <= 0.0) continue;
      const double z = o.z() + s * d.z();
      if (std::abs(z - cyl.centre_W.z()) > 0.5 * cyl.height) continue;
      img.depth_m[static_cast<std::size_t>(v * img.K.width + u)] = static_cast<float>(s);  // x of dir_C is 1
      u0 = std::min(u0, double(u));
      u1 = std::max(u1, double(u + 1));
      v0 = std::min(v0, double(v));
      v1 = std::max(v1, double(v + 1));
    }
  }
  box->u_min = u0;
  box->u_max = u1;
  box->v_min = v0;
  box->v_max = v1;
  return img;
}

Eigen::Isometry3d CameraPose(double yaw, const Eigen::Vector3d& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = p;
  return T;
}

TEST(DetectionLifting, SyntheticCylinderWithinTolerance) {
  const Eigen::Isometry3d T_WC = CameraPose(0.6, Eigen::Vector3d(1.0, -2.0, 1.4));
  double max_pos = 0.0, max_size = 0.0;
  // nearer than 3 m, the 64 deg vertical FOV cuts the feet off
  for (double range : {3.0, 4.5, 7.0}) {
    for (double bearing : {-0.4, 0.0, 0.3}) {
      Cylinder cyl;
      const double a = 0.6 + bearing;
      cyl.centre_W = Eigen::Vector3d(1.0 + range * std::cos(a), -2.0 + range * std::sin(a), 0.875);
      cyl.radius = 0.3;
      cyl.height = 1.75;
      BoundingBox box;
      const DepthImage img = Render(cyl, T_WC, &box);
      ASSERT_LT(box.u_min, box.u_max);
      const auto lifted = LiftDetection(box, img, T_WC, LiftingParams{});
      ASSERT_TRUE(lifted.has_value()) << range << " " << bearing;
      EXPECT_LT((lifted->p_W - cyl.centre_W).norm(), 0.02) << range << " " << bearing;
      max_pos = std::max(max_pos, (lifted->p_W - cyl.centre_W).norm());
      max_size = std::max({max_size, std::abs(2.0 * (lifted->radius_m - cyl.radius)),
                           std::abs(lifted->height_m - cyl.height)});
      EXPECT_NEAR(2.0 * lifted->radius_m, 2.0 * cyl.radius, 0.05) << range << " " << bearing;
      EXPECT_NEAR(lifted->height_m, cyl.height, 0.05) << range << " " << bearing;
      EXPECT_DOUBLE_EQ(lifted->stamp_s, 3.0);
    }
  }
  RecordProperty("max_position_error_m", std::to_string(max_pos));
  RecordProperty("max_size_error_m", std::to_string(max_size));
}

TEST(DetectionLifting, MedianResistsBackgroundLeakage) {
  const Eigen::Isometry3d T_WC = CameraPose(0.0, Eigen::Vector3d(0.0, 0.0, 1.0));
  Cylinder cyl{Eigen::Vector3d(4.0, 0.0, 0.875), 0.3, 1.75};
  BoundingBox box;
  DepthImage img = Render(cyl, T_WC, &box);
  // a third of the window sees a wall 9 m away (leaks through, e.g. between legs)
  const int uc = static_cast<int>(0.5 * (box.u_min + box.u_max));
  const int vc = static_cast<int>(0.5 * (box.v_min + box.v_max));
  for (int v = vc - 3; v <= vc - 1; ++v)
    for (int u = uc - 3; u <= uc + 3; ++u) img.depth_m[static_cast<std::size_t>(v * 320 + u)] = 9.0f;
  const auto lifted = LiftDetection(box, img, T_WC, LiftingParams{});
  ASSERT_TRUE(lifted.has_value());
  EXPECT_LT((lifted->p_W - cyl.centre_W).norm(), 0.03);
}

TEST(DetectionLifting, NoValidDepthGivesNothing) {
  const Eigen::Isometry3d T_WC = CameraPose(0.0, Eigen::Vector3d(0.0, 0.0, 1.0));
  Cylinder cyl{Eigen::Vector3d(4.0, 0.0, 0.875), 0.3, 1.75};
  BoundingBox box;
  DepthImage img = Render(cyl, T_WC, &box);
  for (auto& d : img.depth_m) d = 0.0f;
  EXPECT_FALSE(LiftDetection(box, img, T_WC, LiftingParams{}).has_value());
  // out of range depths count as invalid
  for (auto& d : img.depth_m) d = 12.0f;
  EXPECT_FALSE(LiftDetection(box, img, T_WC, LiftingParams{}).has_value());
  // a box outside the image
  BoundingBox outside{400.0, 10.0, 420.0, 30.0, 0, 1.0};
  EXPECT_FALSE(LiftDetection(outside, img, T_WC, LiftingParams{}).has_value());
}

}  // namespace
}  // namespace asaa::core
