#include "tractor_coop_core/sim/PassClearance.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/safety/CircleZone.hpp"

namespace tractor_coop {
namespace {

// Smallest distance between the segments a-b and c-d (2D; they do not cross: swaths are disjoint).
double segmentDistance(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                       const Eigen::Vector2d& d) {
  const auto pointToSegment = [](const Eigen::Vector2d& p, const Eigen::Vector2d& s, const Eigen::Vector2d& e) {
    const Eigen::Vector2d u = e - s;
    const double l2 = u.squaredNorm();
    const double t = l2 > 0.0 ? std::clamp((p - s).dot(u) / l2, 0.0, 1.0) : 0.0;
    return (s + t * u - p).norm();
  };
  return std::min({pointToSegment(a, c, d), pointToSegment(b, c, d), pointToSegment(c, a, b), pointToSegment(d, a, b)});
}

Eigen::Vector2d front(const Segment& s) { return {s.points.front().x, s.points.front().y}; }
Eigen::Vector2d back(const Segment& s) { return {s.points.back().x, s.points.back().y}; }

std::string m3(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

}  // namespace

std::vector<PassBy> passBys(const Plan& plan) {
  std::vector<PassBy> out;
  if (!plan.formation || plan.routes.size() < 2) return out;
  const TractorRoute& r1 = plan.route("rt1");
  const TractorRoute& r2 = plan.route("rt2");
  // Segments alternate pass, turn, pass, ...: pass k of the order is segment 2k.
  const std::size_t n = std::min(r1.segments.size(), r2.segments.size());
  for (std::size_t k = 0; 2 * k + 2 < n; ++k) {
    const Segment& next1 = r1.segments[2 * k + 2];
    const Segment& cur2 = r2.segments[2 * k];
    if (next1.kind != Segment::Kind::Pass || cur2.kind != Segment::Kind::Pass || next1.points.empty() ||
        cur2.points.empty())
      continue;
    PassBy p;
    p.turn = static_cast<int>(k);
    p.from_pass = k < plan.order.passes.size() ? plan.order.passes[k] : -1;
    p.to_pass = k + 1 < plan.order.passes.size() ? plan.order.passes[k + 1] : -1;
    p.rt1_swath = next1.swath;
    p.rt2_swath = cur2.swath;
    p.distance = segmentDistance(front(next1), back(next1), front(cur2), back(cur2));
    out.push_back(p);
  }
  return out;
}

double passByClearanceNeeded(SafetyModel model, const TractorFootprint& rt1, const TractorFootprint& rt2,
                             double zone_limit) {
  const double zones = model == SafetyModel::Circle ? circleRadius(rt1) + circleRadius(rt2)
                                                    : 0.5 * (rt1.l_width + rt2.l_width);
  return zones + zone_limit + 2.0 * kPassByTrackingAllowance;
}

void checkPassClearance(const Plan& plan, const CooperationOptions& cooperation, const TractorFootprint& rt1,
                        const TractorFootprint& rt2, const std::string& order_key, const std::string& model_key) {
  const double limit = cooperation.zoneLimit();
  const double need = passByClearanceNeeded(cooperation.model, rt1, rt2, limit);
  for (const PassBy& p : passBys(plan)) {
    if (p.distance >= need) continue;
    const bool circle = cooperation.model == SafetyModel::Circle;
    const std::string zones =
        circle ? "the circle zones (Eq. 1 radii " + m3(circleRadius(rt1)) + " + " + m3(circleRadius(rt2)) + " m"
               : "the rectangle zones (half widths " + m3(0.5 * rt1.l_width) + " + " + m3(0.5 * rt2.l_width) + " m";
    const std::string why =
        "after turn " + std::to_string(p.turn + 1) + " (formation pass " + std::to_string(p.from_pass + 1) + " -> " +
        std::to_string(p.to_pass + 1) + ") RT1 drives its next swath " + std::to_string(p.rt1_swath + 1) + " past RT2 on swath " +
        std::to_string(p.rt2_swath + 1) + ", " + m3(p.distance) + " m away; " + zones + ", limit " + m3(limit) +
        " m, " + m3(2.0 * kPassByTrackingAllowance) + " m tracking allowance) need a distance in [" + m3(need) +
        ", inf) m there, or they " + (p.distance < need - limit - 2.0 * kPassByTrackingAllowance ? "overlap" : "come below the limit") +
        "; the figures come from " +
        (circle ? "cooperation.zone_limit_circle and both tractors' footprint.l_width, footprint.l_front, footprint.l_rear"
                : "cooperation.zone_limit_rectangle and both tractors' footprint.l_width") +
        ", the distance from field.swath_width and the pass order";
    if (plan.options.order == PlanOptions::Order::Adjacent) {
      // The adjacent order already has the widest pass-by a field of these swaths offers (three swaths).
      failInput(model_key, toString(cooperation.model),
                why + " (refused: no cooperation rule can hold RT1 off its next pass; use the rectangle model, a skip order with "
                      "formation_side: inner, or swaths of at least " + m3(need / 3.0) + " m)");
    }
    failInput(order_key, "skip (skip " + std::to_string(plan.options.skip) + ", formation_side " +
                             (plan.options.formation_side == PlanOptions::FormationSide::Fixed ? "fixed" : "inner") + ")",
              why + " (refused: no cooperation rule can hold RT1 off its next pass; " +
                  (plan.options.formation_side == PlanOptions::FormationSide::Fixed ? "formation_side: inner, " : "") +
                  "another skip, more swaths or the adjacent order may fit)");
  }
}

}  // namespace tractor_coop
