// viz_demo_publisher: a stand-in for the simulation that does not exist yet. Plays each tractor's
// planned route back kinematically (RoutePlayback: no plant, no control, no cooperation) and publishes
// what the real nodes will: <id>/state, tf map -> <id>/base_link, and safety_status with the zone
// distance from the core safety model. For the visualisation demo, rviz snapshots and their tests.
#include <geometry_msgs/TransformStamped.h>
#include <tf2_ros/transform_broadcaster.h>

#include <cmath>

#include "tractor_coop_core/safety/SafetyModel.hpp"
#include "tractor_coop_msgs/SafetyStatus.h"
#include "tractor_coop_msgs/TractorState.h"
#include "tractor_coop_ros/Conversions.hpp"
#include "tractor_coop_ros/Params.hpp"
#include "tractor_coop_ros/Job.hpp"
#include "tractor_coop_viz/RoutePlayback.hpp"

namespace {

using tractor_coop_ros::optionalParam;
using tractor_coop_ros::requireParam;

struct Tractor {
  std::string id;
  tractor_coop::TractorFootprint footprint;
  std::unique_ptr<tractor_coop_viz::RoutePlayback> playback;
  double start_distance = 0.0;  ///< m along the route at playback time 0 (< 0: starts later)
  ros::Publisher pub;
};

void run(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
  const auto job = tractor_coop_ros::loadJob(pnh.resolveName("scenario"), requireParam<std::string>(pnh, "scenario"));
  // The planner's work speed; turns are played at it too (the demo is about pictures, not timing).
  const double speed = tractor_coop::requirePositive(pnh.resolveName("speed"),
                                                     optionalParam<double>(pnh, "speed", job.scenario.plan.workSpeed()));
  const double time_scale = tractor_coop::requirePositive(pnh.resolveName("time_scale"), optionalParam<double>(pnh, "time_scale", 1.0));
  double hold_time = optionalParam<double>(pnh, "hold_time", -1.0);
  // Or hold the first tractor `hold_fraction` of the way through its hold_turn-th headland turn.
  const int hold_turn = optionalParam<int>(pnh, "hold_turn", 0);
  const double hold_fraction =
      tractor_coop::requireInRange(pnh.resolveName("hold_fraction"), optionalParam<double>(pnh, "hold_fraction", 0.5), 0.0, 1.0);
  const double rate_hz = tractor_coop::requirePositive(pnh.resolveName("rate_hz"), optionalParam<double>(pnh, "rate_hz", 10.0));
  const auto model = job.scenario.cooperation.model;
  const double zone_limit = job.scenario.cooperation.zoneLimit();
  const std::string frame_id = optionalParam<std::string>(pnh, "frame_id", "map");

  std::vector<Tractor> tractors;
  for (const auto& route : job.plan.routes) {
    Tractor t;
    t.id = route.tractor_id;
    const std::string& id = t.id;
    t.footprint = job.tractor(pnh.resolveName("scenario"), id).footprint;
    t.playback = std::make_unique<tractor_coop_viz::RoutePlayback>(route);
    // The planner starts a follower behind its first pass (start pose, longitudinal spacing): it
    // drives that gap before the route begins, so it starts at a negative route distance.
    double gap = 0.0;
    for (std::size_t i = 0; i < job.plan.routes.size() && i < job.plan.start_poses.size(); ++i) {
      if (job.plan.routes[i].tractor_id == id && !route.segments.empty() && !route.segments.front().points.empty()) {
        const auto& p0 = route.segments.front().points.front();
        gap = std::hypot(p0.x - job.plan.start_poses[i].x, p0.y - job.plan.start_poses[i].y);
      }
    }
    t.start_distance = optionalParam<double>(pnh, id + "/start_distance", -gap);
    t.pub = nh.advertise<tractor_coop_msgs::TractorState>(id + "/state", 10);
    tractors.push_back(std::move(t));
  }
  if (tractors.size() != 2) tractor_coop::failInput(pnh.resolveName("scenario"), job.scenario.file, "must be a two-tractor (formation) job");
  if (hold_turn > 0) {
    const auto& route = job.plan.routes.front();
    int turns = 0;
    for (std::size_t k = 0; k < route.segments.size() && hold_time < 0.0; ++k) {
      if (route.segments[k].kind == tractor_coop::Segment::Kind::Turn && ++turns == hold_turn) {
        const double at = tractors.front().playback->segmentStart(k) + hold_fraction * route.segments[k].length();
        hold_time = (at - tractors.front().start_distance) / speed;
      }
    }
    if (hold_time < 0.0) tractor_coop::failInput(pnh.resolveName("hold_turn"), std::to_string(hold_turn), "the route has fewer turns");
  }
  ros::Publisher safety_pub = nh.advertise<tractor_coop_msgs::SafetyStatus>("safety_status", 10);
  tf2_ros::TransformBroadcaster tf;

  ros::Time t0;
  ros::Rate rate(rate_hz);
  while (ros::ok()) {
    const ros::Time now = ros::Time::now();
    if (now.isZero()) {  // sim time not started yet
      rate.sleep();
      continue;
    }
    if (t0.isZero()) t0 = now;
    double t = (now - t0).toSec() * time_scale;
    if (hold_time >= 0.0) t = std::min(t, hold_time);
    std::vector<tractor_coop_msgs::TractorState> states;
    for (auto& tr : tractors) {
      auto s = tr.playback->stateAt(tr.start_distance + speed * t, speed);
      if (tr.start_distance + speed * t < 0.0) s.speed = 0.0;  // waiting for its start
      if (hold_time >= 0.0 && t >= hold_time) {
        s.speed = 0.0;
        s.stopped = true;
        s.status = "demo hold";  // shown as the wait reason, so a held picture says so
      }
      s.header.stamp = now;
      s.header.frame_id = frame_id;
      tr.pub.publish(s);
      geometry_msgs::TransformStamped ts;
      ts.header = s.header;
      ts.child_frame_id = tr.id + "/base_link";
      const auto p = tractor_coop_ros::toPose3d(tractor_coop_ros::fromMessage(s.pose));
      ts.transform.translation.x = p.position.x;
      ts.transform.translation.y = p.position.y;
      ts.transform.rotation = p.orientation;
      tf.sendTransform(ts);
      states.push_back(s);
    }
    tractor_coop_msgs::SafetyStatus st;
    st.header.stamp = now;
    st.header.frame_id = frame_id;
    st.model = tractor_coop::toString(model);
    const auto a = tractor_coop_ros::fromMessage(states[0].pose);
    const auto b = tractor_coop_ros::fromMessage(states[1].pose);
    st.zone_distance = tractor_coop::zoneDistance(model, a, tractors[0].footprint, b, tractors[1].footprint);
    st.zone_limit = zone_limit;
    st.antenna_distance = std::hypot(a.x - b.x, a.y - b.y);  // base_link distance: the demo has no antenna offsets
    st.link_ok = true;
    safety_pub.publish(st);
    rate.sleep();
  }
}

}  // namespace

int main(int argc, char** argv) { return tractor_coop_ros::runNode(argc, argv, "viz_demo_publisher", run); }
