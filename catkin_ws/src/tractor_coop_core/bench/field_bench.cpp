// Planning a real-size field: ~400 swaths of 2.2 m, a non-convex boundary, a pond and two poles
// (headland offset, boustrophedon cells, swaths, coverage union). Target: <= 1 s CPU.
#include <benchmark/benchmark.h>

#include <cmath>

#include "tractor_coop_core/planning/FieldArea.hpp"

namespace {

tractor_coop::FieldBoundary benchField() {
  tractor_coop::FieldBoundary f;
  f.source = "bench field";
  // 900 m x 940 m with a 200 m x 300 m notch out of one side (an L-ish, non-convex parcel).
  f.outer = {{0, 0}, {900, 0}, {900, 940}, {600, 940}, {600, 640}, {400, 640}, {400, 940}, {0, 940}};
  std::vector<Eigen::Vector2d> pond;
  for (int i = 0; i < 24; ++i) {
    const double a = 2 * M_PI * i / 24;
    pond.emplace_back(250 + 40 * std::cos(a), 300 + 25 * std::sin(a));
  }
  f.holes = {pond, {{699, 199}, {701, 199}, {701, 201}, {699, 201}}, {{699, 499}, {701, 499}, {701, 501}, {699, 501}}};
  return f;
}

void BM_PlanFieldArea400Swaths(benchmark::State& state) {
  const tractor_coop::FieldBoundary field = benchField();
  const tractor_coop::FieldAreaOptions options;
  std::size_t swaths = 0, cells = 0;
  for (auto _ : state) {
    const tractor_coop::FieldAreaPlan plan = tractor_coop::planFieldArea(field, options);
    swaths = plan.swaths.size();
    cells = plan.cells.size();
    benchmark::DoNotOptimize(plan.coverage.worked_area);
  }
  state.counters["swaths"] = static_cast<double>(swaths);
  state.counters["cells"] = static_cast<double>(cells);
}
BENCHMARK(BM_PlanFieldArea400Swaths)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
