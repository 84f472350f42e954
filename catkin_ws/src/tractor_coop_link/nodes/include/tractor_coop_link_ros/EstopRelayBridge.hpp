#pragma once

#include <ros/ros.h>

#include <cstdint>
#include <mutex>
#include <string>

#include "tractor_coop_link/EstopRelay.hpp"

namespace tractor_coop_link_ros {

/// RT2's end of the emergency stop relay over the link (docs/faults.md), shared by the cooperation
/// server and link_relay: RT2's navigator latch comes in on `estop_state`, RT1's state flags engage or
/// resume RT2 on `estop` / `estop_resume` (source "link <peer>"), and the commands to RT1 carry RT2's
/// latch in their estop bits. The policy is the ROS-free EstopRelay; this class owns its topics and its
/// lock (the link thread and ROS callbacks both use it).
class EstopRelayBridge {
 public:
  /// Topic names relative to `nh` (remapped in the launch files); `node` names the log lines' sender.
  EstopRelayBridge(ros::NodeHandle& nh, const std::string& node, const std::string& self, const std::string& peer,
                   const std::string& estop_state_topic = "estop_state", const std::string& estop_topic = "estop",
                   const std::string& resume_topic = "estop_resume");

  /// A state received from the peer: engages or resumes this side on the edges of its flags.
  void peerStateFlags(std::int32_t flags);
  /// The estop bits for the next command to the peer.
  std::int8_t commandBits();
  /// The link is lost: forget the peer's last signal (nothing is resumed).
  void peerLost();

  /// This side's latch as last reported (engaged, source) and the peer's last signal.
  bool localEngaged();
  std::string localSource();
  bool peerEngaged();

 private:
  std::string node_, self_, peer_;
  std::mutex mutex_;
  tractor_coop::EstopRelay relay_;
  std::string local_source_;
  ros::Publisher estop_pub_, resume_pub_;
  ros::Subscriber state_sub_;
};

}  // namespace tractor_coop_link_ros
