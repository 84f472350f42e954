// navigator: follows this tractor's route of the job through the CAN link to its ECU.
// Parameters are read and validated into options before the bus is opened or anything is sent.
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <tf2_ros/transform_broadcaster.h>

#include <cmath>
#include <memory>
#include <optional>

#include "tractor_coop_can/LoopbackCanBus.hpp"
#include "tractor_coop_can/SocketCanDriver.hpp"
#include "tractor_coop_core/control/ProgressJournal.hpp"
#include "tractor_coop_core/control/FollowerObservation.hpp"
#include "tractor_coop_can/IsoMessages.hpp"
#include "tractor_coop_msgs/CoopCommand.h"
#include "tractor_coop_msgs/EmergencyStop.h"
#include "tractor_coop_msgs/EmergencyStopResume.h"
#include "tractor_coop_msgs/EmergencyStopState.h"
#include "tractor_coop_msgs/TractorState.h"
#include "tractor_coop_nav/Navigator.hpp"
#include "tractor_coop_ros/Conversions.hpp"
#include "tractor_coop_ros/Job.hpp"
#include "tractor_coop_ros/LockstepCycle.hpp"
#include "tractor_coop_ros/Params.hpp"
#include "tractor_coop_ros/SimAcknowledger.hpp"

namespace {

using tractor_coop_ros::optionalParam;
using tractor_coop_ros::requireParam;

struct NodeOptions {
  tractor_coop_nav::NavigatorOptions nav;
  std::string scenario_file;
  std::string can_driver = "loopback";
  std::string can_interface;
  double control_period = 0.1;
  // Lock step (sim time): a cycle at t waits for the pose of the GNSS epoch at or before t, and with
  // lockstep_command for the cooperation command of the server's cycle t - coop_period (docs/main_job.md).
  bool lockstep_pose = false;
  bool lockstep_command = false;
  double gnss_period = 0.1;
  double coop_period = 0.1;
  std::string map_frame = "map";
  std::string base_frame;
};

std::unique_ptr<tractor_coop::can::CanDriver> makeDriver(const NodeOptions& o, const ros::NodeHandle& pnh) {
  if (o.can_driver == "loopback") return std::make_unique<tractor_coop::can::LoopbackCanDriver>(o.can_interface);
  if (o.can_driver == "socketcan") return std::make_unique<tractor_coop::can::SocketCanDriver>(o.can_interface);
  tractor_coop::failInput(pnh.resolveName("can_driver"), o.can_driver, "must be loopback or socketcan");
}

int address(const ros::NodeHandle& pnh, const std::string& name, int fallback) {
  const int a = optionalParam<int>(pnh, name, fallback);
  if (a < 0 || a > 0xFD) tractor_coop::failInput(pnh.resolveName(name), std::to_string(a), "must be a J1939 address 0..253");
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  return tractor_coop_ros::runNode(argc, argv, "navigator", [](ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    NodeOptions o;
    o.nav.tractor_id = requireParam<std::string>(pnh, "tractor_id");
    o.scenario_file = requireParam<std::string>(pnh, "scenario_file");
    const tractor_coop_ros::Job job = tractor_coop_ros::loadJob(pnh.resolveName("scenario_file"), o.scenario_file);
    const tractor_coop::TractorConfig& tractor = job.tractor(pnh.resolveName("tractor_id"), o.nav.tractor_id);
    const tractor_coop::TractorRoute& route = job.route(pnh.resolveName("tractor_id"), o.nav.tractor_id);
    o.can_driver = optionalParam<std::string>(pnh, "can_driver", o.can_driver);
    o.can_interface = requireParam<std::string>(pnh, "can_interface");
    o.control_period = optionalParam<double>(pnh, "control_period", job.scenario.sim.nav_period);
    tractor_coop::requireInRange(pnh.resolveName("control_period"), o.control_period, 0.01, 0.2);
    o.nav.own_address = static_cast<std::uint8_t>(address(pnh, "own_address", o.nav.own_address));
    o.nav.ecu_address = static_cast<std::uint8_t>(address(pnh, "ecu_address", o.nav.ecu_address));
    o.nav.pose_timeout = optionalParam<double>(pnh, "pose_timeout", o.nav.pose_timeout);
    o.nav.speed_source.timeout = optionalParam<double>(pnh, "speed_source_timeout", o.nav.speed_source.timeout);
    o.nav.robot_speed_limit = job.scenario.formation.v_max;
    o.lockstep_pose = optionalParam<bool>(pnh, "lockstep_pose", o.lockstep_pose);
    o.lockstep_command = optionalParam<bool>(pnh, "lockstep_command", o.lockstep_command);
    o.gnss_period = tractor.gnss.period;
    o.coop_period = job.scenario.sim.coop_period;
    o.map_frame = optionalParam<std::string>(pnh, "map_frame", o.map_frame);
    o.base_frame = optionalParam<std::string>(pnh, "base_frame", o.nav.tractor_id + "/base_link");
    o.nav.validate();

    // Durable progress (~journal_file, optional): a navigator killed and respawned resumes on the
    // journaled segment and arc length instead of starting the job again. Checked (loaded and
    // written once) before the bus is opened.
    const std::string journal_file = optionalParam<std::string>(pnh, "journal_file", "");
    std::optional<tractor_coop::ProgressJournal> journal;
    tractor_coop::ProgressRecord progress;
    progress.tractor_id = o.nav.tractor_id;
    progress.route_fingerprint = tractor_coop::routeFingerprint(route);
    if (!journal_file.empty()) {
      try {
        journal.emplace(journal_file);
        std::string ignored;
        if (const auto r = journal->resumeFor(progress.tractor_id, progress.route_fingerprint, &ignored)) progress = *r;
        if (!ignored.empty()) ROS_WARN("navigator %s: %s", o.nav.tractor_id.c_str(), ignored.c_str());
        ++progress.sequence;
        journal->record(progress);
      } catch (const tractor_coop::InvalidInput& e) {
        tractor_coop::failInput(pnh.resolveName("journal_file"), journal_file, e.what());
      }
    }
    const std::size_t offset = progress.segment_index;  // segments of `route` before the driven part
    // Pass contract of every segment of the whole route, for the published indices and geometry.
    const std::vector<tractor_coop::RoutePassRef> whole_route_passes = tractor_coop::routePassTable(route);
    const tractor_coop::TractorRoute driven =
        journal ? tractor_coop::remainingRoute(route, progress.segment_index, progress.arc_length,
                                               pnh.resolveName("journal_file"))
                : route;
    if (offset > 0 || progress.arc_length > 0.0)
      ROS_WARN("navigator %s: resuming from %s at segment %zu, s = %.2f m", o.nav.tractor_id.c_str(),
               journal_file.c_str(), offset, progress.arc_length);

    std::unique_ptr<tractor_coop::can::CanDriver> bus;
    try {
      bus = makeDriver(o, pnh);
      bus->open();  // a missing interface is an error naming it, before any command
    } catch (const tractor_coop::can::CanDriverError& e) {
      tractor_coop::failInput(pnh.resolveName("can_interface"), "'" + o.can_interface + "'", e.what());
    } catch (const tractor_coop::InvalidInput& e) {
      if (o.can_driver != "loopback" && o.can_driver != "socketcan") throw;  // ~can_driver, named already
      tractor_coop::failInput(pnh.resolveName("can_interface"), "'" + o.can_interface + "'", e.what());
    }
    tractor_coop_nav::Navigator navigator(o.nav, driven, tractor.vehicle, tractor.tracker, *bus);
    bool have_pose = false;  // progress is journaled from real poses only

    ros::Publisher state_pub = nh.advertise<tractor_coop_msgs::TractorState>("state", 10);
    ros::Publisher plan_pub = nh.advertise<nav_msgs::Path>("plan", 1, true);
    plan_pub.publish(tractor_coop_ros::toPath(route, o.map_frame, ros::Time::now()));
    tf2_ros::TransformBroadcaster tf;
    tractor_coop_ros::SimAcknowledger ack(nh, o.control_period);
    // The cycle runs through `cycle`: at once in the field; in lock step once the pose of its GNSS epoch
    // came. With lockstep_command (one sim clock with the server, sim_pair.launch) it runs in two
    // stages, the batch simulator's order: the state as of the new pose is published first (the
    // server's cycle t decides on it), and the control step follows once the server's command of
    // cycle t came (`command_stage`), so the command applies in the cycle it was decided for.
    std::function<void(const ros::Time&)> publishState, controlStep;
    std::optional<ros::Time> first_cycle;
    constexpr double kEps = 1e-6;
    // The server's cycles: one coop period after the first tick, then every coop period.
    const auto serverCycleAt = [&](const ros::Time& t) {
      if (!first_cycle) return false;
      const double k = (t.toSec() - first_cycle->toSec()) / o.coop_period;
      return k > 1.0 - kEps && std::fabs(k - std::round(k)) < kEps;
    };
    tractor_coop_ros::LockstepCycle command_stage(
        nh, o.lockstep_command,
        [&](const ros::Time& t) {
          std::vector<tractor_coop_ros::LockstepNeed> n;
          if (serverCycleAt(t)) n.push_back({"coop/command", t.toSec() - kEps});
          return n;
        },
        [&](const ros::Time& t) { controlStep(t); });
    tractor_coop_ros::LockstepCycle cycle(
        nh, o.lockstep_pose || o.lockstep_command,
        [&](const ros::Time& t) {
          std::vector<tractor_coop_ros::LockstepNeed> n;
          if (o.lockstep_pose) n.push_back({"gnss/pose", t.toSec() - o.gnss_period + kEps});
          return n;
        },
        [&](const ros::Time& t) {
          if (!first_cycle) first_cycle = t;
          if (!command_stage.enabled()) {
            controlStep(t);
            return;
          }
          navigator.observe(t.toSec());
          publishState(t);
          command_stage.due(t);
        });

    ros::Subscriber pose_sub = nh.subscribe<geometry_msgs::PoseStamped>(
        "gnss/pose", 10, [&](const geometry_msgs::PoseStamped::ConstPtr& m) {
          navigator.onPose({m->pose.position.x, m->pose.position.y, tractor_coop_ros::yawOf(m->pose.orientation)},
                           m->header.stamp.toSec());
          have_pose = true;
          cycle.received("gnss/pose", m->header.stamp);
        });
    ros::Subscriber coop_sub = nh.subscribe<tractor_coop_msgs::CoopCommand>(
        "coop/command", 10, [&](const tractor_coop_msgs::CoopCommand::ConstPtr& m) {
          tractor_coop::CooperationCommand c;
          c.stop = m->stop;
          if (std::isfinite(m->speed_setpoint) && m->speed_setpoint >= 0.0) c.speed_setpoint = m->speed_setpoint;
          c.speed_limit = m->speed_limit >= 0.0 ? m->speed_limit : 0.0;
          c.skip_turn_step = m->skip_turn_step;
          c.wait_reason = m->reason;
          navigator.onCooperation(c);
          command_stage.received("coop/command", m->header.stamp);
        });

    const std::string id = o.nav.tractor_id;

    // Emergency stop (docs/faults.md): `estop` engages the latch, only `estop_resume` releases it;
    // the latch is published on `estop_state` (latched) on every change and once a second.
    ros::Publisher estop_pub = nh.advertise<tractor_coop_msgs::EmergencyStopState>("estop_state", 10, true);
    const auto estopMessage = [&](const ros::Time& stamp) {
      const tractor_coop_nav::EmergencyStopLatch& l = navigator.emergencyStopLatch();
      tractor_coop_msgs::EmergencyStopState m;
      m.header.stamp = stamp;
      m.engaged = l.engaged();
      m.source = l.source();
      m.reason = l.reason();
      if (l.engaged()) m.engaged_at = ros::Time(std::max(0.0, l.engagedAt()));
      m.engagements = l.engagements();
      m.resumes = l.resumes();
      m.bus_stop_sources = l.busStopSources();
      return m;
    };
    tractor_coop_msgs::EmergencyStopState last_estop = estopMessage(ros::Time::now());
    estop_pub.publish(last_estop);
    ros::Time last_estop_publish = ros::Time::now();
    ros::Subscriber estop_sub = nh.subscribe<tractor_coop_msgs::EmergencyStop>(
        "estop", 10, [&](const tractor_coop_msgs::EmergencyStop::ConstPtr& m) {
          if (!navigator.emergencyStopLatch().engaged())
            ROS_ERROR("navigator %s: EMERGENCY STOP from '%s'%s%s", id.c_str(), m->source.c_str(),
                      m->reason.empty() ? "" : ": ", m->reason.c_str());
          navigator.emergencyStop(m->source.empty() ? "unnamed" : m->source, m->reason, ros::Time::now().toSec());
        });
    ros::Subscriber resume_sub = nh.subscribe<tractor_coop_msgs::EmergencyStopResume>(
        "estop_resume", 10, [&](const tractor_coop_msgs::EmergencyStopResume::ConstPtr& m) {
          std::string why;
          if (navigator.resumeEmergencyStop(m->source, &why))
            ROS_WARN("navigator %s: emergency stop released by '%s': the job continues", id.c_str(), m->source.c_str());
          else if (why != "not engaged")
            ROS_ERROR("navigator %s: resume from '%s' %s", id.c_str(), m->source.c_str(), why.c_str());
        });

    // /diagnostics: the CAN link to the ECU and the emergency stop.
    diagnostic_updater::Updater updater(nh, pnh);
    updater.setHardwareID(id + " navigator CAN " + o.can_interface);
    updater.add("CAN " + o.can_interface, [&](diagnostic_updater::DiagnosticStatusWrapper& stat) {
      const double t = ros::Time::now().toSec();
      const double age = navigator.lastEcuFrameTime() < 0.0 ? -1.0 : t - navigator.lastEcuFrameTime();
      const bool open = bus->state() == tractor_coop::can::DriverState::kOpen;
      const tractor_coop_nav::SpeedSourceSelector& speed = navigator.speedSource();
      if (!open)
        stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "bus not open");
      else if (age < 0.0)
        stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no frame from the ECU yet");
      else if (age > 0.5)
        stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "ECU silent");
      else if (speed.current() == tractor_coop_nav::SpeedSource::kNone)
        stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "ECU reporting, no speed report");
      else
        stat.summary(diagnostic_msgs::DiagnosticStatus::OK,
                     std::string("ECU reporting, speed: ") + tractor_coop_nav::speedSourceName(speed.current()));
      std::uint64_t sent = 0, received = 0;
      for (const auto& kv : navigator.sentPerPgn()) sent += kv.second;
      for (const auto& kv : navigator.receivedPerPgn()) received += kv.second;
      stat.add("driver", o.can_driver);
      stat.add("bus open", open ? "true" : "false");
      stat.add("frames sent", sent);
      stat.add("frames received", received);
      for (const auto& [name, count] : navigator.decodeCounters().diagnosticRows()) stat.add(name, count);
      stat.add("ECU status age s", age);
      // The speed report in use (machine selected > ground-based > wheel-based while reporting).
      for (const auto& [name, value] : speed.diagnosticRows(t)) stat.add(name, value);
    });
    updater.add("emergency stop", [&](diagnostic_updater::DiagnosticStatusWrapper& stat) {
      const tractor_coop_nav::EmergencyStopLatch& l = navigator.emergencyStopLatch();
      if (l.engaged())
        stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, l.holdText());
      else
        stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "released");
      stat.add("engaged", l.engaged() ? "true" : "false");
      stat.add("engagements", l.engagements());
      stat.add("resumes", l.resumes());
      stat.add("bus stop sources", l.busStopSources());
    });
    bool journaled_done = false;

    publishState = [&](const ros::Time& now) {
      const tractor_coop_nav::NavigatorState& s = navigator.state();
      tractor_coop_msgs::TractorState msg;
      msg.header.stamp = now;
      msg.header.frame_id = o.map_frame;
      msg.tractor_id = id;
      msg.pose = tractor_coop_ros::toMessage(s.pose);
      msg.speed = s.speed;
      // The cooperation's view (Navigator::state().observation): vehicle's pass and T_F, prediction fields.
      const tractor_coop::TractorObservation& ob = s.observation;
      msg.curvature = ob.curvature;
      msg.has_prediction = true;
      msg.intended_speed = ob.intended_speed;
      msg.stop_distance = ob.stop_distance;
      msg.rollout_distance = ob.rollout_distance;
      msg.rest_distance = ob.rest_distance;
      // Indices and pass geometry of the whole route (the navigator drives its resumed part).
      const std::size_t segment = static_cast<std::size_t>(s.segment_index) + offset;
      const std::size_t vsegment = static_cast<std::size_t>(s.vehicle_segment_index) + offset;
      const tractor_coop::RoutePassRef& pass = whole_route_passes[vsegment];
      msg.segment_index = static_cast<int>(segment);
      msg.pass_index = pass.ordinal;
      msg.pass_start.x = pass.start.x();
      msg.pass_start.y = pass.start.y();
      msg.pass_end.x = pass.end.x();
      msg.pass_end.y = pass.end.y();
      msg.swath = route.segments[vsegment].swath;
      msg.turn_state = static_cast<std::uint8_t>(ob.turn_state);
      msg.d1 = s.d1;
      msg.lateral_error = s.lateral_error;
      msg.stopped = s.stopped;
      msg.route_done = s.route_done;
      msg.status = s.status;
      state_pub.publish(msg);
    };
    controlStep = [&](const ros::Time& now) {
      navigator.tick(now.toSec());
      if (!command_stage.enabled()) publishState(now);
      const tractor_coop_nav::NavigatorState& s = navigator.state();

      if (journal && have_pose) {
        // Where the tractor itself is (vehicle view), journaled every 0.5 m and on each new segment.
        const tractor_coop::RouteFollower& f = navigator.follower();
        const std::size_t vseg = f.vehicleSegmentIndex();
        const double arc = tractor_coop::progressAlong(driven.segments[vseg], f.vehicleLegFirst(), f.vehicleLegLast(),
                                                       s.pose.position());
        const bool next_segment = vseg + offset > progress.segment_index;
        if (next_segment || (vseg + offset == progress.segment_index && arc >= progress.arc_length + 0.5)) {
          progress.segment_index = vseg + offset;
          progress.arc_length = arc;
          ++progress.sequence;
          try {
            journal->record(progress);
          } catch (const tractor_coop::InvalidInput& e) {
            ROS_ERROR_THROTTLE(5.0, "navigator %s: progress not journaled: %s", id.c_str(), e.what());
          }
        }
      }

      // A finished job is journaled as completed: a restart for a new job does not resume it.
      if (journal && s.route_done && !journaled_done) {
        progress.completed = true;
        ++progress.sequence;
        try {
          journal->record(progress);
          journaled_done = true;
        } catch (const tractor_coop::InvalidInput& e) {
          ROS_ERROR_THROTTLE(5.0, "navigator %s: completion not journaled: %s", id.c_str(), e.what());
        }
      }
      const tractor_coop_msgs::EmergencyStopState e = estopMessage(now);
      if (e.engaged != last_estop.engaged || e.engagements != last_estop.engagements ||
          e.resumes != last_estop.resumes || e.bus_stop_sources != last_estop.bus_stop_sources ||
          (now - last_estop_publish).toSec() >= 1.0 || now < last_estop_publish) {
        estop_pub.publish(e);
        last_estop = e;
        last_estop_publish = now;
      }
      updater.update();

      geometry_msgs::TransformStamped t;
      t.header.stamp = now;
      t.header.frame_id = o.map_frame;
      t.child_frame_id = o.base_frame;
      const geometry_msgs::Pose p = tractor_coop_ros::toPose3d(s.pose);
      t.transform.translation.x = p.position.x;
      t.transform.translation.y = p.position.y;
      t.transform.rotation = p.orientation;
      tf.sendTransform(t);
      ack.done(now);
    };
    ros::Timer timer = nh.createTimer(ros::Duration(o.control_period), [&](const ros::TimerEvent& ev) {
      cycle.due(tractor_coop_ros::cycleTime(ev, o.control_period));
    });
    ROS_INFO("navigator %s: %zu segments, CAN %s:%s, control period %.3f s", id.c_str(), route.segments.size(),
             o.can_driver.c_str(), o.can_interface.c_str(), o.control_period);
    ros::spin();
    bus->shutdown();
  });
}
