// tractor_coop_server (RT2): the cooperation server. Gets RT1's state over the authenticated link
// and RT2's locally, runs the core's turning cooperation at a fixed rate (CooperationServer), sends
// RT1's command over the link and RT2's on the local topic, and publishes the safety status. Works
// on wall time and on the lock-step sim clock (SimAcknowledger after each cycle). Relays the
// emergency stop between RT2's navigator (rt2/estop_state in, rt2/estop / rt2/estop_resume out) and RT1
// (EstopRelayBridge: the command's estop bits out, RT1's state flags in); docs/faults.md.
#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>

#include <mutex>

#include "tractor_coop_link_ros/Conversions.hpp"
#include "tractor_coop_link_ros/EstopRelayBridge.hpp"
#include "tractor_coop_link_ros/LinkEndpoint.hpp"
#include "tractor_coop_msgs/SafetyStatus.h"
#include "tractor_coop_ros/Job.hpp"
#include "tractor_coop_ros/LockstepCycle.hpp"
#include "tractor_coop_ros/Params.hpp"
#include "tractor_coop_ros/SimAcknowledger.hpp"
#include "tractor_coop_server/CooperationServer.hpp"

namespace {

using tractor_coop_ros::optionalParam;
using tractor_coop_ros::requireParam;

}  // namespace

int main(int argc, char** argv) {
  return tractor_coop_ros::runNode(argc, argv, "tractor_coop_server", [](ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    const std::string scenario_file = requireParam<std::string>(pnh, "scenario_file");
    const tractor_coop_ros::Job job = tractor_coop_ros::loadJob(pnh.resolveName("scenario_file"), scenario_file);
    if (job.scenario.mode != tractor_coop::ScenarioOptions::Mode::Formation)
      tractor_coop::failInput(pnh.resolveName("scenario_file"), scenario_file, "is not a formation (two tractor) job");
    tractor_coop_server::ServerOptions so;
    const double rate = optionalParam<double>(pnh, "rate", 1.0 / job.scenario.sim.coop_period);
    tractor_coop::requireInRange(pnh.resolveName("rate"), rate, 1.0, 100.0);
    so.period = 1.0 / rate;
    so.state_timeout = optionalParam<double>(pnh, "state_timeout", so.state_timeout);
    tractor_coop::requireInRange(pnh.resolveName("state_timeout"), so.state_timeout, so.period, 10.0);
    so.rt1_antenna = job.scenario.rt1.gnss.antenna_offset.head<2>();
    so.rt2_antenna = job.scenario.rt2.gnss.antenna_offset.head<2>();
    const std::string frame = optionalParam<std::string>(pnh, "map_frame", "map");
    // Lock step on one sim clock (sim_pair.launch): the cycle at t waits for both tractors' states of
    // their cycle t. Not between two hosts: RT1's stamps are on the other host's clock.
    const bool lockstep_states = optionalParam<bool>(pnh, "lockstep_states", false);
    const auto link_options = tractor_coop_link_ros::readLinkEndpointOptions(pnh, "rt2", "rt1");
    const std::string self = link_options.config.options.self_id;
    const std::string peer = link_options.config.options.peer_id;
    if (self != "rt2" || peer != "rt1")
      tractor_coop::failInput(pnh.resolveName("self_id"), self + "/" + peer, "the server runs on rt2 and pairs with rt1");

    tractor_coop_server::CooperationServer server(so, job.scenario.cooperation, job.scenario.formation,
                                                  job.scenario.rt1.footprint, job.scenario.rt2.footprint,
                                                  job.route(pnh.resolveName("scenario_file"), "rt1"),
                                                  job.route(pnh.resolveName("scenario_file"), "rt2"));
    std::mutex mutex;  // the server: link thread (RT1 state) and ROS callbacks

    tractor_coop_link_ros::LinkEndpoint endpoint(link_options, nh);
    ros::Publisher rt1_state_pub = nh.advertise<tractor_coop_msgs::TractorState>("rt1/state", 10);
    ros::Publisher rt1_cmd_pub = nh.advertise<tractor_coop_msgs::CoopCommand>("rt1/coop/command", 10);
    ros::Publisher rt2_cmd_pub = nh.advertise<tractor_coop_msgs::CoopCommand>("rt2/coop/command", 10);
    ros::Publisher status_pub = nh.advertise<tractor_coop_msgs::SafetyStatus>("safety_status", 10);
    tractor_coop_ros::SimAcknowledger ack(nh, so.period);
    std::function<void(const ros::Time&)> runCycle;
    tractor_coop_ros::LockstepCycle cycle(
        nh, lockstep_states,
        [](const ros::Time& t) {
          return std::vector<tractor_coop_ros::LockstepNeed>{{"rt1/state", t.toSec() - 1e-6}, {"rt2/state", t.toSec() - 1e-6}};
        },
        [&](const ros::Time& t) { runCycle(t); });
    const tractor_coop_server::PassTable rt1_passes(job.route("scenario_file", "rt1"));

    // Emergency stop relay (RT2's latch <-> RT1 over the link), on the link thread and ROS callbacks.
    tractor_coop_link_ros::EstopRelayBridge estop(nh, "server", self, peer, "rt2/estop_state", "rt2/estop",
                                                  "rt2/estop_resume");

    endpoint.onState([&](const tractor_coop_lcm::tractor_state_t& s) {
      estop.peerStateFlags(s.flags);
      tractor_coop_msgs::TractorState m = tractor_coop_link_ros::fromLcm(s, peer, frame);
      tractor_coop::TractorObservation o = tractor_coop_link_ros::toObservation(m);
      rt1_passes.fill(o);  // the wire has no pass geometry; republish it filled in
      m.pass_start.x = o.pass_start.x();
      m.pass_start.y = o.pass_start.y();
      m.pass_end.x = o.pass_end.x();
      m.pass_end.y = o.pass_end.y();
      {
        std::lock_guard<std::mutex> lock(mutex);
        server.observeRt1(o, ros::Time::now().toSec());
      }
      rt1_state_pub.publish(m);
      cycle.post("rt1/state", m.header.stamp);  // the link thread: the cycle runs on the spinner
    });
    // The cycle holds both on link loss anyway; this stops RT2 at once instead of at the next cycle.
    // Serialises RT2's command publications: a cycle that read "healthy" just before the loss
    // publishes before this stop, never after it.
    std::mutex publish_mutex;
    endpoint.onStopChange([&](bool stop, const std::string& state) {
      if (!stop) return;
      estop.peerLost();  // never resumes; RT1 still e-stopped when the link returns engages RT2 again
      std::lock_guard<std::mutex> lock(publish_mutex);
      tractor_coop::CooperationCommand hold;
      hold.stop = true;
      hold.wait_reason = "link lost";
      rt2_cmd_pub.publish(tractor_coop_link_ros::toMessage(hold, "rt2", ros::Time::now()));
      ROS_WARN_STREAM("server: link " << state << ": commanding rt2 to stop");
    });
    ros::Subscriber rt2_sub = nh.subscribe<tractor_coop_msgs::TractorState>(
        "rt2/state", 10, [&](const tractor_coop_msgs::TractorState::ConstPtr& m) {
          {
            std::lock_guard<std::mutex> lock(mutex);
            server.observeRt2(tractor_coop_link_ros::toObservation(*m), ros::Time::now().toSec());
          }
          cycle.received("rt2/state", m->header.stamp);  // may run the cycle, which locks `mutex`
        });

    // On sim time, now() is 0 until the first /clock: start the cycle schedule from a real time.
    ros::Time::waitForValid();
    std::string last_hold;
    tractor_coop::CoopStep last_step = tractor_coop::CoopStep::Formation;
    // /diagnostics "cooperation": the safety model's view, who waits and why, the e-stop relay.
    tractor_coop_server::ServerCycle last_cycle;
    diagnostic_updater::Updater updater(nh, pnh);
    updater.setHardwareID(self + " cooperation server");
    updater.add("cooperation", [&](diagnostic_updater::DiagnosticStatusWrapper& stat) {
      const tractor_coop_server::ServerCycle& c = last_cycle;
      const bool rt2_engaged = estop.localEngaged(), peer_engaged = estop.peerEngaged();
      const std::string rt2_source = estop.localSource();
      if (rt2_engaged || peer_engaged)
        stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR,
                     std::string("emergency stop on ") + (rt2_engaged ? self : peer));
      else if (!c.hold_reason.empty())
        stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "holding both: " + c.hold_reason);
      else if (c.rt1.stop || c.rt2.stop)
        stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "cooperating (one waits)");
      else
        stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "cooperating");
      stat.add("safety model", tractor_coop::toString(server.cooperationOptions().model));
      stat.add("zone distance m", c.cooperated ? c.status.zone_distance : std::numeric_limits<double>::quiet_NaN());
      stat.add("zone limit m", server.cooperationOptions().zoneLimit());
      stat.add("coop step", c.cooperated ? tractor_coop::toString(c.status.step) : std::string("-"));
      stat.add("rt1 waits", c.rt1.stop ? c.rt1.wait_reason : std::string(""));
      stat.add("rt2 waits", c.rt2.stop ? c.rt2.wait_reason : std::string(""));
      stat.add("hold reason", c.hold_reason);
      stat.add("link ok", c.link_ok ? "true" : "false");
      stat.add("estop " + self, rt2_engaged ? "engaged (" + rt2_source + ")" : std::string("released"));
      stat.add("estop " + peer, peer_engaged ? "engaged" : "released");
    });

    // The timer's scheduled time of the cycle being run: what the sim clock is acknowledged with, so
    // the acknowledged cycles fall on the period grid even where the cycle itself runs on the time it
    // fired (sim time without lock-stepped states).
    ros::Time scheduled;
    runCycle = [&](const ros::Time& now) {
      std::lock_guard<std::mutex> publish_lock(publish_mutex);
      tractor_coop_server::ServerCycle c;
      {
        std::lock_guard<std::mutex> lock(mutex);
        c = server.cycle(now.toSec(), !endpoint.stopRequired());
      }
      tractor_coop_lcm::coop_command_t rt1_command = tractor_coop_link_ros::toLcm(c.rt1, static_cast<std::int64_t>(now.toNSec()));
      rt1_command.estop = estop.commandBits();
      endpoint.sendCommand(rt1_command);
      last_cycle = c;
      rt1_cmd_pub.publish(tractor_coop_link_ros::toMessage(c.rt1, "rt1", now));
      rt2_cmd_pub.publish(tractor_coop_link_ros::toMessage(c.rt2, "rt2", now));

      tractor_coop_msgs::SafetyStatus st;
      st.header.stamp = now;
      st.header.frame_id = frame;
      st.model = tractor_coop::toString(server.cooperationOptions().model);
      st.zone_limit = server.cooperationOptions().zoneLimit();
      st.zone_distance = c.cooperated ? c.status.zone_distance : std::numeric_limits<double>::quiet_NaN();
      st.antenna_distance = c.antenna_distance;
      st.spacing = c.cooperated ? c.status.geometry.d : std::numeric_limits<double>::quiet_NaN();
      st.coop_step = c.cooperated ? static_cast<int>(c.status.step) : -1;
      st.rt1_wait_reason = c.rt1.stop ? c.rt1.wait_reason : "";
      st.rt2_wait_reason = c.rt2.stop ? c.rt2.wait_reason : "";
      st.link_ok = c.link_ok;
      status_pub.publish(st);

      if (c.hold_reason != last_hold) {
        if (c.hold_reason.empty())
          ROS_INFO("server: cooperating (holds cleared)");
        else
          ROS_WARN("server: holding both tractors: %s", c.hold_reason.c_str());
        last_hold = c.hold_reason;
      }
      if (c.cooperated && c.status.step != last_step) {
        ROS_INFO("server: %s -> %s", tractor_coop::toString(last_step).c_str(), tractor_coop::toString(c.status.step).c_str());
        last_step = c.status.step;
      }
      updater.update();
      ack.done(scheduled.isZero() ? now : scheduled);
    };
    // In lock step every cycle is stamped with its scheduled time (the clock cannot pass it before the
    // acknowledgement); on wall time with the time it ran.
    ros::Timer timer = nh.createTimer(ros::Duration(so.period), [&](const ros::TimerEvent& ev) {
      scheduled = ev.current_expected;
      cycle.due(cycle.enabled() || ev.current_real.isZero() ? ev.current_expected : ev.current_real);
    });
    // Created at the first tick T0 (above): nothing of this node is due before T0 + period. Saying so
    // lets the clock leave T0 only once the timer exists, so the cycles fall on T0 + k period in every run.
    ack.done(ros::Time::now());

    endpoint.start();
    ROS_INFO("tractor_coop_server: job %s, %s model, cycle %.3f s, link %s <-> %s on %s", job.scenario.name.c_str(),
             tractor_coop::toString(server.cooperationOptions().model).c_str(), so.period, self.c_str(), peer.c_str(),
             link_options.config.lcm_url.c_str());
    ros::spin();
    endpoint.stop();
  });
}
