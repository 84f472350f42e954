// Closed-loop cost of one tractor: plant + GNSS/IMU sensor + route follower per fixed step, and
// the batch simulator's budget case (2 tractors x 20 min of sim time at 0.05 s).

#include <benchmark/benchmark.h>

#include <cmath>

#include "tractor_coop_core/control/RouteFollower.hpp"
#include "tractor_coop_core/vehicle/GnssImu.hpp"
#include "tractor_coop_core/vehicle/VehiclePlant.hpp"

using namespace tractor_coop;

namespace {
// A long straight pass with a reversing leg at the end, built here so the bench needs no planner.
TractorRoute benchRoute() {
  TractorRoute route;
  route.tractor_id = "rt1";
  Segment pass;
  pass.kind = Segment::Kind::Pass;
  for (int i = 0; i <= 20000; ++i) {  // 2 km at 0.1 m
    TrajectoryPoint p;
    p.x = 0.1 * i;
    p.s = p.x;
    p.speed = 3.0 / 3.6;
    pass.points.push_back(p);
  }
  route.segments.push_back(pass);
  return route;
}

void runLoop(benchmark::State& state, double sim_seconds, int tractors) {
  const TractorRoute route = benchRoute();
  const VehicleParams v;
  const GnssParams g;
  const TrackerParams t;
  const double dt = 0.05;
  const long steps = std::lround(sim_seconds / dt);
  for (auto _ : state) {
    for (int k = 0; k < tractors; ++k) {
      VehiclePlant plant(v, {0.0, 0.0, 0.0});
      GnssImuSensor sensor(g, 1 + k);
      RouteFollower follower(route, v, t);
      for (long i = 0; i < steps; ++i) {
        const FollowerCommand c = follower.update(sensor.measure(plant.pose(), dt).pose, dt);
        plant.command(c.curvature, c.speed);
        plant.step(dt);
      }
      benchmark::DoNotOptimize(plant.pose());
    }
  }
  state.SetItemsProcessed(state.iterations() * steps * tractors);
}

void BM_ClosedLoopStep(benchmark::State& state) { runLoop(state, 60.0, 1); }
void BM_TwoTractorsTwentyMinutes(benchmark::State& state) { runLoop(state, 1200.0, 2); }
}  // namespace

BENCHMARK(BM_ClosedLoopStep)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TwoTractorsTwentyMinutes)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
