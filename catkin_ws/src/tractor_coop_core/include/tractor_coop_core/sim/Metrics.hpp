#pragma once

#include <cstdint>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

namespace tractor_coop {

/// One tractor's figures for a whole run (see docs/simulator.md for the exact definitions).
struct TractorMetrics {
  std::string id;                      ///< "rt1", "rt2"
  double finish_time = 0.0;            ///< s, when its route was done (the run's end if never)
  bool route_done = false;             ///< the follower reached the end of its last pass
  double total_wait = 0.0;             ///< s held by the cooperation (stop command active) in the run
  std::vector<double> wait_per_turn;   ///< s held during each turn episode (index = turn ordinal)
  double mean_wait_per_turn = 0.0;     ///< s, mean of wait_per_turn (0 without turns)
  int stops = 0;                       ///< number of hold episodes (stop command rising edges)
  double lateral_rms_pass = 0.0;       ///< m, RMS of the tracker's lateral error on passes (working)
  double lateral_rms_turn = 0.0;       ///< m, RMS of the tracker's lateral error in turns
  double max_abs_lateral_pass = 0.0;   ///< m
  double distance_travelled = 0.0;     ///< m, odometer
  double turn_time_mean = 0.0;         ///< s, mean time from T_F 1 to back on a pass, holds included
  double turn_drive_time_mean = 0.0;   ///< s, the same minus the time held in the turn
  int skipped_turn_steps = 0;          ///< T_F 7 -> 8 deadlock avoidance jumps taken
};

/// Figures of a whole run: the metrics list, plus what the no-collision / coverage checks need.
struct RunMetrics {
  std::string scenario;           ///< scenario name
  std::string mode;               ///< "formation" | "single"
  std::string safety_model;       ///< "circle" | "rectangle"
  std::string pass_order;         ///< "adjacent" | "skip1" | ...
  std::uint64_t seed = 0;
  double dt = 0.0;                ///< s, integration step
  double total_time = 0.0;        ///< s, until every route is done
  int turns = 0;                  ///< turn episodes (formation: headland turns of the formation)
  std::vector<TractorMetrics> tractors;

  // Distances (formation only; NaN in single mode).
  double min_antenna_distance = std::numeric_limits<double>::quiet_NaN();       ///< m, GNSS antennas
  double min_antenna_distance_time = std::numeric_limits<double>::quiet_NaN();  ///< s
  double min_base_distance = std::numeric_limits<double>::quiet_NaN();          ///< m, base_links
  double min_zone_distance = std::numeric_limits<double>::quiet_NaN();          ///< m, safety model's zone distance
  double min_zone_distance_time = std::numeric_limits<double>::quiet_NaN();     ///< s
  double min_rect_distance = std::numeric_limits<double>::quiet_NaN();          ///< m, rectangle zones (any model)
  double min_rect_distance_time = std::numeric_limits<double>::quiet_NaN();     ///< s
  /// m, model zone distance minimum over the instants where both tractors moved (|v| > eps)
  double min_zone_distance_both_moving = std::numeric_limits<double>::quiet_NaN();
  double zone_limit = std::numeric_limits<double>::quiet_NaN();  ///< m, the cooperation's stop limit
  bool collision = false;         ///< the model's zone distance went below 0 (circle) / rectangles touched
  bool limit_violated_moving = false;  ///< below the limit while both moved
  bool deadlock = false;          ///< the deadlock detector fired or the time limit was hit
  std::string failure;            ///< why the run stopped early ("" if it completed)

  // Coverage: how many times each swath was worked (pass segments completed), by swath index.
  std::vector<int> swath_coverage;
  bool coverage_ok = false;       ///< every swath exactly once

  // Efficiency against the single-tractor run of the same field (formation only).
  double single_total_time = std::numeric_limits<double>::quiet_NaN();  ///< s, T_one
  double efficiency_improvement = std::numeric_limits<double>::quiet_NaN();  ///< E_w = T_one / T_two - 1
  /// Per robot, T_one / (N T_fleet) with N = 2 (limit 100 %; the multi-robot literature's figure).
  double efficiency_per_robot = std::numeric_limits<double>::quiet_NaN();
  // The same against the best single-tractor plan among the orders the planner offers (the
  // baseline above is the scenario's own baseline plan, the paper's adjacent single run).
  std::string best_single_plan;  ///< which plan that was ("adjacent", "skip3", ...), "" if none ran
  double best_single_total_time = std::numeric_limits<double>::quiet_NaN();      ///< s
  double efficiency_improvement_best = std::numeric_limits<double>::quiet_NaN();  ///< T_best / T_two - 1
  double efficiency_per_robot_best = std::numeric_limits<double>::quiet_NaN();    ///< T_best / (N T_two)
};

/// One recorded instant of a run (every `record_every` steps), for the CSV and the plots.
struct TimeSeriesRow {
  double t = 0.0;
  double x[2] = {0.0, 0.0}, y[2] = {0.0, 0.0}, yaw[2] = {0.0, 0.0};  ///< true base_link poses
  double v[2] = {0.0, 0.0};                                         ///< true signed speeds, m/s
  int turn_state[2] = {0, 0};                                       ///< T_F
  int held[2] = {0, 0};                                             ///< 1 while the cooperation holds it
  double lateral_error[2] = {0.0, 0.0};                             ///< m
  double antenna_distance = std::numeric_limits<double>::quiet_NaN();  ///< m
  double zone_distance = std::numeric_limits<double>::quiet_NaN();     ///< m, model's
  double rect_distance = std::numeric_limits<double>::quiet_NaN();     ///< m, rectangle zones
  double spacing = std::numeric_limits<double>::quiet_NaN();           ///< m, signed longitudinal d
  int coop_step = 0;                                                ///< 0 formation, 1..4 turning steps
};

/// Writes the metrics as a JSON object (hand-written: no JSON dependency). Non-finite numbers -> null.
void writeMetricsJson(std::ostream& out, const RunMetrics& m);
/// Same, as a string.
std::string metricsToJson(const RunMetrics& m);
/// Writes the time series as CSV with a header line; `tractors` is 1 or 2 (columns of rt2 omitted for 1).
void writeTimeSeriesCsv(std::ostream& out, const std::vector<TimeSeriesRow>& rows, int tractors);

}  // namespace tractor_coop
