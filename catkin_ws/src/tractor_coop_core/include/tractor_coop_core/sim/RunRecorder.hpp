#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tractor_coop_core/common/Pose2.hpp"
#include "tractor_coop_core/planning/CoveragePlanner.hpp"
#include "tractor_coop_core/safety/SafetyModel.hpp"
#include "tractor_coop_core/safety/TractorFootprint.hpp"
#include "tractor_coop_core/sim/Metrics.hpp"
#include "tractor_coop_core/sim/Scenario.hpp"
#include "tractor_coop_core/sim/TractorSums.hpp"

namespace tractor_coop {

/// One tractor at one recorded instant: the true pose and speed (plant / stub ECU) and what its
/// navigator reports. The recorder needs nothing else to compute the batch simulator's figures.
struct RecorderTractorSample {
  Pose2 pose;                  ///< true base_link pose in map
  double speed = 0.0;          ///< m/s, signed true speed (< 0 reversing)
  int turn_state = 0;          ///< T_F the navigator follows (0 on a pass)
  int pass_index = 0;          ///< pass ordinal of the Observation contract (worked, or being left)
  std::size_t segment = 0;     ///< index into the tractor's route segments
  bool held = false;           ///< held still by the cooperation (or link) while the route is not done
  bool route_done = false;     ///< the navigator finished its route
  double lateral_error = 0.0;  ///< m, the tracker's signed cross-track error
  int skipped_turn_steps = 0;  ///< cumulative T_F 7 -> 8 deadlock-avoidance skips taken so far
};

/// Both tractors (or RT1 alone) at sim time `t` (s since the job started).
struct RecorderSample {
  double t = 0.0;
  std::array<RecorderTractorSample, 2> tractors;  ///< [0] rt1, [1] rt2 (ignored in single mode)
  int coop_step = 0;                              ///< the server's step (0 formation, 1..4 turning)
};

/// A planned pass of one route, for the coverage check: its segment, swath and end points.
struct RecorderPass {
  std::size_t segment = 0;
  int swath = -1;
  Eigen::Vector2d start{0.0, 0.0};
  Eigen::Vector2d end{1.0, 0.0};
};

/// What a RunRecorder needs to know about the job. fromScenario() fills it from the scenario and
/// its plan, the same way the batch simulator sets up its run.
struct RunRecorderOptions {
  RunMetrics header;             ///< scenario, mode, safety_model, pass_order, seed, dt: copied into the result
  int tractors = 1;              ///< 1 (single) or 2 (formation)
  SafetyModel model = SafetyModel::Rectangle;
  std::array<TractorFootprint, 2> footprints;
  std::array<Eigen::Vector2d, 2> antennas{Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.0, 0.0)};  ///< m, in base_link
  double zone_limit = 0.5;       ///< m, the cooperation's stop limit
  double moving_speed = 0.05;    ///< m/s, |v| above which a tractor counts as moving
  double record_period = 0.5;    ///< s, time-series sampling
  int turns = 0;                 ///< turn episodes of the job (RT1's turns)
  double swath_width = 2.2;      ///< m, pass coverage needs |lateral error| below half of it
  int swaths = 0;                ///< swaths of the field
  std::array<std::vector<RecorderPass>, 2> passes;  ///< each route's passes in order
  std::array<std::size_t, 2> segments{0, 0};        ///< each route's number of segments

  /// Throws InvalidInput naming "<name>.<field>".
  void validate(const std::string& name = "recorder") const;
  /// The options for a run of `scenario` with `plan` (formation: routes rt1, rt2; single: rt1).
  static RunRecorderOptions fromScenario(const ScenarioOptions& scenario, const Plan& plan);
};

/// Computes a run's RunMetrics and time series from samples taken while it runs, with the batch
/// simulator's definitions (docs/simulator.md), so the ROS metrics recorder and the batch simulator
/// report the same figures. Each sample's state is taken to hold over the interval since the
/// previous sample (holds, waits, odometer). Plain C++: the ROS node feeds it messages.
class RunRecorder {
 public:
  explicit RunRecorder(RunRecorderOptions options);

  /// Adds the next sample; times must increase strictly (InvalidInput otherwise). Samples after
  /// every route is done are ignored.
  void add(const RecorderSample& sample);

  /// Every route is done.
  bool allDone() const;
  /// s, time of the last sample added (0 before any).
  double lastTime() const { return last_t_; }
  /// Passes finished so far over all routes, and the job's total: the progress figure.
  int passesDone() const;
  int passesTotal() const;
  /// Time of the last sample in which any tractor moved (|v| > moving_speed), s.
  double lastMotionTime() const { return last_motion_t_; }

  /// The run's metrics as of now; `failure` (e.g. "time limit ...") marks an incomplete run
  /// (deadlock = true). Efficiency fields stay NaN: they need the single-tractor run.
  RunMetrics metrics(const std::string& failure = "") const;
  /// Rows sampled every record_period.
  const std::vector<TimeSeriesRow>& series() const { return series_; }

 private:
  struct Tractor {
    TractorMetrics metrics;
    bool done = false;
    bool held = false;
    bool turning = false;
    double turn_started = 0.0, turn_held = 0.0;
    TractorSums sums;  // lateral error and turn times
    double pass_max_abs_lat = 0.0;
    const RecorderPass* eval_pass = nullptr;  // the pass being judged for coverage
    double pass_progress = 0.0;               // m, furthest point reached along it
    std::size_t segment = 0;
    Pose2 pose;
  };

  const RecorderPass* passAt(std::size_t tractor, std::size_t segment) const;
  void trackCoverage(std::size_t tractor, const RecorderTractorSample& x);
  void judgePass(std::size_t tractor);

  RunRecorderOptions o_;
  std::array<Tractor, 2> tr_;
  bool any_ = false;
  double last_t_ = 0.0;
  double last_motion_t_ = 0.0;
  double next_record_ = 0.0;
  int episode_ = -1;
  bool in_episode_ = false;
  double min_zone_, min_zone_t_, min_rect_, min_rect_t_, min_ant_, min_ant_t_, min_base_, min_zone_moving_;
  std::vector<int> coverage_;
  std::vector<TimeSeriesRow> series_;
};

}  // namespace tractor_coop
