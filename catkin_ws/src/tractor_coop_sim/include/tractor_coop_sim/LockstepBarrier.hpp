#pragma once

#include <map>
#include <string>
#include <vector>

namespace tractor_coop_sim {

/// Decides when the simulation clock may advance: only when every live participant has processed
/// everything due up to the current sim time. A participant acknowledges "processed up to stamp, next
/// due at stamp + period". One that has been silent for `silence_timeout` wall seconds after it was
/// first seen is dropped (it died or was killed; the rest of the simulation must go on, e.g. so the ECU
/// can notice a dead navigator) and re-admitted on its next acknowledgement (respawn). Plain C++: the
/// sim_clock node feeds it ROS messages and wall time.
class LockstepBarrier {
 public:
  struct Options {
    std::vector<std::string> participants;  ///< resolved node names expected to acknowledge
    double silence_timeout = 2.0;           ///< wall s without an ack before a seen participant is dropped
    double startup_timeout = 60.0;          ///< wall s for every participant to ack once
    void validate() const;
  };

  enum class State { Waiting, MayAdvance, StartupTimedOut };

  LockstepBarrier(Options options, double wall_start);

  /// Records an acknowledgement. Unknown node names are ignored (returns false).
  bool ack(const std::string& node, double stamp, double period, double wall_now);

  /// Whether the clock may move on from sim time `current`.
  State check(double current, double wall_now);

  /// Participants currently dropped for silence, and those never seen.
  std::vector<std::string> dropped() const;
  std::vector<std::string> neverSeen() const;

 private:
  struct Participant {
    bool seen = false;
    bool dropped = false;
    double stamp = 0.0;
    double period = 0.0;
    double wall_last = 0.0;
  };
  Options options_;
  double wall_start_;
  std::map<std::string, Participant> participants_;
};

}  // namespace tractor_coop_sim
