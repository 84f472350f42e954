// navigator: follows this tractor's route of the job through the CAN link to its ECU.
// Parameters are read and validated into options before the bus is opened or anything is sent.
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
#include "tractor_coop_msgs/CoopCommand.h"
#include "tractor_coop_msgs/TractorState.h"
#include "tractor_coop_nav/Navigator.hpp"
#include "tractor_coop_ros/Conversions.hpp"
#include "tractor_coop_ros/Job.hpp"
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
    o.nav.robot_speed_limit = job.scenario.formation.v_max;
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
        if (const auto r = journal->loadFor(progress.tractor_id, progress.route_fingerprint)) progress = *r;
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

    auto bus = makeDriver(o, pnh);
    bus->open();  // a missing interface is an error naming it, before any command
    tractor_coop_nav::Navigator navigator(o.nav, driven, tractor.vehicle, tractor.tracker, *bus);
    bool have_pose = false;  // progress is journaled from real poses only

    ros::Publisher state_pub = nh.advertise<tractor_coop_msgs::TractorState>("state", 10);
    ros::Publisher plan_pub = nh.advertise<nav_msgs::Path>("plan", 1, true);
    plan_pub.publish(tractor_coop_ros::toPath(route, o.map_frame, ros::Time::now()));
    tf2_ros::TransformBroadcaster tf;
    tractor_coop_ros::SimAcknowledger ack(nh, o.control_period);

    ros::Subscriber pose_sub = nh.subscribe<geometry_msgs::PoseStamped>(
        "gnss/pose", 10, [&](const geometry_msgs::PoseStamped::ConstPtr& m) {
          navigator.onPose({m->pose.position.x, m->pose.position.y, tractor_coop_ros::yawOf(m->pose.orientation)},
                           m->header.stamp.toSec());
          have_pose = true;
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
        });

    const std::string id = o.nav.tractor_id;
    ros::Timer timer = nh.createTimer(ros::Duration(o.control_period), [&](const ros::TimerEvent& ev) {
      const ros::Time now = ev.current_expected;
      navigator.tick(now.toSec());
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
    });
    ROS_INFO("navigator %s: %zu segments, CAN %s:%s, control period %.3f s", id.c_str(), route.segments.size(),
             o.can_driver.c_str(), o.can_interface.c_str(), o.control_period);
    ros::spin();
    bus->shutdown();
  });
}
