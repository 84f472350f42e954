// link_client (RT1): sends RT1's state to the cooperation server over the authenticated LCM link
// and republishes the server's commands for RT1 on RT1's command topic. While the link watchdog
// wants the tractor still (waiting, lost, recovering) it commands RT1 to stop itself, with reason
// "link lost": the server cannot reach RT1 then, so RT1 must not depend on it to stop. It also
// relays the emergency stop both ways (EstopRelay, docs/faults.md): RT1's latch (estop_state) goes
// to the server in the state flags, the server's e-stop / resume arrive in the commands and are
// published on RT1's estop / estop_resume.
#include <ros/ros.h>

#include <mutex>
#include <optional>

#include "tractor_coop_link/EstopRelay.hpp"
#include "tractor_coop_link_ros/Conversions.hpp"
#include "tractor_coop_link_ros/LinkEndpoint.hpp"
#include "tractor_coop_link_ros/LinkNodeOptions.hpp"
#include "tractor_coop_msgs/EmergencyStop.h"
#include "tractor_coop_msgs/EmergencyStopResume.h"
#include "tractor_coop_msgs/EmergencyStopState.h"
#include "tractor_coop_ros/Params.hpp"

namespace {

using tractor_coop_link_ros::kLinkLostReason;

}  // namespace

int main(int argc, char** argv) {
  return tractor_coop_ros::runNode(argc, argv, "link_client", [](ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    const auto options = tractor_coop_link_ros::readLinkNodeOptions(pnh, "rt1", "rt2");
    const std::string self = options.self();
    const std::string peer = options.peer();
    tractor_coop_link_ros::LinkEndpoint endpoint(options.endpoint, nh);
    ros::Publisher command_pub = nh.advertise<tractor_coop_msgs::CoopCommand>("coop/command", 10);
    ros::Publisher peer_state_pub = nh.advertise<tractor_coop_msgs::TractorState>("peer/state", 10);

    std::mutex mutex;  // server command and hold state, shared by the link thread and ROS callbacks
    std::optional<tractor_coop::CooperationCommand> server_command;
    ros::Time server_stamp;  // when the server decided it (its clock): a lock-stepped navigator waits by it
    bool link_stop = true;
    std::string link_state = "waiting";
    tractor_coop::EstopRelay estop_relay;
    ros::Publisher estop_pub = nh.advertise<tractor_coop_msgs::EmergencyStop>("estop", 10);
    ros::Publisher resume_pub = nh.advertise<tractor_coop_msgs::EmergencyStopResume>("estop_resume", 10);
    const std::string relay_source = "link " + peer;

    // The command RT1's navigator gets: the server's, overridden by a stop while the link is not healthy.
    const auto publishEffective = [&]() {
      tractor_coop::CooperationCommand c;
      ros::Time stamp = ros::Time::now();
      if (link_stop) {
        if (server_command) c = *server_command;
        c.stop = true;
        c.skip_turn_step = false;
        c.wait_reason = link_state == "lost" ? kLinkLostReason : std::string(kLinkLostReason) + " (" + link_state + ")";
      } else if (server_command) {
        c = *server_command;
        if (!server_stamp.isZero()) stamp = server_stamp;
      } else {
        c.stop = true;
        c.wait_reason = "no command from " + peer + " yet";
      }
      command_pub.publish(tractor_coop_link_ros::toMessage(c, self, stamp));
    };

    endpoint.onCommand([&](const tractor_coop_lcm::coop_command_t& m) {
      std::lock_guard<std::mutex> lock(mutex);
      const bool previous = server_command ? server_command->stop : true;
      server_command = tractor_coop_link_ros::fromLcm(m, previous);
      server_stamp = m.stamp_ns > 0 ? ros::Time().fromNSec(static_cast<std::uint64_t>(m.stamp_ns)) : ros::Time();
      publishEffective();
      const tractor_coop::EstopAction a = estop_relay.incoming(
          {(m.estop & tractor_coop_lcm::coop_command_t::ESTOP_ENGAGED) != 0,
           (m.estop & tractor_coop_lcm::coop_command_t::ESTOP_RESUME) != 0});
      if (a == tractor_coop::EstopAction::Engage) {
        tractor_coop_msgs::EmergencyStop e;
        e.header.stamp = ros::Time::now();
        e.source = relay_source;
        e.reason = "emergency stop on " + peer;
        estop_pub.publish(e);
        ROS_ERROR_STREAM("link_client " << self << ": emergency stop from " << peer << ": stopping " << self);
      } else if (a == tractor_coop::EstopAction::Resume) {
        tractor_coop_msgs::EmergencyStopResume r;
        r.header.stamp = ros::Time::now();
        r.source = relay_source;
        resume_pub.publish(r);
        ROS_WARN_STREAM("link_client " << self << ": emergency stop resumed on " << peer << ": resuming " << self);
      }
      server_command->skip_turn_step = false;  // a skip is acted on once; never repeat it from the hold
    });
    endpoint.onState([&](const tractor_coop_lcm::tractor_state_t& s) {
      peer_state_pub.publish(tractor_coop_link_ros::fromLcm(s, peer, options.map_frame));
    });
    endpoint.onStopChange([&](bool stop, const std::string& state) {
      std::lock_guard<std::mutex> lock(mutex);
      link_stop = stop;
      link_state = state;
      if (stop) estop_relay.peerLost();  // never resumes; a peer still stopped on return engages again
      if (stop)
        ROS_WARN_STREAM("link_client " << self << ": link " << state << ": commanding " << self << " to stop");
      else
        ROS_INFO_STREAM("link_client " << self << ": link healthy: passing " << peer << "'s commands on again");
      publishEffective();
    });

    ros::Subscriber state_sub = nh.subscribe<tractor_coop_msgs::TractorState>(
        "state", 10, [&](const tractor_coop_msgs::TractorState::ConstPtr& m) {
          tractor_coop_lcm::tractor_state_t s = tractor_coop_link_ros::toLcm(*m, endpoint.stopRequired());
          tractor_coop::EstopSignal e;
          {
            std::lock_guard<std::mutex> lock(mutex);
            e = estop_relay.outgoing(ros::WallTime::now().toSec());
          }
          if (e.engaged) s.flags |= tractor_coop_lcm::tractor_state_t::FLAG_ESTOP;
          if (e.resume) s.flags |= tractor_coop_lcm::tractor_state_t::FLAG_ESTOP_RESUME;
          endpoint.sendState(s);
        });
    ros::Subscriber estop_state_sub = nh.subscribe<tractor_coop_msgs::EmergencyStopState>(
        "estop_state", 10, [&](const tractor_coop_msgs::EmergencyStopState::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex);
          estop_relay.local(m->engaged, m->resumes, ros::WallTime::now().toSec());
        });
    // Keeps the stop in force while held (a navigator that starts late still gets it).
    ros::WallTimer hold_timer = nh.createWallTimer(ros::WallDuration(options.hold_period), [&](const ros::WallTimerEvent&) {
      std::lock_guard<std::mutex> lock(mutex);
      if (link_stop || !server_command) publishEffective();
    });

    endpoint.start();
    ROS_INFO("link_client %s <-> %s on %s, watchdog %.2f s, resume after %.2f s", self.c_str(), peer.c_str(),
             options.endpoint.config.lcm_url.c_str(), options.endpoint.config.options.watchdog.timeout_s,
             options.endpoint.config.options.watchdog.resume_after_s);
    ros::spin();
    endpoint.stop();
  });
}
