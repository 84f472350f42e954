#include "tractor_coop_viz/CoopMarkers.hpp"

#include <algorithm>

#include <nav_msgs/Path.h>

#include "tractor_coop_ros/Conversions.hpp"
#include "tractor_coop_ros/Params.hpp"

namespace tractor_coop_viz {

using tractor_coop_ros::optionalParam;
using tractor_coop_ros::requireParam;

CoopMarkersOptions CoopMarkersOptions::fromParams(const ros::NodeHandle& pnh) {
  CoopMarkersOptions o;
  o.scenario_file = requireParam<std::string>(pnh, "scenario");
  o.rate_hz = tractor_coop::requirePositive(pnh.resolveName("rate_hz"), optionalParam<double>(pnh, "rate_hz", o.rate_hz));
  o.style.frame_id = optionalParam<std::string>(pnh, "frame_id", o.style.frame_id);
  o.style.zone_warn_margin = optionalParam<double>(pnh, "zone_warn_margin", o.style.zone_warn_margin);
  o.style.text_height = optionalParam<double>(pnh, "text_height", o.style.text_height);
  o.style.line_width = optionalParam<double>(pnh, "line_width", o.style.line_width);
  o.style.default_model = optionalParam<std::string>(pnh, "default_model", o.style.default_model);
  try {
    o.style.validate();
  } catch (const tractor_coop::InvalidInput& e) {
    throw tractor_coop::InvalidInput(pnh.getNamespace() + "/" + e.what());  // the full parameter name
  }
  return o;
}

std_msgs::ColorRGBA tractorColour(std::size_t index) {
  switch (index) {
    case 0: return rgba(0.80, 0.10, 0.10);  // RT1 red, as in the paper's plots
    case 1: return rgba(0.10, 0.30, 0.85);  // RT2 blue
    default: return rgba(0.60, 0.20, 0.70);
  }
}

CoopMarkers::CoopMarkers(ros::NodeHandle& nh, const CoopMarkersOptions& options)
    : options_(options), job_(tractor_coop_ros::loadJob(ros::names::resolve("~scenario"), options.scenario_file)) {
  inputs_.plan = &job_.plan;
  markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("markers", 2);
  for (std::size_t i = 0; i < job_.plan.routes.size(); ++i) {
    const auto& route = job_.plan.routes[i];
    TractorView v;
    v.id = route.tractor_id;
    v.footprint = job_.tractor(ros::names::resolve("~scenario"), v.id).footprint;
    v.colour = tractorColour(i);
    inputs_.tractors.push_back(v);
    path_pubs_.push_back(nh.advertise<nav_msgs::Path>(v.id + "/planned_path", 1, /*latch=*/true));
    path_pubs_.back().publish(tractor_coop_ros::toPath(route, options_.style.frame_id, ros::Time::now()));
  }
  for (std::size_t i = 0; i < inputs_.tractors.size(); ++i) {
    state_subs_.push_back(nh.subscribe<tractor_coop_msgs::TractorState>(
        inputs_.tractors[i].id + "/state", 10,
        [this, i](const tractor_coop_msgs::TractorState::ConstPtr& msg) { inputs_.tractors[i].state = *msg; }));
  }
  safety_sub_ = nh.subscribe<tractor_coop_msgs::SafetyStatus>(
      "safety_status", 10, [this](const tractor_coop_msgs::SafetyStatus::ConstPtr& msg) { inputs_.safety = *msg; });
  timer_ = nh.createTimer(ros::Duration(1.0 / options_.rate_hz), [this](const ros::TimerEvent&) { publish(); });
  // In the field a user wants to know why nothing shows: name the input that never arrived.
  silent_timer_ = nh.createTimer(ros::Duration(5.0), [this](const ros::TimerEvent&) { warnIfSilent(); }, /*oneshot=*/true);
}

// Stamped with the oldest of the tractors' latest states, not the publishing time: every tractor drawn
// is at least that recent, so a viewer that picks the markers of a past instant (coop_snapshot) gets
// what the tractors reported then, however late this node runs.
void CoopMarkers::publish() {
  ros::Time stamp = ros::TIME_MAX;
  for (const auto& t : inputs_.tractors) {
    if (t.state) stamp = std::min(stamp, t.state->header.stamp);
  }
  markers_pub_.publish(buildMarkers(inputs_, options_.style, stamp == ros::TIME_MAX ? ros::Time::now() : stamp));
}

void CoopMarkers::warnIfSilent() {
  for (std::size_t i = 0; i < inputs_.tractors.size(); ++i) {
    if (!inputs_.tractors[i].state) ROS_WARN("coop_markers: no message on %s yet", state_subs_[i].getTopic().c_str());
  }
  if (!inputs_.safety) ROS_WARN("coop_markers: no message on %s yet", safety_sub_.getTopic().c_str());
}

}  // namespace tractor_coop_viz
