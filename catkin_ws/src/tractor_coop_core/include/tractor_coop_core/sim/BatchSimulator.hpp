#pragma once

#include <vector>

#include "tractor_coop_core/sim/Metrics.hpp"
#include "tractor_coop_core/sim/Scenario.hpp"

namespace tractor_coop {

/// Everything one batch run produced.
struct RunResult {
  RunMetrics metrics;
  std::vector<TimeSeriesRow> series;  ///< sampled every sim.record_period
};

/// Runs a scenario to the end in one process with a fixed step, using the same core classes the
/// nodes use: VehiclePlant, GnssImuSensor, RouteFollower (tracker and turn executor), and in
/// formation mode TurningCooperation (formation control, the four turning steps, deadlock
/// detector) at its own fixed rate. Step order: sensors -> cooperation (every coop_period) ->
/// route followers -> plants. Deterministic: the same scenario (seed included) gives bit-identical
/// results. A deadlock or the time limit ends the run with metrics.failure set, not an exception;
/// invalid options throw InvalidInput.
RunResult runScenario(const ScenarioOptions& scenario);

/// runScenario, then (formation mode with sim.baseline) the single-tractor baseline of the same
/// field, filling single_total_time and efficiency_improvement (E_w = T_one / T_two - 1).
RunResult runWithBaseline(const ScenarioOptions& scenario);

}  // namespace tractor_coop
