// tractor_coop_batch: runs one scenario in the deterministic batch simulator and writes
// metrics.json and timeseries.csv into the output directory.
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "tractor_coop_core/common/CommandLine.hpp"
#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/sim/BatchSimulator.hpp"

namespace {

void usage(std::ostream& out) {
  out << "usage: tractor_coop_batch --scenario FILE --out DIR [--config-dir DIR] [--seed N] [--no-baseline]\n"
         "       tractor_coop_batch --scenario FILE --print-ranges [--config-dir DIR]\n"
         "Runs the scenario to the end and writes DIR/metrics.json and DIR/timeseries.csv.\n"
         "--print-ranges loads the scenario and prints every range its values were checked against,\n"
         "one line each: file, key, lowest, highest, int|real (tab-separated; a key checked twice\n"
         "is printed with the intersection), then exits 0 (2 when the scenario is refused).\n"
         "Relative file names in the scenario are looked up next to it, then in --config-dir\n"
         "(default: the scenario directory's parent). Exit 0 on a complete run without collision or\n"
         "deadlock, 1 on a failed run (metrics are still written), 2 on bad usage or input.\n";
}

bool makeDir(const std::string& dir) {
  std::string partial;
  for (std::size_t i = 0; i <= dir.size(); ++i) {
    if (i == dir.size() || dir[i] == '/') {
      if (!partial.empty() && ::mkdir(partial.c_str(), 0775) != 0 && errno != EEXIST) return false;
    }
    if (i < dir.size()) partial += dir[i];
  }
  return true;
}

// Loads the scenario while recording the checked ranges and prints them (intersected per key).
int printRanges(const std::string& scenario_file, const std::string& config_dir) {
  std::vector<tractor_coop::CheckedRange> merged;
  try {
    tractor_coop::RangeRecorder recorder;
    tractor_coop::ScenarioOptions::fromFile(scenario_file, config_dir);
    for (const auto& r : recorder.ranges()) {
      auto same = std::find_if(merged.begin(), merged.end(),
                               [&](const tractor_coop::CheckedRange& m) { return m.file == r.file && m.name == r.name; });
      if (same == merged.end()) {
        merged.push_back(r);
      } else {
        same->lo = std::max(same->lo, r.lo);
        same->hi = std::min(same->hi, r.hi);
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "tractor_coop_batch: " << e.what() << "\n";
    return 2;
  }
  for (const auto& r : merged) {
    std::cout << r.file << '\t' << r.name << '\t' << tractor_coop::formatValue(r.lo) << '\t'
              << tractor_coop::formatValue(r.hi) << '\t' << (r.integer ? "int" : "real") << '\n';
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_file, out_dir, config_dir;
  long long seed = -1;
  bool no_baseline = false, print_ranges = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* opt) -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "tractor_coop_batch: " << opt << " needs a value\n";
        usage(std::cerr);
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--scenario") {
      scenario_file = value("--scenario");
    } else if (a == "--out") {
      out_dir = value("--out");
    } else if (a == "--config-dir") {
      config_dir = value("--config-dir");
    } else if (a == "--seed") {
      const std::string s = value("--seed");
      try {
        seed = static_cast<long long>(tractor_coop::parseUnsignedArg("--seed", s, tractor_coop::SimOptions::kMaxSeed));
      } catch (const tractor_coop::InvalidInput& e) {
        std::cerr << "tractor_coop_batch: " << e.what() << "\n";
        return 2;
      }
    } else if (a == "--no-baseline") {
      no_baseline = true;
    } else if (a == "--print-ranges") {
      print_ranges = true;
    } else if (a == "-h" || a == "--help") {
      usage(std::cout);
      return 0;
    } else {
      std::cerr << "tractor_coop_batch: unknown argument " << a << "\n";
      usage(std::cerr);
      return 2;
    }
  }
  if (scenario_file.empty() || (out_dir.empty() && !print_ranges)) {
    usage(std::cerr);
    return 2;
  }
  if (print_ranges) return printRanges(scenario_file, config_dir);
  try {
    tractor_coop::ScenarioOptions scenario = tractor_coop::ScenarioOptions::fromFile(scenario_file, config_dir);
    if (seed >= 0) scenario.sim.seed = static_cast<std::uint64_t>(seed);
    if (no_baseline) scenario.sim.baseline = false;
    const tractor_coop::RunResult result = tractor_coop::runWithBaseline(scenario);
    if (!makeDir(out_dir)) {
      std::cerr << "tractor_coop_batch: --out = " << out_dir << ": cannot create (" << std::strerror(errno) << ")\n";
      return 2;
    }
    {
      std::ofstream json(out_dir + "/metrics.json");
      tractor_coop::writeMetricsJson(json, result.metrics);
      std::ofstream csv(out_dir + "/timeseries.csv");
      tractor_coop::writeTimeSeriesCsv(csv, result.series, scenario.mode == tractor_coop::ScenarioOptions::Mode::Formation ? 2 : 1);
      if (!json || !csv) {
        std::cerr << "tractor_coop_batch: writing into " << out_dir << " failed\n";
        return 2;
      }
    }
    const tractor_coop::RunMetrics& m = result.metrics;
    std::cout << m.scenario << ": total " << m.total_time << " s";
    for (const auto& t : m.tractors) std::cout << ", " << t.id << " wait/turn " << t.mean_wait_per_turn << " s";
    if (m.mode == "formation")
      std::cout << ", E_w " << m.efficiency_improvement << ", min zone " << m.min_zone_distance << " m";
    std::cout << (m.failure.empty() ? "" : ", FAILED: " + m.failure) << "\n";
    if (m.mode == "formation" && !std::isnan(m.single_total_time)) {
      // Both efficiency definitions, against the scenario's own baseline and the best single plan.
      const auto pct = [](double v) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.1f %%", 100.0 * v);
        return std::isnan(v) ? std::string("n/a") : std::string(buf);
      };
      std::cout << "  against the scenario's single baseline (" << m.single_total_time << " s): E_w = T_one / T_fleet - 1 = "
                << pct(m.efficiency_improvement) << ", per robot T_one / (N T_fleet) = " << pct(m.efficiency_per_robot) << "\n"
                << "  against the best single-tractor plan (" << (m.best_single_plan.empty() ? "none" : m.best_single_plan)
                << ", " << m.best_single_total_time << " s): E_w = " << pct(m.efficiency_improvement_best)
                << ", per robot = " << pct(m.efficiency_per_robot_best) << "\n";
    }
    const bool ok = m.failure.empty() && !m.collision && !m.deadlock && m.coverage_ok && !m.limit_violated_moving;
    return ok ? 0 : 1;
  } catch (const tractor_coop::InvalidInput& e) {
    std::cerr << "tractor_coop_batch: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "tractor_coop_batch: error: " << e.what() << "\n";
    return 2;
  }
}
