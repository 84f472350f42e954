#include "tractor_coop_viz/RoutePlayback.hpp"

#include <algorithm>
#include <cmath>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop_viz {

RoutePlayback::RoutePlayback(tractor_coop::TractorRoute route) : route_(std::move(route)) {
  for (const auto& seg : route_.segments) {
    seg_start_.push_back(total_);
    total_ += seg.length();
  }
  if (!(total_ > 0.0)) tractor_coop::failInput("route " + route_.tractor_id, "<length 0>", "needs a segment with two distinct points");
}

tractor_coop_msgs::TractorState RoutePlayback::stateAt(double distance, double speed) const {
  distance = std::clamp(distance, 0.0, total_);
  std::size_t k = 0;
  while (k + 1 < route_.segments.size() && distance >= seg_start_[k + 1]) ++k;
  // Zero-length segments are skipped by the loop above except at the very end.
  const auto& seg = route_.segments[k];
  const double s = distance - seg_start_[k];
  std::size_t i = 0;
  while (i + 2 < seg.points.size() && seg.points[i + 1].s <= s) ++i;
  const auto& a = seg.points[i];
  const auto& b = seg.points[std::min(i + 1, seg.points.size() - 1)];
  const double ds = b.s - a.s;
  const double f = ds > 0.0 ? std::clamp((s - a.s) / ds, 0.0, 1.0) : 0.0;

  tractor_coop_msgs::TractorState st;
  st.tractor_id = route_.tractor_id;
  st.pose.x = a.x + f * (b.x - a.x);
  st.pose.y = a.y + f * (b.y - a.y);
  st.pose.theta = tractor_coop::wrapAngle(a.yaw + f * tractor_coop::wrapAngle(b.yaw - a.yaw));
  st.segment_index = static_cast<int>(k);
  int pass_index = -1;
  for (std::size_t j = 0; j <= k; ++j) {
    if (route_.segments[j].kind == tractor_coop::Segment::Kind::Pass) ++pass_index;
  }
  st.pass_index = pass_index;
  st.swath = seg.swath;
  st.turn_state = static_cast<uint8_t>(seg.kind == tractor_coop::Segment::Kind::Turn ? b.turn_state : tractor_coop::kWorking);
  st.speed = (b.direction == tractor_coop::Direction::Reverse ? -1.0 : 1.0) * speed;
  st.d1 = seg.kind == tractor_coop::Segment::Kind::Pass ? seg.length() - s : 0.0;
  st.route_done = distance >= total_;
  if (st.route_done) st.speed = 0.0;
  return st;
}

}  // namespace tractor_coop_viz
