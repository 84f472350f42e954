// link_client (RT1): sends RT1's state to the cooperation server over the authenticated LCM link
// and republishes the server's commands for RT1 on RT1's command topic. While the link watchdog
// wants the tractor still (waiting, lost, recovering) it commands RT1 to stop itself, with reason
// "link lost": the server cannot reach RT1 then, so RT1 must not depend on it to stop.
#include <ros/ros.h>

#include <mutex>
#include <optional>

#include "tractor_coop_link_ros/Conversions.hpp"
#include "tractor_coop_link_ros/LinkEndpoint.hpp"
#include "tractor_coop_ros/Params.hpp"

namespace {

using tractor_coop_link_ros::kLinkLostReason;

}  // namespace

int main(int argc, char** argv) {
  return tractor_coop_ros::runNode(argc, argv, "link_client", [](ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    const auto options = tractor_coop_link_ros::readLinkEndpointOptions(pnh, "rt1", "rt2");
    const std::string self = options.config.options.self_id;
    const std::string peer = options.config.options.peer_id;
    const std::string frame = tractor_coop_ros::optionalParam<std::string>(pnh, "map_frame", "map");
    const double hold_period = tractor_coop_ros::optionalParam<double>(pnh, "hold_period", 0.1);
    tractor_coop::requireInRange(pnh.resolveName("hold_period"), hold_period, 0.01, 1.0);

    tractor_coop_link_ros::LinkEndpoint endpoint(options, nh);
    ros::Publisher command_pub = nh.advertise<tractor_coop_msgs::CoopCommand>("coop/command", 10);
    ros::Publisher peer_state_pub = nh.advertise<tractor_coop_msgs::TractorState>("peer/state", 10);

    std::mutex mutex;  // server command and hold state, shared by the link thread and ROS callbacks
    std::optional<tractor_coop::CooperationCommand> server_command;
    bool link_stop = true;
    std::string link_state = "waiting";

    // The command RT1's navigator gets: the server's, overridden by a stop while the link is not healthy.
    const auto publishEffective = [&]() {
      tractor_coop::CooperationCommand c;
      if (link_stop) {
        if (server_command) c = *server_command;
        c.stop = true;
        c.skip_turn_step = false;
        c.wait_reason = link_state == "lost" ? kLinkLostReason : std::string(kLinkLostReason) + " (" + link_state + ")";
      } else if (server_command) {
        c = *server_command;
      } else {
        c.stop = true;
        c.wait_reason = "no command from " + peer + " yet";
      }
      command_pub.publish(tractor_coop_link_ros::toMessage(c, self, ros::Time::now()));
    };

    endpoint.onCommand([&](const tractor_coop_lcm::coop_command_t& m) {
      std::lock_guard<std::mutex> lock(mutex);
      const bool previous = server_command ? server_command->stop : true;
      server_command = tractor_coop_link_ros::fromLcm(m, previous);
      publishEffective();
      server_command->skip_turn_step = false;  // a skip is acted on once; never repeat it from the hold
    });
    endpoint.onState([&](const tractor_coop_lcm::tractor_state_t& s) {
      peer_state_pub.publish(tractor_coop_link_ros::fromLcm(s, peer, frame));
    });
    endpoint.onStopChange([&](bool stop, const std::string& state) {
      std::lock_guard<std::mutex> lock(mutex);
      link_stop = stop;
      link_state = state;
      if (stop)
        ROS_WARN_STREAM("link_client " << self << ": link " << state << ": commanding " << self << " to stop");
      else
        ROS_INFO_STREAM("link_client " << self << ": link healthy: passing " << peer << "'s commands on again");
      publishEffective();
    });

    ros::Subscriber state_sub = nh.subscribe<tractor_coop_msgs::TractorState>(
        "state", 10, [&](const tractor_coop_msgs::TractorState::ConstPtr& m) {
          endpoint.sendState(tractor_coop_link_ros::toLcm(*m, endpoint.stopRequired()));
        });
    // Keeps the stop in force while held (a navigator that starts late still gets it).
    ros::WallTimer hold_timer = nh.createWallTimer(ros::WallDuration(hold_period), [&](const ros::WallTimerEvent&) {
      std::lock_guard<std::mutex> lock(mutex);
      if (link_stop || !server_command) publishEffective();
    });

    endpoint.start();
    ROS_INFO("link_client %s <-> %s on %s, watchdog %.2f s, resume after %.2f s", self.c_str(), peer.c_str(),
             options.config.lcm_url.c_str(), options.config.options.watchdog.timeout_s,
             options.config.options.watchdog.resume_after_s);
    ros::spin();
    endpoint.stop();
  });
}
