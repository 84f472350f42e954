#include "tractor_coop_ros/SimAcknowledger.hpp"

#include "tractor_coop_msgs/SimAck.h"

namespace tractor_coop_ros {

SimAcknowledger::SimAcknowledger(ros::NodeHandle& nh, double period) : period_(period) {
  enabled_ = ros::Time::isSimTime();
  if (!enabled_) return;
  pub_ = nh.advertise<tractor_coop_msgs::SimAck>("/sim/ack", 10);
  resend_ = nh.createWallTimer(ros::WallDuration(0.2), [this](const ros::WallTimerEvent&) {
    if (any_) publish();
  });
}

void SimAcknowledger::done(const ros::Time& processed_up_to) {
  if (!enabled_) return;
  last_ = processed_up_to;
  any_ = true;
  publish();
}

void SimAcknowledger::publish() {
  tractor_coop_msgs::SimAck ack;
  ack.node = ros::this_node::getName();
  ack.stamp = last_;
  ack.period = period_;
  pub_.publish(ack);
}

ros::Time cycleTime(const ros::TimerEvent& event, double period) {
  return (event.current_real - event.current_expected).toSec() > period ? event.current_real : event.current_expected;
}

}  // namespace tractor_coop_ros
