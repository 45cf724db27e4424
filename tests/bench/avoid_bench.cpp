// Path planning beside the paper's Table Tabel:TimeConsumption (Atom x7:
// 52.3 ms), with 10 tracked pedestrians and every candidate checked; plus
// the flight controller step and the mixer.

#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "core/control/flight_controller.hpp"
#include "core/control/mixer.hpp"
#include "core/planning/path_planner.hpp"

namespace asaa::core {
namespace {

// a 64^3 voxel distance grid at 0.12 m centred on the robot (what the EDF
// answers: one lookup per query); free, so every candidate reaches the
// dynamic checks
class GridDistance : public StaticDistance {
 public:
  GridDistance() : d_(static_cast<size_t>(kN) * kN * kN) {
    // a box below the floor, out of the robot's reach
    const Eigen::Vector3d lo1(-4, -4, -3), hi1(4, 4, -1.0);
    for (int i = 0; i < kN; ++i)
      for (int j = 0; j < kN; ++j)
        for (int k = 0; k < kN; ++k) {
          const Eigen::Vector3d p = Centre(i, j, k);
          double d = 0.8;
          const Eigen::Vector3d q = p.cwiseMax(lo1).cwiseMin(hi1);
          d = std::min(d, (p - q).norm());
          d_[Index(i, j, k)] = static_cast<float>(d);
        }
  }
  bool Distance(const Eigen::Vector3d& p, double* d) const override {
    const Eigen::Vector3d g = (p - origin_) / kRes;
    const int i = static_cast<int>(std::floor(g.x())), j = static_cast<int>(std::floor(g.y())),
              k = static_cast<int>(std::floor(g.z()));
    if (i < 0 || j < 0 || k < 0 || i >= kN || j >= kN || k >= kN) return false;
    *d = d_[Index(i, j, k)];
    return true;
  }
  // everything in the grid observed free (one more lookup, as the map's)
  bool ObservedFree(const Eigen::Vector3d& p) const override {
    double d = 0.0;
    return Distance(p, &d);
  }

 private:
  static constexpr int kN = 64;
  static constexpr double kRes = 0.12;
  Eigen::Vector3d Centre(int i, int j, int k) const {
    return origin_ + kRes * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
  }
  static size_t Index(int i, int j, int k) {
    return (static_cast<size_t>(i) * kN + j) * kN + k;
  }
  Eigen::Vector3d origin_ = Eigen::Vector3d(-3.84, -3.84, -2.34);
  std::vector<float> d_;
};

// nine pedestrians that never block, and a tenth whose uncertainty grows
// (paper's eq:Sigma, uncapped) until it blocks each candidate near its end
std::vector<ObstaclePrediction> Pedestrians() {
  std::vector<ObstaclePrediction> peds;
  for (int j = 0; j < 9; ++j) {
    ObstaclePrediction o;
    o.id = j;
    const double a = 2.0 * 3.14159265358979 * j / 9.0;
    o.p_W = Eigen::Vector3d(12.0 * std::cos(a), 12.0 * std::sin(a), 0.875);
    o.v_W = Eigen::Vector3d(0.3 * std::sin(a), -0.3 * std::cos(a), 0.0);
    o.P_W = 0.05 * Eigen::Matrix3d::Identity();
    o.accel_var = Eigen::Vector3d::Constant(0.1);
    peds.push_back(o);
  }
  ObstaclePrediction o;
  o.id = 9;
  o.p_W = Eigen::Vector3d(-1.0, -3.5, 0.875);
  o.v_W = Eigen::Vector3d(0.2, 0.5, 0.0);
  o.P_W = 0.05 * Eigen::Matrix3d::Identity();
  o.accel_var = Eigen::Vector3d::Constant(9.0);
  peds.push_back(o);
  return peds;
}

void BM_PathPlanning10Pedestrians(benchmark::State& state) {
  PlannerParams P;
  P.covariance_growth_cap_s = 0.0;  // the paper's uncapped growth
  PathPlanner planner(P);
  const GridDistance map;
  const std::vector<ObstaclePrediction> peds = Pedestrians();
  PlannerState s;
  s.p_W = Eigen::Vector3d(0, 0, 1.5);
  const Eigen::Vector3d goal(10, 0, 1.5);
  int checked = 0, found = 0, dynamic = 0;
  for (auto _ : state) {
    planner.ResetMemory();
    PlanResult r = planner.Plan(0.0, s, goal, map, peds);
    checked = 0;
    dynamic = 0;
    for (const PlanCandidate& c : r.candidates) {
      checked += c.checked;
      dynamic += c.reason == kPlanDynamic;
    }
    found = r.has_path;
    benchmark::DoNotOptimize(r);
  }
  state.counters["candidates_checked"] = checked;
  state.counters["rejected_dynamic"] = dynamic;
  state.counters["has_path"] = found;
  state.counters["paper_ms"] = 52.3;
}
BENCHMARK(BM_PathPlanning10Pedestrians)->Unit(benchmark::kMicrosecond);

void BM_FlightControllerUpdate(benchmark::State& state) {
  VehicleParams v;
  FlightController fc(FlightControllerParams{}, v);
  PoseStamped st;
  st.p_WB = Eigen::Vector3d(0, 0, 1.5);
  FlightSetpoint sp;
  sp.p_W = Eigen::Vector3d(1, 0.5, 1.7);
  sp.yaw_rad = 0.3;
  for (auto _ : state) {
    RotorCommand c = fc.Update(0.004, st, sp);
    benchmark::DoNotOptimize(c);
  }
}
BENCHMARK(BM_FlightControllerUpdate)->Unit(benchmark::kNanosecond);

void BM_Mix(benchmark::State& state) {
  VehicleParams v;
  const Eigen::Vector4d d(20.0, 0.3, -0.2, 0.4);
  for (auto _ : state) {
    MixerResult r = Mix(d, v);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_Mix)->Unit(benchmark::kNanosecond);

}  // namespace
}  // namespace asaa::core
