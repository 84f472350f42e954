#pragma once

#include <ros/time.h>
#include <std_msgs/ColorRGBA.h>
#include <visualization_msgs/MarkerArray.h>

#include <optional>
#include <string>
#include <vector>

#include "tractor_coop_core/planning/CoveragePlanner.hpp"
#include "tractor_coop_core/safety/TractorFootprint.hpp"
#include "tractor_coop_msgs/SafetyStatus.h"
#include "tractor_coop_msgs/TractorState.h"

namespace tractor_coop_viz {

/// Work state of one planned pass, derived from its tractor's progress along the route.
enum class SwathState { Pending, InWork, Done };

/// Drawing choices; the defaults are what config/rviz/coop.rviz and the snapshot check expect.
struct MarkerStyle {
  std::string frame_id = "map";
  double zone_warn_margin = 2.0;  ///< m above the zone limit where the zone colour has turned fully green
  double text_height = 1.2;       ///< m, height of text markers
  double line_width = 0.2;        ///< m, trajectories, zone outlines, the distance line
  /// m, height of the zone outlines: above the tallest tractor (2.68 m), so a top-down view shows the whole
  /// outline over the robot model (the tiller's sides and rear edge and the body's front lie on it)
  double outline_z = 3.0;
  std::string default_model = "rectangle";  ///< zone shape until a SafetyStatus names one

  /// Throws tractor_coop::InvalidInput unless sizes are positive and default_model is circle or rectangle.
  void validate() const;
};

/// What the markers show of one tractor: its zone size, display colour and latest state (if any).
struct TractorView {
  std::string id;  ///< "rt1", "rt2"; also the route id in the plan
  tractor_coop::TractorFootprint footprint;
  std_msgs::ColorRGBA colour;
  std::optional<tractor_coop_msgs::TractorState> state;
};

/// Everything one marker update draws from.
struct MarkerInputs {
  const tractor_coop::Plan* plan = nullptr;  ///< the job's plan; may be null: no field, swaths, trajectories
  std::vector<TractorView> tractors;
  std::optional<tractor_coop_msgs::SafetyStatus> safety;
};

/// Fixed palette (RGBA 0..1) so images can be checked by colour.
std_msgs::ColorRGBA rgba(double r, double g, double b, double a = 1.0);
std_msgs::ColorRGBA swathColour(SwathState s);
/// Zone colour by the clearance margin (zone_distance - zone_limit): red at or below the limit,
/// yellow just above it, blending to green at warn_margin and beyond.
std_msgs::ColorRGBA zoneColour(double zone_distance, double zone_limit, double warn_margin);
/// Grey used for zones while no safety status has arrived.
std_msgs::ColorRGBA unknownZoneColour();

/// State of the pass that is segment number `segment` of its tractor's route, given that tractor's
/// state: Done once the tractor has moved past it (segment_index greater, or route_done), InWork
/// while segment_index equals it, Pending otherwise or without a state.
SwathState swathState(int segment, const std::optional<tractor_coop_msgs::TractorState>& state);

/// The field boundary, one flat box per swath coloured by its SwathState (the state of the route pass
/// that works it; Pending if no route does), and a text with the tractor and the pass's order number
/// (1-based position among its route's passes) at the pass start.
std::vector<visualization_msgs::Marker> swathMarkers(const MarkerInputs& in, const MarkerStyle& style);
/// The tractor's current segment and the one after it (the current pass and its turn, or the turn
/// and the next pass) as a line strip in the tractor's colour; reverse points are drawn white.
std::vector<visualization_msgs::Marker> trajectoryMarkers(const MarkerInputs& in, const MarkerStyle& style);
/// Each tractor (with a state) gets its safety zone (circle: Eq. 1 radius; rectangle: Eq. 3-4 corners)
/// as a translucent fill plus an outline, coloured by zoneColour of the safety status. They are given
/// in the tractor's frame "<id>/base_link", frame-locked, so rviz places them with the same tf as the model.
std::vector<visualization_msgs::Marker> zoneMarkers(const MarkerInputs& in, const MarkerStyle& style);
/// A line between the two tractors and a text with the antenna and zone distances.
std::vector<visualization_msgs::Marker> distanceMarkers(const MarkerInputs& in, const MarkerStyle& style);
/// Per tractor a text with its T_F and waiting reason; one text with the link status and coop step.
std::vector<visualization_msgs::Marker> statusMarkers(const MarkerInputs& in, const MarkerStyle& style);

/// All of the above, preceded by a DELETEALL so markers of a previous update never linger.
/// Every marker gets `stamp` and style.frame_id, except the zones: their tractor's base_link, stamp 0
/// (latest tf). Ids are unique per namespace.
visualization_msgs::MarkerArray buildMarkers(const MarkerInputs& in, const MarkerStyle& style, const ros::Time& stamp);

}  // namespace tractor_coop_viz
