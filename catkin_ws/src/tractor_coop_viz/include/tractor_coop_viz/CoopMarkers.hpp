#pragma once

#include <ros/ros.h>

#include <string>
#include <vector>

#include "tractor_coop_ros/Job.hpp"
#include "tractor_coop_viz/Markers.hpp"

namespace tractor_coop_viz {

/// Validated options of the coop_markers node (parameter table in docs/visualization.md).
struct CoopMarkersOptions {
  std::string scenario_file;  ///< the job: field, plan and tractor configs (footprints) come from it
  double rate_hz = 5.0;
  MarkerStyle style;

  /// Reads ~scenario (required), ~rate_hz and the style parameters; throws tractor_coop::InvalidInput
  /// naming the first bad parameter.
  static CoopMarkersOptions fromParams(const ros::NodeHandle& pnh);
};

/// Colour of the i-th tractor (0: RT1 red, 1: RT2 blue), the same as its URDF body (scripts/make_urdf.py).
std_msgs::ColorRGBA tractorColour(std::size_t index);

/// The coop_markers node: plans the job once, subscribes <id>/state (TractorState) and safety_status
/// (SafetyStatus), publishes `markers` (MarkerArray) at rate_hz and each route as <id>/planned_path
/// (nav_msgs/Path, latched).
class CoopMarkers {
 public:
  CoopMarkers(ros::NodeHandle& nh, const CoopMarkersOptions& options);

 private:
  void publish();
  void warnIfSilent();

  CoopMarkersOptions options_;
  tractor_coop_ros::Job job_;
  MarkerInputs inputs_;
  std::vector<ros::Subscriber> state_subs_;
  ros::Subscriber safety_sub_;
  ros::Publisher markers_pub_;
  std::vector<ros::Publisher> path_pubs_;
  ros::Timer timer_;
  ros::Timer silent_timer_;
};

}  // namespace tractor_coop_viz
