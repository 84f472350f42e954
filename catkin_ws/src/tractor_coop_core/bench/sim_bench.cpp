// The paper's two-tractor scenario (adjacent turns, rectangle model, 6 formation passes of 100 m)
// in the batch simulator, one run per iteration, planning included. Target: >= 10 000x faster
// than real time on one core (about 20 min of field work in under 0.12 s).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>

#include "tractor_coop_core/sim/BatchSimulator.hpp"

namespace {

// The repo's config/scenarios: $TRACTOR_COOP_REPO_DIR, else found from this source file's path
// (CMake compiles it by absolute path: <repo>/catkin_ws/src/tractor_coop_core/bench/sim_bench.cpp).
std::string scenarioDir() {
  if (const char* repo = std::getenv("TRACTOR_COOP_REPO_DIR")) return std::string(repo) + "/config/scenarios";
  std::string here = __FILE__;
  for (int i = 0; i < 5; ++i) here = here.substr(0, here.find_last_of('/'));
  return here + "/config/scenarios";
}
const std::string kScenarios = scenarioDir();

void runBench(benchmark::State& state, const char* name) {
  const tractor_coop::ScenarioOptions s = tractor_coop::ScenarioOptions::fromFile(kScenarios + "/" + name + ".yaml");
  double sim_time = 0.0;
  for (auto _ : state) {
    const tractor_coop::RunResult r = tractor_coop::runScenario(s);
    sim_time = r.metrics.total_time;
    benchmark::DoNotOptimize(r.metrics.total_time);
  }
  state.counters["sim_s"] = sim_time;
  // Simulated seconds per wall second: the real-time factor.
  state.counters["realtime_factor"] =
      benchmark::Counter(sim_time * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_PaperTwoTractorAdjacentRectangle(benchmark::State& state) { runBench(state, "adjacent_rectangle"); }
void BM_PaperTwoTractorAdjacentCircle(benchmark::State& state) { runBench(state, "adjacent_circle"); }
void BM_PaperSingleTractor(benchmark::State& state) { runBench(state, "single"); }

BENCHMARK(BM_PaperTwoTractorAdjacentRectangle)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperTwoTractorAdjacentCircle)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperSingleTractor)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
