#include "tractor_coop_link_ros/EstopRelayBridge.hpp"

#include "tractor_coop_lcm/coop_command_t.hpp"
#include "tractor_coop_lcm/tractor_state_t.hpp"
#include "tractor_coop_msgs/EmergencyStop.h"
#include "tractor_coop_msgs/EmergencyStopResume.h"
#include "tractor_coop_msgs/EmergencyStopState.h"

namespace tractor_coop_link_ros {

EstopRelayBridge::EstopRelayBridge(ros::NodeHandle& nh, const std::string& node, const std::string& self,
                                   const std::string& peer, const std::string& estop_state_topic,
                                   const std::string& estop_topic, const std::string& resume_topic)
    : node_(node), self_(self), peer_(peer) {
  estop_pub_ = nh.advertise<tractor_coop_msgs::EmergencyStop>(estop_topic, 10);
  resume_pub_ = nh.advertise<tractor_coop_msgs::EmergencyStopResume>(resume_topic, 10);
  state_sub_ = nh.subscribe<tractor_coop_msgs::EmergencyStopState>(
      estop_state_topic, 10, [this](const tractor_coop_msgs::EmergencyStopState::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex_);
        local_source_ = m->source;
        relay_.local(m->engaged, m->resumes, ros::WallTime::now().toSec());
      });
}

void EstopRelayBridge::peerStateFlags(std::int32_t flags) {
  std::lock_guard<std::mutex> lock(mutex_);
  const tractor_coop::EstopAction a = relay_.incoming({(flags & tractor_coop_lcm::tractor_state_t::FLAG_ESTOP) != 0,
                                                       (flags & tractor_coop_lcm::tractor_state_t::FLAG_ESTOP_RESUME) != 0});
  if (a == tractor_coop::EstopAction::Engage) {
    tractor_coop_msgs::EmergencyStop e;
    e.header.stamp = ros::Time::now();
    e.source = "link " + peer_;
    e.reason = "emergency stop on " + peer_;
    estop_pub_.publish(e);
    ROS_ERROR("%s: emergency stop on %s: stopping %s", node_.c_str(), peer_.c_str(), self_.c_str());
  } else if (a == tractor_coop::EstopAction::Resume) {
    tractor_coop_msgs::EmergencyStopResume r;
    r.header.stamp = ros::Time::now();
    r.source = "link " + peer_;
    resume_pub_.publish(r);
    ROS_WARN("%s: emergency stop resumed on %s: resuming %s", node_.c_str(), peer_.c_str(), self_.c_str());
  }
}

std::int8_t EstopRelayBridge::commandBits() {
  std::lock_guard<std::mutex> lock(mutex_);
  const tractor_coop::EstopSignal e = relay_.outgoing(ros::WallTime::now().toSec());
  return static_cast<std::int8_t>((e.engaged ? +tractor_coop_lcm::coop_command_t::ESTOP_ENGAGED : 0) |
                                  (e.resume ? +tractor_coop_lcm::coop_command_t::ESTOP_RESUME : 0));
}

void EstopRelayBridge::peerLost() {
  std::lock_guard<std::mutex> lock(mutex_);
  relay_.peerLost();  // never resumes; a peer still e-stopped when the link returns engages this side again
}

bool EstopRelayBridge::localEngaged() {
  std::lock_guard<std::mutex> lock(mutex_);
  return relay_.localEngaged();
}

std::string EstopRelayBridge::localSource() {
  std::lock_guard<std::mutex> lock(mutex_);
  return local_source_;
}

bool EstopRelayBridge::peerEngaged() {
  std::lock_guard<std::mutex> lock(mutex_);
  return relay_.peerEngaged();
}

}  // namespace tractor_coop_link_ros
