#pragma once

#include <string>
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

/// One single-tractor plan a formation run is compared against: its name and planner options.
struct SinglePlanCandidate {
  std::string name;  ///< "adjacent", "skip2", ... ("(u_turn)" / "(forward)" appended for a fixed turn type)
  PlanOptions plan;
};

/// Largest skip the best-baseline search tries: skip k turns over k + 1 swaths; from 2 r / w - 1
/// swaths on (w the swath width, r the turn radius) every turn is forward, a wider jump only adds
/// headland driving.
constexpr int kMaxBaselineSkip = 4;

/// The single plans of the field a fleet run is judged against: the scenario's baseline plan first,
/// then the adjacent order and skip 1..kMaxBaselineSkip with the planner's own turn choice (auto),
/// each once.
std::vector<SinglePlanCandidate> singlePlanCandidates(const ScenarioOptions& scenario);

/// runScenario, then (formation mode with sim.baseline) the single-tractor baseline of the same
/// field, filling single_total_time and efficiency_improvement (E_w = T_one / T_two - 1, against the
/// scenario's baseline plan: the paper's adjacent single run) and efficiency_per_robot; and every
/// singlePlanCandidates plan, filling best_single_plan, best_single_total_time and the two
/// efficiencies against the fastest one that completed.
RunResult runWithBaseline(const ScenarioOptions& scenario);

/// RT1's park-out length in m (SimOptions::park_out) for `plan` (the scenario's plan): in formation
/// mode sim.park_out when >= 0, else rt1.l_rear + rt2.l_front + zone limit + hysteresis + 0.5 m past
/// the end of RT2's route, measured along RT1's last heading (on a rectangle both routes end abreast;
/// on slanted row ends RT2's may end further on, and RT1 must park clear of it); 0 in single mode.
double parkOutLength(const ScenarioOptions& scenario, const Plan& plan);

/// `route` with its last segment driven on straight by `length` m (the park-out leg: points every
/// <= 0.5 m along the last point's yaw, s continued, curvature 0). The batch simulator and the ROS
/// nodes (tractor_coop_ros::loadJob) extend RT1's route with it, so both drive the same route.
/// Unchanged when length <= 0 or the last segment has fewer than 2 points.
TractorRoute withParkOut(TractorRoute route, double length);

}  // namespace tractor_coop
