#include "core/perception/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace asaa::core {
namespace {

constexpr double kDt = 1.0 / 30.0;

LiftedObstacle Det(double t, const Eigen::Vector3d& p) {
  LiftedObstacle d;
  d.stamp_s = t;
  d.p_W = p;
  d.radius_m = 0.3;
  d.height_m = 1.75;
  return d;
}

// chi-square quantile (Wilson-Hilferty), accurate for large dof
double Chi2Quantile(double dof, double z) {
  const double a = 2.0 / (9.0 * dof);
  return dof * std::pow(1.0 - a + z * std::sqrt(a), 3);
}

// filter consistency: targets move by the filter's own model (white
// acceleration, sigma 1.5, piecewise constant per frame); 1 s without detections
TEST(Tracker, NeesInsideTheChiSquareBand) {
  TrackerParams p;
  p.gate_chi2 = 1e12;  // association is not under test here: never gate the true target out
  const int runs = 200;
  const std::vector<int> checkpoints = {30, 89, 119};  // 1 s; end of the gap; 4 s
  std::map<int, double> nees_sum;
  std::mt19937_64 rng(2024);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (int run = 0; run < runs; ++run) {
    Tracker tracker(p);
    Eigen::Matrix<double, 6, 1> s;  // truth [px, vx, py, vy, pz, vz]
    for (int a = 0; a < 3; ++a) {
      s(2 * a) = 5.0 * n01(rng);
      s(2 * a + 1) = p.init_vel_sigma_mps * n01(rng);  // matches the filter's prior
    }
    for (int k = 0; k <= 119; ++k) {
      const double t = k * kDt;
      if (k > 0) {
        for (int a = 0; a < 3; ++a) {
          const double acc = p.accel_sigma_mps2 * n01(rng);
          s(2 * a) += s(2 * a + 1) * kDt + 0.5 * acc * kDt * kDt;
          s(2 * a + 1) += acc * kDt;
        }
      }
      std::vector<LiftedObstacle> dets;
      const bool out_of_view = t >= 2.0 - 1e-9 && t < 3.0 - 1e-9;
      if (!out_of_view) {
        // noise drawn z, y, x in sequence (function arguments have no order: clang
        // drew x first, GCC z first, and the NEES band saw different samples)
        const double nz = n01(rng), ny = n01(rng), nx = n01(rng);
        const Eigen::Vector3d z(s(0) + p.meas_sigma_m * nx, s(2) + p.meas_sigma_m * ny, s(4) + p.meas_sigma_m * nz);
        dets.push_back(Det(t, z));
      }
      tracker.Update(t, dets);
      ASSERT_FALSE(tracker.Tracks().empty());
      ASSERT_EQ(tracker.Tracks().front().id, 0);
      if (std::find(checkpoints.begin(), checkpoints.end(), k) != checkpoints.end()) {
        const Track& tr = tracker.Tracks().front();
        const Eigen::Matrix<double, 6, 1> e = tr.x - s;
        nees_sum[k] += e.dot(tr.P.ldlt().solve(e));
      }
    }
  }
  const double lo = Chi2Quantile(6.0 * runs, -1.959964) / runs;
  const double hi = Chi2Quantile(6.0 * runs, 1.959964) / runs;
  for (int k : checkpoints) {
    const double mean = nees_sum[k] / runs;
    RecordProperty("nees_frame_" + std::to_string(k), std::to_string(mean));
    EXPECT_GT(mean, lo) << "frame " << k;
    EXPECT_LT(mean, hi) << "frame " << k;
  }
}

// three pedestrians, noisy detections missed 10% of the time, all out of view for 1 s
TEST(Tracker, IdentitiesSurviveAOneSecondGap) {
  TrackerParams p;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, p.meas_sigma_m);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const std::vector<Eigen::Vector3d> p0 = {{0, 0, 0.9}, {6, 3, 0.9}, {5, -3, 0.9}};
  const std::vector<Eigen::Vector3d> v = {{1.0, 0, 0}, {-0.8, 0, 0}, {0, 0.5, 0}};
  for (int run = 0; run < 20; ++run) {
    Tracker tracker(p);
    std::vector<int> id_of(3, -1);
    for (int k = 0; k <= 150; ++k) {
      const double t = k * kDt;
      std::vector<LiftedObstacle> dets;
      const bool out_of_view = t >= 2.0 && t < 3.0;
      for (int j = 0; j < 3; ++j) {
        if (out_of_view || unit(rng) < 0.1) continue;
        const Eigen::Vector3d truth = p0[static_cast<std::size_t>(j)] + v[static_cast<std::size_t>(j)] * t;
        const double nz = noise(rng), ny = noise(rng), nx = noise(rng);  // in sequence, as above
        dets.push_back(Det(t, truth + Eigen::Vector3d(nx, ny, nz)));
      }
      tracker.Update(t, dets);
      if (k < 30) continue;  // let the tracks confirm and converge
      // the confirmed track closest to each target keeps its id
      for (int j = 0; j < 3; ++j) {
        const Eigen::Vector3d truth = p0[static_cast<std::size_t>(j)] + v[static_cast<std::size_t>(j)] * t;
        int best = -1;
        double best_d = 1e9;
        for (const Track& tr : tracker.Tracks()) {
          if (!tr.confirmed) continue;
          const double d = (tr.Position() - truth).norm();
          if (d < best_d) {
            best_d = d;
            best = tr.id;
          }
        }
        ASSERT_LT(best_d, 1.0) << "run " << run << " t " << t << " target " << j;
        if (id_of[static_cast<std::size_t>(j)] < 0) id_of[static_cast<std::size_t>(j)] = best;
        ASSERT_EQ(best, id_of[static_cast<std::size_t>(j)]) << "run " << run << " t " << t;
      }
      int confirmed = 0;
      for (const Track& tr : tracker.Tracks()) confirmed += tr.confirmed ? 1 : 0;
      ASSERT_EQ(confirmed, 3) << "run " << run << " t " << t;
    }
    // sizes are the running mean of the detections
    for (const Track& tr : tracker.Tracks()) {
      EXPECT_NEAR(tr.radius_m, 0.3, 1e-12);
      EXPECT_NEAR(tr.height_m, 1.75, 1e-12);
    }
  }
}

TEST(Tracker, LifeCycleAndPredictions) {
  TrackerParams p;
  Tracker tracker(p);
  tracker.Update(0.0, {Det(0.0, {1, 0, 0.9})});
  ASSERT_EQ(tracker.Tracks().size(), 1u);
  EXPECT_FALSE(tracker.Tracks()[0].confirmed);
  EXPECT_TRUE(tracker.Predictions(0.0).empty());  // tentative tracks are not given out
  tracker.Update(0.1, {Det(0.1, {1.1, 0, 0.9})});
  ASSERT_TRUE(tracker.Tracks()[0].confirmed);
  std::vector<ObstaclePrediction> pred = tracker.Predictions(0.1);
  ASSERT_EQ(pred.size(), 1u);
  EXPECT_EQ(pred[0].id, tracker.Tracks()[0].id);
  EXPECT_DOUBLE_EQ(pred[0].stamp_s, 0.1);
  EXPECT_DOUBLE_EQ(pred[0].last_seen_s, 0.1);
  EXPECT_DOUBLE_EQ(pred[0].accel_var.x(), 2.25);
  EXPECT_TRUE(pred[0].P_W.isApprox(tracker.Tracks()[0].PositionCovariance()));
  EXPECT_GT(pred[0].v_W.x(), 0.0);
  // prediction at a future time follows eq:distribution_center and grows
  const double t = 1.1;
  EXPECT_TRUE(pred[0].CentreAt(t).isApprox(pred[0].p_W + pred[0].v_W * 1.0));
  EXPECT_GT(pred[0].CovarianceAt(t)(0, 0), pred[0].P_W(0, 0));
  // unseen: predicted for 2 s, kept until 5 s, then deleted
  for (int k = 1; k <= 49; ++k) tracker.Update(0.1 + 0.1 * k, {});
  EXPECT_EQ(tracker.Predictions(2.05).size(), 1u);
  EXPECT_TRUE(tracker.Predictions(2.2).empty());
  EXPECT_EQ(tracker.Tracks().size(), 1u);
  tracker.Update(5.2, {});
  EXPECT_TRUE(tracker.Tracks().empty());
}

TEST(Tracker, FarDetectionSpawnsANewTrack) {
  Tracker tracker(TrackerParams{});
  tracker.Update(0.0, {Det(0.0, {0, 0, 0.9})});
  tracker.Update(0.1, {Det(0.1, {0, 0, 0.9}), Det(0.1, {8, 8, 0.9})});
  ASSERT_EQ(tracker.Tracks().size(), 2u);
  EXPECT_EQ(tracker.Tracks()[0].hits, 2);
  EXPECT_EQ(tracker.Tracks()[1].hits, 1);
  EXPECT_NE(tracker.Tracks()[0].id, tracker.Tracks()[1].id);
  // a tentative track not seen again is dropped quickly
  tracker.Update(0.7, {Det(0.7, {0, 0, 0.9})});
  ASSERT_EQ(tracker.Tracks().size(), 1u);
  EXPECT_EQ(tracker.Tracks()[0].id, 0);
}

TEST(Tracker, ADuplicateOfOnePersonIsMergedAwayTwoPeopleAreNot) {
  // a confirmed person at the origin; in one frame a second detection 0.2 m
  // off (depth lifted from an occluder) would seed a duplicate
  auto run = [](double merge_m) {
    TrackerParams p;
    p.merge_distance_m = merge_m;
    Tracker tracker(p);
    for (int k = 0; k < 5; ++k) tracker.Update(k * kDt, {Det(k * kDt, {0, 0, 0.9})});
    tracker.Update(5 * kDt, {Det(5 * kDt, {0, 0, 0.9}), Det(5 * kDt, {0.2, 0.1, 0.9})});
    return tracker;
  };
  const Tracker merged = run(0.3);
  ASSERT_EQ(merged.Tracks().size(), 1u);
  EXPECT_EQ(merged.Tracks()[0].id, 0);  // the established track is kept
  EXPECT_EQ(merged.Tracks()[0].hits, 6);
  EXPECT_EQ(run(0.0).Tracks().size(), 2u);  // merging off: the duplicate stays

  // two people side by side, 0.6 m apart, stay two tracks
  Tracker two(TrackerParams{});
  for (int k = 0; k < 5; ++k)
    two.Update(k * kDt, {Det(k * kDt, {0, 0, 0.9}), Det(k * kDt, {0, 0.6, 0.9})});
  EXPECT_EQ(two.Predictions(5 * kDt).size(), 2u);

  // a coasting duplicate gives way to the track that is being seen
  TrackerParams p;
  Tracker coast(p);
  coast.Update(0.0, {Det(0.0, {0, 0, 0.9}), Det(0.0, {0, 1.0, 0.9})});
  coast.Update(0.1, {Det(0.1, {0, 0, 0.9}), Det(0.1, {0, 1.0, 0.9})});
  ASSERT_EQ(coast.Predictions(0.1).size(), 2u);
  // the second person walks onto the first one's (no longer detected) spot
  for (int k = 2; k <= 12; ++k) {
    const double t = 0.1 * k;
    coast.Update(t, {Det(t, {0, 1.0 - 0.1 * (k - 1), 0.9})});
  }
  ASSERT_EQ(coast.Tracks().size(), 1u);
  EXPECT_EQ(coast.Tracks()[0].id, 1);
  EXPECT_NEAR(coast.Tracks()[0].last_seen_s, 1.2, 1e-12);
}

TEST(Tracker, NonFiniteDetectionsAreIgnored) {
  Tracker tracker(TrackerParams{});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  tracker.Update(0.0, {Det(0.0, {nan, 0, 0.9})});
  EXPECT_TRUE(tracker.Tracks().empty());
  tracker.Update(0.1, {Det(0.1, {1, 0, 0.9})});
  tracker.Update(0.2, {Det(0.2, {nan, 0, 0.9}), Det(0.2, {1, 0, 0.9})});
  ASSERT_EQ(tracker.Tracks().size(), 1u);
  EXPECT_TRUE(tracker.Tracks()[0].x.allFinite());
  EXPECT_EQ(tracker.Tracks()[0].hits, 2);
}

}  // namespace
}  // namespace asaa::core
