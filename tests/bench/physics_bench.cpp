// One physics step of the street: ODE quadrotor + Bullet contacts + 30
// social-force pedestrians (stepped every 10th physics step, amortised).
#include <benchmark/benchmark.h>

#include "sim/physics/world.hpp"
#include "sim/config/yaml_config.hpp"

namespace {

asaa::sim::WorldConfig Street() {
  return asaa::config::LoadYamlFile<asaa::sim::WorldConfig>(std::string(ASAA_SOURCE_DIR) +
                                                            "/worlds/street.yaml");
}

void BM_StreetPhysicsStep(benchmark::State& state) {
  asaa::sim::PhysicsParams physics;
  asaa::core::VehicleParams vehicle;
  asaa::sim::World world(Street(), physics, 1e-3, vehicle, 1);
  world.ResetQuad(Eigen::Vector3d(20.0, 0.0, 1.5), 0.0);
  asaa::core::RotorCommand hover;
  hover.omega_rad_s.fill(vehicle.HoverOmega(physics.gravity_mps2));
  for (auto _ : state) {
    world.Step(hover, asaa::core::HeadCommand{0.3});
    benchmark::DoNotOptimize(world.Quad().p_WB);
  }
  state.counters["pedestrians"] = static_cast<double>(world.Pedestrians().size());
}
BENCHMARK(BM_StreetPhysicsStep);

void BM_StreetClearances(benchmark::State& state) {
  asaa::sim::PhysicsParams physics;
  asaa::core::VehicleParams vehicle;
  asaa::sim::World world(Street(), physics, 1e-3, vehicle, 1);
  world.ResetQuad(Eigen::Vector3d(20.0, 0.0, 1.5), 0.0);
  asaa::core::RotorCommand hover;
  hover.omega_rad_s.fill(vehicle.HoverOmega(physics.gravity_mps2));
  for (auto _ : state) {
    world.Step(hover, asaa::core::HeadCommand{});
    benchmark::DoNotOptimize(world.ClearanceStatic());
    benchmark::DoNotOptimize(world.ClearancePedestrian());
  }
}
BENCHMARK(BM_StreetClearances);

void BM_StreetPedestrianUpdate(benchmark::State& state) {
  asaa::sim::PhysicsParams physics;
  asaa::sim::Pedestrians peds(Street(), physics, 1);
  for (auto _ : state) {
    peds.Step(0.01);
    benchmark::DoNotOptimize(peds.States().data());
  }
}
BENCHMARK(BM_StreetPedestrianUpdate);

}  // namespace
