#pragma once

#include <ros/ros.h>

namespace tractor_coop_ros {

/// Tells the lock-step sim clock (tractor_coop_sim/sim_clock) that this node has processed its
/// periodic work up to a sim time. Call done(now) at the end of the node's main timer callback.
/// Does nothing when /use_sim_time is false (field operation).
class SimAcknowledger {
 public:
  SimAcknowledger(ros::NodeHandle& nh, double period);
  void done(const ros::Time& processed_up_to);

 private:
  void publish();
  bool enabled_ = false;
  double period_;
  ros::Time last_;
  bool any_ = false;
  ros::Publisher pub_;
  ros::WallTimer resend_;  // re-sends the last ack: a lost or early ack must not stall the clock
};

/// The time a periodic timer callback stands for: the nominal `current_expected`, unless the timer fell
/// more than a period behind the clock (a node started before the first /clock message, so the timer
/// began at time 0, or a process that was frozen): roscpp then fires once with the stale expected time
/// before it resets, and that cycle is stamped `current_real` instead of a time long past.
ros::Time cycleTime(const ros::TimerEvent& event, double period);

}  // namespace tractor_coop_ros
