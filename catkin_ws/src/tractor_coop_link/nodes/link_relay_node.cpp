// link_relay (RT2, before the cooperation server exists or to test the link alone): relays RT1's
// state from the link into RT2's ROS graph (`rt1/state`) and commands for RT1 published in RT2's
// graph (`rt1/coop/command`) back over the link; sends RT2's own `state` to RT1 as well. While
// the link watchdog wants the tractors still it commands RT2 to stop (`coop/command`, reason
// "link lost") and releases it once the link is healthy again. It relays the emergency stop both ways
// as the server does (EstopRelayBridge, docs/faults.md): RT2's latch (`estop_state`) goes to RT1 in the
// commands' estop bits, RT1's state flags engage / resume RT2 on `estop` / `estop_resume`.
#include <ros/ros.h>

#include <mutex>

#include "tractor_coop_link_ros/Conversions.hpp"
#include "tractor_coop_link_ros/EstopRelayBridge.hpp"
#include "tractor_coop_link_ros/LinkEndpoint.hpp"
#include "tractor_coop_link_ros/LinkNodeOptions.hpp"
#include "tractor_coop_ros/Params.hpp"

int main(int argc, char** argv) {
  return tractor_coop_ros::runNode(argc, argv, "link_relay", [](ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    const auto options = tractor_coop_link_ros::readLinkNodeOptions(pnh, "rt2", "rt1");
    const std::string self = options.self();
    const std::string peer = options.peer();
    tractor_coop_link_ros::LinkEndpoint endpoint(options.endpoint, nh);
    ros::Publisher peer_state_pub = nh.advertise<tractor_coop_msgs::TractorState>(peer + "/state", 10);
    ros::Publisher own_command_pub = nh.advertise<tractor_coop_msgs::CoopCommand>("coop/command", 10);
    std::mutex mutex;  // link_stop and RT2's command publications (link thread and hold timer)
    bool link_stop = true;

    const auto commandOwn = [&](bool stop) {
      tractor_coop::CooperationCommand c;
      c.stop = stop;
      if (stop) c.wait_reason = tractor_coop_link_ros::kLinkLostReason;
      own_command_pub.publish(tractor_coop_link_ros::toMessage(c, self, ros::Time::now()));
    };
    tractor_coop_link_ros::EstopRelayBridge estop(nh, "link_relay " + self, self, peer);

    endpoint.onState([&](const tractor_coop_lcm::tractor_state_t& s) {
      estop.peerStateFlags(s.flags);
      peer_state_pub.publish(tractor_coop_link_ros::fromLcm(s, peer, options.map_frame));
    });
    endpoint.onStopChange([&](bool stop, const std::string& state) {
      if (stop) estop.peerLost();
      std::lock_guard<std::mutex> lock(mutex);
      link_stop = stop;
      if (stop)
        ROS_WARN_STREAM("link_relay " << self << ": link " << state << ": commanding " << self << " to stop");
      else
        ROS_INFO_STREAM("link_relay " << self << ": link healthy: " << self << " may resume");
      commandOwn(stop);
    });
    ros::Subscriber command_sub = nh.subscribe<tractor_coop_msgs::CoopCommand>(
        peer + "/coop/command", 10, [&](const tractor_coop_msgs::CoopCommand::ConstPtr& m) {
          tractor_coop_lcm::coop_command_t c = tractor_coop_link_ros::toLcm(
              tractor_coop_link_ros::fromMessage(*m), static_cast<std::int64_t>(m->header.stamp.toNSec()));
          c.estop = estop.commandBits();
          endpoint.sendCommand(c);
        });
    ros::Subscriber state_sub = nh.subscribe<tractor_coop_msgs::TractorState>(
        "state", 10, [&](const tractor_coop_msgs::TractorState::ConstPtr& m) {
          endpoint.sendState(tractor_coop_link_ros::toLcm(*m, endpoint.stopRequired()));
        });
    ros::WallTimer hold_timer = nh.createWallTimer(ros::WallDuration(options.hold_period), [&](const ros::WallTimerEvent&) {
      std::lock_guard<std::mutex> lock(mutex);  // never a stale stop after the release
      if (link_stop) commandOwn(true);
    });

    endpoint.start();
    ROS_INFO("link_relay %s <-> %s on %s", self.c_str(), peer.c_str(), options.endpoint.config.lcm_url.c_str());
    ros::spin();
    endpoint.stop();
  });
}
