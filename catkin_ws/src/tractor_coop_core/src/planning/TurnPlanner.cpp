#include "tractor_coop_core/planning/TurnPlanner.hpp"

#include <ompl/base/spaces/DubinsStateSpace.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tractor_coop_core/common/Validate.hpp"
#include "NumberText.hpp"

namespace tractor_coop {
using planning_detail::numText;
namespace {

// A piece of a turn with constant curvature and direction.
struct Leg {
  TurnState turn_state;
  Direction direction;
  double curvature;  // 1/m, > 0 turns left when driving forward
  double length;     // m, >= 0
};

// Pose after driving `d` metres along a constant-curvature leg from `p` (exact, no integration error).
Pose2 advance(const Pose2& p, const Leg& leg, double d) {
  const double dir = static_cast<double>(leg.direction);
  Pose2 q = p;
  if (std::abs(leg.curvature) < 1e-12) {
    q.x += dir * d * std::cos(p.yaw);
    q.y += dir * d * std::sin(p.yaw);
    return q;
  }
  q.yaw = p.yaw + dir * leg.curvature * d;
  q.x += (std::sin(q.yaw) - std::sin(p.yaw)) / leg.curvature;
  q.y += -(std::cos(q.yaw) - std::cos(p.yaw)) / leg.curvature;
  return q;
}

// Samples the legs in the turn's local frame (exit at the origin, heading +x), then maps to the map.
TurnTrajectory sampleLegs(TurnType type, const std::vector<Leg>& legs, const Pose2& exit, const Pose2& goal_local,
                          double spacing_w, const TurnOptions& o) {
  TurnTrajectory t;
  t.type = type;
  t.spacing = spacing_w;
  std::vector<TrajectoryPoint> local;
  Pose2 pose;  // origin, heading +x
  double s = 0.0;
  for (const Leg& leg : legs) {
    if (leg.length <= 1e-9) continue;
    if (local.empty()) {
      TrajectoryPoint first;
      first.turn_state = leg.turn_state;
      first.direction = leg.direction;
      first.curvature = leg.curvature;
      local.push_back(first);
    }
    const int steps = std::max(1, static_cast<int>(std::ceil(leg.length / o.point_spacing - 1e-9)));
    for (int k = 1; k <= steps; ++k) {
      const double d = leg.length * k / steps;
      const Pose2 q = advance(pose, leg, d);
      TrajectoryPoint pt;
      pt.x = q.x;
      pt.y = q.y;
      pt.yaw = q.yaw;
      pt.curvature = leg.curvature;
      pt.s = s + d;
      pt.turn_state = leg.turn_state;
      pt.direction = leg.direction;
      local.push_back(pt);
    }
    pose = advance(pose, leg, leg.length);
    s += leg.length;
    if (leg.direction == Direction::Reverse) t.reverse_length += leg.length;
  }
  if (local.empty()) throw std::logic_error("turn planner: all legs are empty");
  // The construction must land on the next pass; anything else is a bug here, not bad input.
  if (std::hypot(pose.x - goal_local.x, pose.y - goal_local.y) > 1e-6 ||
      std::abs(wrapAngle(pose.yaw - goal_local.yaw)) > 1e-6) {
    throw std::logic_error("turn planner: turn ends off the next pass");
  }
  local.back().turn_state = 9;  // G: turn complete
  t.depth = 0.0;
  for (TrajectoryPoint& pt : local) {
    t.depth = std::max(t.depth, pt.x);
    const Eigen::Vector2d m = exit.toMap({pt.x, pt.y});
    pt.x = m.x();
    pt.y = m.y();
    pt.yaw = wrapAngle(exit.yaw + pt.yaw);
    pt.speed = o.turn_speed;
  }
  t.points = std::move(local);
  return t;
}

// Entry pose in the exit's frame; checks the two passes are antiparallel and apart.
Pose2 localEntry(const Pose2& exit, const Pose2& entry) {
  requireFinite("turn exit.x", exit.x);
  requireFinite("turn exit.y", exit.y);
  requireFinite("turn exit.yaw", exit.yaw);
  requireFinite("turn entry.x", entry.x);
  requireFinite("turn entry.y", entry.y);
  requireFinite("turn entry.yaw", entry.yaw);
  const double c = std::cos(exit.yaw), s = std::sin(exit.yaw);
  const double dx = entry.x - exit.x, dy = entry.y - exit.y;
  Pose2 l{c * dx + s * dy, -s * dx + c * dy, wrapAngle(entry.yaw - exit.yaw)};
  if (std::abs(wrapAngle(l.yaw - M_PI)) > 1e-6) {
    failInput("turn entry.yaw", numText(entry.yaw),
              "must be opposite to the exit heading " + numText(exit.yaw) + " (a U-turn between parallel passes)");
  }
  l.yaw = M_PI;
  if (std::abs(l.y) < 1e-6) failInput("turn spacing", numText(l.y), "the next pass must be beside this one");
  return l;
}

}  // namespace

std::string turnTypeName(TurnType type) { return type == TurnType::UTurn9 ? "u_turn" : "forward"; }

TurnType turnTypeFromName(const std::string& param, const std::string& name) {
  if (name == "u_turn") return TurnType::UTurn9;
  if (name == "forward") return TurnType::Forward;
  failInput(param, name, "must be u_turn or forward");
}

void TurnOptions::validate() const {
  requirePositive("planner.min_turn_radius", min_turn_radius);
  requirePositive("planner.turn_speed_kmh", turn_speed * 3.6);
  requireNonNegative("planner.lead_in", lead_in);
  requireNonNegative("planner.settle", settle);
  requireNonNegative("planner.back_up", back_up);
  requirePositive("planner.turn_point_spacing", point_spacing);
  if (settle > lead_in) {
    failInput("planner.settle", numText(settle),
              "must be <= planner.lead_in = " + numText(lead_in) + " (F would lie inside the worked row)");
  }
}

TurnType autoTurnType(double spacing, const TurnOptions& options) {
  return std::abs(spacing) >= 2.0 * options.min_turn_radius - 1e-9 ? TurnType::Forward : TurnType::UTurn9;
}

TurnTrajectory planUTurn9(const Pose2& exit, const Pose2& entry, const TurnOptions& o) {
  o.validate();
  const Pose2 g = localEntry(exit, entry);
  const double r = o.min_turn_radius;
  const double w = std::abs(g.y);
  const double side = g.y > 0 ? 1.0 : -1.0;  // +1: next pass on the left, turn left
  const double k = side / r;
  const double ub = std::max(0.0, g.x) + o.lead_in;  // B, far enough out for both rows
  const double quarter = 0.5 * M_PI * r;
  std::vector<Leg> legs;
  legs.push_back({1, Direction::Forward, 0.0, ub});          // A -> B
  legs.push_back({2, Direction::Forward, k, quarter});       // B -> C, max steer
  if (w < 2.0 * r) {
    legs.push_back({3, Direction::Reverse, 0.0, 2.0 * r - w});  // C -> D backwards
  } else {
    legs.push_back({4, Direction::Forward, 0.0, w - 2.0 * r});  // C -> D forwards
  }
  legs.push_back({5, Direction::Forward, k, quarter});        // onto the next pass
  legs.push_back({6, Direction::Forward, 0.0, o.settle});     // straight to F
  legs.push_back({7, Direction::Reverse, 0.0, o.back_up});    // back to E
  const double ue = ub - o.settle + o.back_up;
  legs.push_back({8, Direction::Forward, 0.0, ue - g.x});     // E -> G, re-initialise
  return sampleLegs(TurnType::UTurn9, legs, exit, g, g.y, o);
}

TurnTrajectory planForwardTurn(const Pose2& exit, const Pose2& entry, const TurnOptions& o) {
  o.validate();
  const Pose2 g = localEntry(exit, entry);
  const double r = o.min_turn_radius;
  const double ub = std::max(0.0, g.x) + o.lead_in;
  namespace ob = ompl::base;
  ob::DubinsStateSpace space(r);
  auto* from = space.allocState()->as<ob::SE2StateSpace::StateType>();
  auto* to = space.allocState()->as<ob::SE2StateSpace::StateType>();
  from->setXY(ub, 0.0);
  from->setYaw(0.0);
  to->setXY(ub, g.y);
  to->setYaw(M_PI);
  const ob::DubinsStateSpace::DubinsPath path = space.dubins(from, to);
  space.freeState(from);
  space.freeState(to);
  std::vector<Leg> legs;
  legs.push_back({1, Direction::Forward, 0.0, ub});
  const TurnState states[3] = {2, 4, 5};
  for (int i = 0; i < 3; ++i) {
    double kappa = 0.0;
    if (path.type_[i] == ob::DubinsStateSpace::DUBINS_LEFT) kappa = 1.0 / r;
    if (path.type_[i] == ob::DubinsStateSpace::DUBINS_RIGHT) kappa = -1.0 / r;
    legs.push_back({states[i], Direction::Forward, kappa, path.length_[i] * r});
  }
  legs.push_back({8, Direction::Forward, 0.0, ub - g.x});  // straight into the next row
  return sampleLegs(TurnType::Forward, legs, exit, g, g.y, o);
}

TurnTrajectory planTurn(TurnType type, const Pose2& exit, const Pose2& entry, const TurnOptions& o) {
  return type == TurnType::UTurn9 ? planUTurn9(exit, entry, o) : planForwardTurn(exit, entry, o);
}

}  // namespace tractor_coop
