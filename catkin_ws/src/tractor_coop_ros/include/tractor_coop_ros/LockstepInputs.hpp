#pragma once

#include <map>
#include <string>
#include <vector>

namespace tractor_coop_ros {

/// What a lock-step cycle needs before it runs: a message of `input` stamped at or after `min_stamp`
/// (sim s).
struct LockstepNeed {
  std::string input;
  double min_stamp;
};

/// Which inputs of a lock-step cycle have arrived. The sim clock only guarantees that every participant
/// has processed sim time t before t + step; whether another node's message of cycle t (the ECU's pose
/// of epoch t, the server's command of cycle t - 0.1 s) has reached this node when its own cycle t runs
/// is a race between processes and threads. A cycle that waits for its inputs by stamp makes that order
/// the same in every run. An input awaited for `give_up_after` wall s without a message is given up
/// (its producer died, was frozen, or stopped publishing, e.g. on a degraded GNSS fix): the cycle runs
/// without it, and it is not awaited again until it delivers a message of the cycle it is needed for
/// (a producer that resumed behind the clock is not waited for on every cycle). ROS-free; times in s.
class LockstepInputs {
 public:
  explicit LockstepInputs(double give_up_after = 2.0);

  /// A message of `input` stamped `stamp` arrived.
  void received(const std::string& input, double stamp);
  /// A cycle starts waiting at wall time `wall_now`.
  void beginWait(double wall_now);
  /// Whether every need is met or given up at `wall_now`; needs unmet for `give_up_after` since
  /// beginWait() are given up now and listed in `given_up` (once per give-up).
  bool ready(const std::vector<LockstepNeed>& needs, double wall_now, std::vector<std::string>* given_up);
  /// Stamp of the last message of `input`, or -inf if none.
  double lastStamp(const std::string& input) const;

 private:
  struct Input {
    double stamp;
    bool given_up = false;
  };
  double give_up_after_;
  double wait_start_ = 0.0;
  std::map<std::string, Input> inputs_;
};

}  // namespace tractor_coop_ros
