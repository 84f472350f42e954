#include "tractor_coop_viz/Markers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/safety/CircleZone.hpp"
#include "tractor_coop_core/safety/RectangleZone.hpp"
#include "tractor_coop_core/safety/SafetyModel.hpp"

namespace tractor_coop_viz {
namespace {

using visualization_msgs::Marker;

Marker makeMarker(const MarkerStyle& style, const std::string& ns, int id, int type) {
  Marker m;
  m.header.frame_id = style.frame_id;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.scale.x = m.scale.y = m.scale.z = 1.0;
  m.frame_locked = false;
  return m;
}

geometry_msgs::Point point(double x, double y, double z) {
  geometry_msgs::Point p;
  p.x = x;
  p.y = y;
  p.z = z;
  return p;
}

Marker textMarker(const MarkerStyle& style, const std::string& ns, int id, double x, double y, const std::string& text,
                  const std_msgs::ColorRGBA& colour) {
  Marker m = makeMarker(style, ns, id, Marker::TEXT_VIEW_FACING);
  m.pose.position = point(x, y, 3.0);  // above the models so the top-down view never hides it
  m.scale.z = style.text_height;
  m.color = colour;
  m.text = text;
  return m;
}

std::string fmt(const char* format, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, a);
  return buf;
}

std_msgs::ColorRGBA lerp(const std_msgs::ColorRGBA& a, const std_msgs::ColorRGBA& b, double t) {
  t = std::clamp(t, 0.0, 1.0);
  return rgba(a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t, a.a + (b.a - a.a) * t);
}

std::string modelName(const MarkerInputs& in, const MarkerStyle& style) {
  return in.safety && !in.safety->model.empty() ? in.safety->model : style.default_model;
}

std::string upper(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

void MarkerStyle::validate() const {
  tractor_coop::requirePositive("zone_warn_margin", zone_warn_margin);
  tractor_coop::requirePositive("text_height", text_height);
  tractor_coop::requirePositive("line_width", line_width);
  tractor_coop::requirePositive("outline_z", outline_z);
  tractor_coop::parseSafetyModel(default_model, "default_model");
  if (frame_id.empty()) tractor_coop::failInput("frame_id", "\"\"", "must not be empty");
}

std_msgs::ColorRGBA rgba(double r, double g, double b, double a) {
  std_msgs::ColorRGBA c;
  c.r = static_cast<float>(r);
  c.g = static_cast<float>(g);
  c.b = static_cast<float>(b);
  c.a = static_cast<float>(a);
  return c;
}

std_msgs::ColorRGBA swathColour(SwathState s) {
  switch (s) {
    case SwathState::Pending: return rgba(0.35, 0.40, 0.45, 0.55);  // slate
    case SwathState::InWork: return rgba(0.30, 0.80, 0.90, 0.55);   // cyan
    case SwathState::Done: return rgba(0.55, 0.40, 0.22, 0.85);     // tilled soil
  }
  return rgba(1, 1, 1, 1);
}

std_msgs::ColorRGBA zoneColour(double zone_distance, double zone_limit, double warn_margin) {
  const std_msgs::ColorRGBA red = rgba(0.95, 0.10, 0.10, 1.0);
  const std_msgs::ColorRGBA yellow = rgba(0.95, 0.85, 0.10, 1.0);
  const std_msgs::ColorRGBA green = rgba(0.15, 0.85, 0.20, 1.0);
  const double margin = zone_distance - zone_limit;
  if (!(margin > 0.0)) return red;  // also NaN: never show an unknown clearance as safe
  return lerp(yellow, green, margin / warn_margin);
}

std_msgs::ColorRGBA unknownZoneColour() { return rgba(0.7, 0.7, 0.7, 1.0); }

SwathState swathState(int segment, const std::optional<tractor_coop_msgs::TractorState>& state) {
  if (!state) return SwathState::Pending;
  if (state->route_done || state->segment_index > segment) return SwathState::Done;
  if (state->segment_index == segment) return SwathState::InWork;
  return SwathState::Pending;
}

std::vector<Marker> swathMarkers(const MarkerInputs& in, const MarkerStyle& style) {
  std::vector<Marker> out;
  if (!in.plan) return out;
  const auto& field = in.plan->field;
  Marker boundary = makeMarker(style, "field", 0, Marker::LINE_STRIP);
  boundary.scale.x = style.line_width;
  boundary.color = rgba(0.85, 0.85, 0.85, 1.0);
  for (std::size_t i = 0; i <= field.boundary().size() && !field.boundary().empty(); ++i) {
    const auto& p = field.boundary()[i % field.boundary().size()];
    boundary.points.push_back(point(p.x(), p.y(), -0.04));
  }
  if (boundary.points.size() >= 2) out.push_back(boundary);

  // Which route pass works each swath: state and order label.
  std::vector<SwathState> state(field.swaths().size(), SwathState::Pending);
  int text_id = 0;
  for (const auto& route : in.plan->routes) {
    std::optional<tractor_coop_msgs::TractorState> tractor_state;
    std_msgs::ColorRGBA text_colour = rgba(1, 1, 1, 1);
    for (const auto& t : in.tractors) {
      if (t.id == route.tractor_id) {
        tractor_state = t.state;
        text_colour = lerp(t.colour, rgba(1, 1, 1, 1), 0.5);
      }
    }
    int order = 0;
    for (std::size_t i = 0; i < route.segments.size(); ++i) {
      const auto& seg = route.segments[i];
      if (seg.kind != tractor_coop::Segment::Kind::Pass || seg.points.empty()) continue;
      ++order;
      if (seg.swath >= 0 && seg.swath < static_cast<int>(state.size())) {
        state[seg.swath] = swathState(static_cast<int>(i), tractor_state);
      }
      const auto& a = seg.points.front();
      out.push_back(textMarker(style, "swath_order", text_id++, a.x, a.y, route.tractor_id + " " + std::to_string(order),
                               text_colour));
    }
  }
  const double width = field.spec().swath_width;
  for (std::size_t i = 0; i < field.swaths().size(); ++i) {
    const auto& sw = field.swaths()[i];
    const Eigen::Vector2d d = sw.end - sw.start;
    const double yaw = std::atan2(d.y(), d.x());
    Marker m = makeMarker(style, "swaths", static_cast<int>(i), Marker::CUBE);
    m.pose.position = point(0.5 * (sw.start.x() + sw.end.x()), 0.5 * (sw.start.y() + sw.end.y()), -0.05);
    m.pose.orientation.z = std::sin(0.5 * yaw);
    m.pose.orientation.w = std::cos(0.5 * yaw);
    m.scale.x = std::max(d.norm(), 0.01);
    m.scale.y = 0.95 * width;  // a gap keeps neighbouring swaths apart
    m.scale.z = 0.02;
    m.color = swathColour(state[i]);
    out.push_back(m);
  }
  return out;
}

std::vector<Marker> trajectoryMarkers(const MarkerInputs& in, const MarkerStyle& style) {
  std::vector<Marker> out;
  if (!in.plan) return out;
  for (const auto& t : in.tractors) {
    const tractor_coop::TractorRoute* route = nullptr;
    for (const auto& r : in.plan->routes) {
      if (r.tractor_id == t.id) route = &r;
    }
    if (!route || route->segments.empty()) continue;
    // Before the start (segment_index -1) show the first pass and turn.
    const int n = static_cast<int>(route->segments.size());
    const int current = t.state ? std::clamp(t.state->segment_index, 0, n - 1) : 0;
    if (t.state && t.state->route_done) continue;
    Marker m = makeMarker(style, "trajectory/" + t.id, 0, Marker::LINE_STRIP);
    m.scale.x = style.line_width;
    m.color = t.colour;
    const std_msgs::ColorRGBA forward = lerp(t.colour, rgba(1, 1, 1, 1), 0.3);
    for (int k = current; k < std::min(current + 2, n); ++k) {
      for (const auto& p : route->segments[k].points) {
        m.points.push_back(point(p.x, p.y, 0.05));
        m.colors.push_back(p.direction == tractor_coop::Direction::Reverse ? rgba(1, 1, 1, 1) : forward);
      }
    }
    if (m.points.size() >= 2) out.push_back(m);
  }
  return out;
}

std::vector<Marker> zoneMarkers(const MarkerInputs& in, const MarkerStyle& style) {
  std::vector<Marker> out;
  const tractor_coop::SafetyModel model = tractor_coop::parseSafetyModel(modelName(in, style), "SafetyStatus.model");
  const std_msgs::ColorRGBA colour =
      in.safety ? zoneColour(in.safety->zone_distance, in.safety->zone_limit, style.zone_warn_margin) : unknownZoneColour();
  std_msgs::ColorRGBA fill = colour;
  fill.a = 0.25f;
  int id = 0;
  for (const auto& t : in.tractors) {
    if (!t.state) continue;
    // Drawn in the tractor's own frame and frame-locked, so rviz moves the zone with the tf that also
    // places the robot model: zone and model never drift apart while the markers are re-published.
    const tractor_coop::Pose2 pose{0.0, 0.0, 0.0};
    MarkerStyle local = style;
    local.frame_id = t.id + "/base_link";
    std::vector<Eigen::Vector2d> outline;
    Marker f = makeMarker(local, "zone_fill", id, Marker::TRIANGLE_LIST);
    f.frame_locked = true;
    f.color = fill;
    if (model == tractor_coop::SafetyModel::Circle) {
      const double r = tractor_coop::circleRadius(t.footprint);
      constexpr int kSides = 64;
      for (int i = 0; i <= kSides; ++i) {
        const double a = 2.0 * M_PI * i / kSides;
        outline.emplace_back(pose.x + r * std::cos(a), pose.y + r * std::sin(a));
      }
      for (int i = 0; i < kSides; ++i) {
        f.points.push_back(point(pose.x, pose.y, 0.0));
        f.points.push_back(point(outline[i].x(), outline[i].y(), 0.0));
        f.points.push_back(point(outline[i + 1].x(), outline[i + 1].y(), 0.0));
      }
    } else {
      const auto zone = tractor_coop::RectangleZone::fromPose(pose, t.footprint);
      for (int i = 0; i <= 4; ++i) outline.push_back(zone.corners[i % 4]);
      for (int i : {0, 1, 2, 0, 2, 3}) f.points.push_back(point(zone.corners[i].x(), zone.corners[i].y(), 0.0));
    }
    out.push_back(f);
    Marker o = makeMarker(local, "zone_outline", id, Marker::LINE_STRIP);
    o.frame_locked = true;
    o.scale.x = style.line_width;
    o.color = colour;
    for (const auto& p : outline) o.points.push_back(point(p.x(), p.y(), style.outline_z));
    out.push_back(o);
    ++id;
  }
  return out;
}

std::vector<Marker> distanceMarkers(const MarkerInputs& in, const MarkerStyle& style) {
  std::vector<Marker> out;
  std::vector<const TractorView*> live;
  for (const auto& t : in.tractors) {
    if (t.state) live.push_back(&t);
  }
  if (live.size() < 2) return out;
  const auto& a = live[0]->state->pose;
  const auto& b = live[1]->state->pose;
  Marker line = makeMarker(style, "distance", 0, Marker::LINE_LIST);
  line.scale.x = 0.5 * style.line_width;
  line.color =
      in.safety ? zoneColour(in.safety->zone_distance, in.safety->zone_limit, style.zone_warn_margin) : unknownZoneColour();
  line.points = {point(a.x, a.y, 2.8), point(b.x, b.y, 2.8)};
  out.push_back(line);
  std::string text;
  if (in.safety) {
    text = fmt("antennas %.1f m", in.safety->antenna_distance) + fmt(", zones %.2f m", in.safety->zone_distance) +
           fmt(" (limit %.1f)", in.safety->zone_limit);
  } else {
    text = fmt("%.1f m (no safety status)", std::hypot(b.x - a.x, b.y - a.y));
  }
  out.push_back(textMarker(style, "distance_text", 0, 0.5 * (a.x + b.x), 0.5 * (a.y + b.y), text, rgba(1, 1, 1, 1)));
  return out;
}

std::vector<Marker> statusMarkers(const MarkerInputs& in, const MarkerStyle& style) {
  std::vector<Marker> out;
  int id = 0;
  double top_x = 0.0;
  double top_y = -1e9;
  for (const auto& t : in.tractors) {
    if (!t.state) continue;
    const auto& s = *t.state;
    std::string reason = s.status;
    if (in.safety) {
      const std::string& held = t.id == "rt1" ? in.safety->rt1_wait_reason : in.safety->rt2_wait_reason;
      if (!held.empty()) reason = held;
    }
    std::string text = upper(t.id) + " T_F=" + std::to_string(s.turn_state) + fmt(" %.1f km/h", s.speed * 3.6);
    if (!reason.empty()) text += "\nwait: " + reason;
    const std_msgs::ColorRGBA colour = reason.empty() ? lerp(t.colour, rgba(1, 1, 1, 1), 0.6) : rgba(1.0, 0.85, 0.2, 1.0);
    // Beside the tractor (to its left in map y) so the text does not cover the model.
    out.push_back(textMarker(style, "tractor_status", id++, s.pose.x, s.pose.y + 4.0, text, colour));
    if (s.pose.y > top_y) {
      top_y = s.pose.y;
      top_x = s.pose.x;
    }
  }
  if (in.plan) {
    // Above the field's top edge so it sits in the same place all job long.
    double min_x = 1e9;
    double max_y = -1e9;
    for (const auto& p : in.plan->field.boundary()) {
      min_x = std::min(min_x, p.x());
      max_y = std::max(max_y, p.y());
    }
    if (max_y > -1e9) {
      top_x = min_x;
      top_y = max_y;
    }
  }
  if (top_y > -1e9 || in.safety) {
    std::string text;
    std_msgs::ColorRGBA colour;
    if (!in.safety) {
      text = "no safety status";
      colour = unknownZoneColour();
    } else {
      text = std::string(in.safety->link_ok ? "link OK" : "LINK LOST") + ", coop step " +
             std::to_string(in.safety->coop_step) + ", " + in.safety->model;
      colour = in.safety->link_ok ? rgba(0.3, 1.0, 0.3, 1.0) : rgba(1.0, 0.2, 0.2, 1.0);
    }
    out.push_back(textMarker(style, "link", 0, top_x, top_y + 6.0, text, colour));
  }
  return out;
}

visualization_msgs::MarkerArray buildMarkers(const MarkerInputs& in, const MarkerStyle& style, const ros::Time& stamp) {
  visualization_msgs::MarkerArray arr;
  Marker clear;
  clear.header.frame_id = style.frame_id;
  clear.header.stamp = stamp;
  clear.action = Marker::DELETEALL;
  arr.markers.push_back(clear);
  for (auto&& part : {swathMarkers(in, style), trajectoryMarkers(in, style), zoneMarkers(in, style),
                      distanceMarkers(in, style), statusMarkers(in, style)}) {
    for (auto m : part) {
      // Frame-locked zones take the latest tf of their tractor (stamp 0): a stamp newer than the last
      // tf would make rviz drop them as extrapolation into the future.
      m.header.stamp = m.frame_locked ? ros::Time() : stamp;
      arr.markers.push_back(std::move(m));
    }
  }
  return arr;
}

}  // namespace tractor_coop_viz
