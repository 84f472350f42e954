#pragma once

#include "tractor_coop_core/sim/Metrics.hpp"

namespace tractor_coop {

/// The running sums behind a tractor's lateral-error RMS and turn-time means. The batch simulator
/// and RunRecorder (the ROS graph's metrics) each keep one per tractor, so both define and finish
/// these figures the same way.
struct TractorSums {
  double lat_sq_pass = 0.0, lat_sq_turn = 0.0;  ///< m^2, sums of squared lateral errors
  long lat_n_pass = 0, lat_n_turn = 0;          ///< samples in them
  double turn_time_sum = 0.0;                   ///< s, durations of the completed turns
  double turn_held_sum = 0.0;                   ///< s, time held in them
  int turns_done = 0;

  /// Adds one lateral-error sample `e` (m) to the pass sums (on_pass) or the turn sums.
  void addLateral(double e, bool on_pass);
  /// Adds one completed turn: its duration and the time held in it, s.
  void addTurn(double duration, double held);
  /// Sets m.lateral_rms_pass / lateral_rms_turn, mean_wait_per_turn (from m.wait_per_turn),
  /// turn_time_mean and turn_drive_time_mean; 0 where nothing was counted.
  void finish(TractorMetrics& m) const;
};

}  // namespace tractor_coop
