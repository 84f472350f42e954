#pragma once

#include <ros/ros.h>

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "tractor_coop_ros/LockstepInputs.hpp"

namespace tractor_coop_ros {

/// A node's periodic cycle on the lock-step sim clock, run only once the messages it needs for that
/// cycle have arrived (LockstepInputs: by stamp, with a wall-time give-up). The node's timer calls
/// due(t); its subscribers call received() for each input message; run(t) does the cycle's work and
/// acknowledges it (SimAcknowledger), so the clock never passes t before the cycle ran on its inputs.
/// Disabled (field operation, or no lock step asked for), due(t) runs at once. Single-threaded: call
/// everything from the node's spinner thread; another thread (the link) uses post().
class LockstepCycle {
 public:
  using Needs = std::function<std::vector<LockstepNeed>(const ros::Time& t)>;
  using Run = std::function<void(const ros::Time& t)>;

  LockstepCycle(ros::NodeHandle& nh, bool enabled, Needs needs, Run run, double give_up_after = 2.0);

  /// The timer's cycle at t: runs it when its inputs are there, else keeps it pending. A new cycle
  /// while one is pending runs the pending one first, with what it has.
  void due(const ros::Time& t);
  /// A message of `input` stamped `stamp` arrived; runs the pending cycle if that completed it.
  void received(const std::string& input, const ros::Time& stamp);
  /// received() from another thread: queued to the spinner thread.
  void post(const std::string& input, const ros::Time& stamp);
  bool enabled() const { return enabled_; }

 private:
  void tryRun(bool force);
  bool enabled_;
  Needs needs_;
  Run run_;
  LockstepInputs inputs_;
  std::optional<ros::Time> pending_;
  ros::WallTimer give_up_timer_;
};

}  // namespace tractor_coop_ros
