#include "tractor_coop_core/planning/CoveragePlanner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "tractor_coop_core/common/Validate.hpp"
#include "NumberText.hpp"

namespace tractor_coop {
using planning_detail::numText;
namespace {

// The config names of each enum: read with YamlReader::getEnum, written by nameOf.
template <class E>
using Names = std::vector<std::pair<std::string, E>>;

const Names<PlanOptions::Order>& orderNames() {
  static const Names<PlanOptions::Order> n{{"adjacent", PlanOptions::Order::Adjacent}, {"skip", PlanOptions::Order::Skip}};
  return n;
}

const Names<PlanOptions::TurnChoice>& turnChoiceNames() {
  static const Names<PlanOptions::TurnChoice> n{{"auto", PlanOptions::TurnChoice::Auto},
                                                {"u_turn", PlanOptions::TurnChoice::UTurn9},
                                                {"forward", PlanOptions::TurnChoice::Forward}};
  return n;
}

const Names<PlanOptions::FormationSide>& formationSideNames() {
  static const Names<PlanOptions::FormationSide> n{{"fixed", PlanOptions::FormationSide::Fixed},
                                                   {"inner", PlanOptions::FormationSide::Inner}};
  return n;
}

template <class E>
std::string nameOf(const Names<E>& names, E value) {
  for (const auto& n : names) {
    if (n.second == value) return n.first;
  }
  return names.front().first;  // unreachable: every value has a name
}

Pose2 poseOf(const TrajectoryPoint& p) { return {p.x, p.y, p.yaw}; }

// 1 when RT1 takes the high-y swath (2p + 1) of the i-th pass of the order, 0 for the low-y one.
int rt1SideOffset(const std::vector<int>& passes, std::size_t i, PlanOptions::FormationSide side) {
  if (side == PlanOptions::FormationSide::Fixed || passes.size() < 2) return 1;
  // Inner: towards the pass it turns to, so RT1 leaves on the inside of the turn (with jumps that
  // alternate in direction, as in skip orders, it then also arrives on the inside).
  if (i + 1 < passes.size()) return passes[i + 1] > passes[i] ? 1 : 0;
  // The last pass has no next one: towards the one it came from (the last turn inside as well),
  // unless the last jump continues the one before (adjacent order): then the previous pass's side,
  // since inside on both ends would make RT1's last turn a single swath wide.
  const bool continues = i >= 2 && (passes[i] > passes[i - 1]) == (passes[i - 1] > passes[i - 2]);
  if (continues) return rt1SideOffset(passes, i - 1, side);
  return passes[i - 1] > passes[i] ? 1 : 0;
}

// Refuses, before any point is allocated, a plan that would hold more than kMaxPlanPoses poses:
// each pass needs length / pass_point_spacing points, each turn at most its legs, a full circle
// and the jump across, over turn_point_spacing.
void checkPlanSize(const Field& field, const PlanOptions& o, bool formation, const PassOrder& order) {
  double pass_length = 0.0, pass_poses = 0.0;
  for (const auto& s : field.swaths()) {
    pass_length = std::max(pass_length, s.length());
    pass_poses += std::ceil(s.length() / o.pass_point_spacing) + 1.0;
  }
  const double pass_width = (formation ? 2.0 : 1.0) * field.spec().swath_width;
  double jump = 1.0;
  for (std::size_t i = 1; i < order.passes.size(); ++i) {
    jump = std::max(jump, static_cast<double>(std::abs(order.passes[i] - order.passes[i - 1])));
  }
  const double turns = static_cast<double>(order.passes.size() > 0 ? order.passes.size() - 1 : 0) * (formation ? 2 : 1);
  const double turn_length = o.lead_in + o.settle + o.back_up + 2.0 * M_PI * o.min_turn_radius + (jump + 1.0) * pass_width;
  const double turn_poses = turns * (std::ceil(turn_length / o.turn_point_spacing) + 1.0);
  const double poses = pass_poses + turn_poses;
  if (poses > PlanOptions::kMaxPlanPoses) {
    failInput("plan size", numText(std::round(poses)) + " poses",
              "over the budget of " + numText(PlanOptions::kMaxPlanPoses) + " poses: " +
                  std::to_string(field.swaths().size()) + " swaths of up to " +
                  numText(std::round(pass_length * 1000) / 1000) + " m (" + fieldKeysText(field.spec()) +
                  ") every planner.pass_point_spacing = " + numText(o.pass_point_spacing) +
                  " m, " + numText(turns) + " turns of up to " + numText(std::round(turn_length * 1000) / 1000) +
                  " m (planner.min_turn_radius = " + numText(o.min_turn_radius) + " m) every planner.turn_point_spacing = " +
                  numText(o.turn_point_spacing) + " m");
  }
}

Plan plan(const Field& field, const PlanOptions& options, bool formation) {
  options.validate();
  const auto& swaths = field.swaths();
  if (swaths.empty()) failInput("field", "<empty>", "has no swaths");
  const int nSwaths = static_cast<int>(swaths.size());
  if (formation && nSwaths % 2 != 0) {
    failInput("field swath count", std::to_string(nSwaths),
              "a formation plan needs an even number of swaths (each formation pass works two; " +
                  fieldKeysText(field.spec()) + ")");
  }
  Plan p;
  p.field = field;
  p.options = options;
  p.formation = formation;
  const int nPasses = formation ? nSwaths / 2 : nSwaths;
  p.order = options.order == PlanOptions::Order::Adjacent ? adjacentOrder(nPasses) : skipOrder(nPasses, options.skip);
  const TurnOptions turnOptions = options.turnOptions();
  const double h = field.spec().headland_depth;
  checkPlanSize(field, options, formation, p.order);

  std::vector<std::string> ids = formation ? std::vector<std::string>{"rt1", "rt2"} : std::vector<std::string>{"rt1"};
  double worstShortfall = -std::numeric_limits<double>::infinity();
  std::string worstText;
  double worstSide = 0.0;
  std::string worstSideText;
  // The field's extent across the rows: a turn that leaves it on both sides is wider than the field.
  const Eigen::Vector2d axis = field.rowAxis();
  const Eigen::Vector2d across(-axis.y(), axis.x());
  double vmin = std::numeric_limits<double>::infinity(), vmax = -vmin;
  for (const auto& q : field.boundary()) {
    vmin = std::min(vmin, q.dot(across));
    vmax = std::max(vmax, q.dot(across));
  }
  std::string bothSidesText;
  for (std::size_t r = 0; r < ids.size(); ++r) {
    TractorRoute route;
    route.tractor_id = ids[r];
    for (std::size_t i = 0; i < p.order.passes.size(); ++i) {
      // RT1 on the swath the side rule gives (docs/planning.md), RT2 on the other one.
      const int rt1Offset = rt1SideOffset(p.order.passes, i, options.formation_side);
      const int swath = formation ? 2 * p.order.passes[i] + (r == 0 ? rt1Offset : 1 - rt1Offset) : p.order.passes[i];
      const Swath& sw = swaths[swath];
      const bool forward = (i % 2 == 0);  // passes alternate, so every turn is at a pass's far end
      Segment pass;
      pass.kind = Segment::Kind::Pass;
      pass.swath = swath;
      pass.points = forward ? passPoints(sw.start, sw.end, options.workSpeed(), options.pass_point_spacing)
                            : passPoints(sw.end, sw.start, options.workSpeed(), options.pass_point_spacing);
      if (!route.segments.empty()) {
        const Segment& prev = route.segments.back();
        const Pose2 exit = poseOf(prev.points.back());
        const Pose2 entry = poseOf(pass.points.front());
        const double w = -std::sin(exit.yaw) * (entry.x - exit.x) + std::cos(exit.yaw) * (entry.y - exit.y);
        TurnType type = autoTurnType(w, turnOptions);
        if (options.turn_type == PlanOptions::TurnChoice::UTurn9) type = TurnType::UTurn9;
        if (options.turn_type == PlanOptions::TurnChoice::Forward) type = TurnType::Forward;
        TurnTrajectory t = planTurn(type, exit, entry, turnOptions);
        Segment turn;
        turn.kind = Segment::Kind::Turn;
        turn.swath = prev.swath;
        turn.next_swath = swath;
        turn.points = t.points;

        TurnSummary ts;
        ts.tractor_id = route.tractor_id;
        ts.from_swath = prev.swath;
        ts.to_swath = swath;
        ts.type = t.type;
        ts.spacing = t.spacing;
        ts.length = t.length();
        ts.duration = t.duration(options.turnSpeed());
        ts.reverse_length = t.reverse_length;
        double overshoot = -std::numeric_limits<double>::infinity();
        double side = 0.0;
        double low = -std::numeric_limits<double>::infinity(), high = low;  // beyond each side, m
        for (const auto& pt : t.points) {
          ts.max_curvature = std::max(ts.max_curvature, std::abs(pt.curvature));
          const Field::Overshoot o = field.overshoot({pt.x, pt.y});
          overshoot = std::max(overshoot, o.along_rows + options.boundary_margin);
          side = std::max(side, o.across_rows + options.boundary_margin);
          const double v = Eigen::Vector2d(pt.x, pt.y).dot(across);
          low = std::max(low, vmin - v + options.boundary_margin);
          high = std::max(high, v - vmax + options.boundary_margin);
        }
        ts.required_headland_depth = h + overshoot;
        ts.side_overshoot = side;
        const std::string what = "the " + turnTypeName(t.type) + " turn of " + route.tractor_id + " from swath index " +
                                 std::to_string(prev.swath) + " to " + std::to_string(swath) +
                                 " (w = " + numText(std::round(std::abs(t.spacing) * 1000) / 1000) + " m)";
        if (overshoot > worstShortfall) {
          worstShortfall = overshoot;
          worstText = what + " needs " + numText(std::round(ts.required_headland_depth * 1000) / 1000) + " m";
        }
        if (side > worstSide) {
          worstSide = side;
          worstSideText = what + " reaches " + numText(std::round(side * 1000) / 1000) +
                          " m beyond the side of the field";
        }
        if (low > 1e-9 && high > 1e-9 && bothSidesText.empty()) {
          bothSidesText = what + " leaves the field on both sides (" + numText(std::round(low * 1000) / 1000) + " and " +
                          numText(std::round(high * 1000) / 1000) + " m beyond them; the field is " +
                          numText(std::round((vmax - vmin) * 1000) / 1000) + " m across the rows)";
        }
        p.turns.push_back(ts);
        route.segments.push_back(std::move(turn));
      }
      route.segments.push_back(std::move(pass));
    }
    Pose2 start = poseOf(route.segments.front().points.front());
    if (formation && r == 1) {
      start.x -= options.longitudinal_spacing * std::cos(start.yaw);
      start.y -= options.longitudinal_spacing * std::sin(start.yaw);
    }
    p.start_poses.push_back(start);
    p.routes.push_back(std::move(route));
  }
  p.required_headland_depth = 0.0;
  for (const auto& t : p.turns) p.required_headland_depth = std::max(p.required_headland_depth, t.required_headland_depth);
  for (const auto& t : p.turns) p.side_overshoot = std::max(p.side_overshoot, t.side_overshoot);
  // What shapes the turns, so a refusal names the key that made a turn too big.
  const std::string geometry = "; the turns: planner.min_turn_radius = " + numText(options.min_turn_radius) +
                               " m, planner.lead_in = " + numText(options.lead_in) + " m, planner.settle = " +
                               numText(options.settle) + " m, planner.back_up = " + numText(options.back_up) +
                               " m; the field: " + fieldKeysText(field.spec());
  if (options.require_turns_inside && worstShortfall > 1e-9) {
    failInput("field.headland_depth", numText(h),
              "is too shallow: " + worstText +
                  (options.boundary_margin > 0 ? " (with planner.boundary_margin = " + numText(options.boundary_margin) + ")"
                                               : "") +
                  geometry);
  }
  // max_side_overshoot lets an edge swath's turn back up beyond its own side; a turn beyond both
  // sides does not fit the field at all.
  if (options.require_turns_inside && !bothSidesText.empty()) {
    failInput("planner.require_turns_inside", "true",
              "no turn fits inside the field: " + bothSidesText + "; widen the field or set it false" + geometry);
  }
  if (options.require_turns_inside && worstSide > options.max_side_overshoot + 1e-9) {
    failInput("planner.max_side_overshoot", numText(options.max_side_overshoot), "is exceeded: " + worstSideText + geometry);
  }
  return p;
}

}  // namespace

std::vector<TrajectoryPoint> passPoints(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double speed,
                                        double max_spacing) {
  const double len = (to - from).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(len / max_spacing - 1e-9)));
  const double yaw = std::atan2(to.y() - from.y(), to.x() - from.x());
  std::vector<TrajectoryPoint> pts;
  pts.reserve(steps + 1);
  for (int k = 0; k <= steps; ++k) {
    const double f = static_cast<double>(k) / steps;
    const Eigen::Vector2d q = from + f * (to - from);
    TrajectoryPoint pt;
    pt.x = q.x();
    pt.y = q.y();
    pt.yaw = yaw;
    pt.s = f * len;
    pt.turn_state = kWorking;
    pt.direction = Direction::Forward;
    pt.speed = speed;
    pts.push_back(pt);
  }
  return pts;
}

void PlanOptions::validate(const std::string& name) const {
  const std::string p = name + ".";
  requireIntInRange(p + "skip", skip, 0, kMaxSkip);
  requireInRange(p + "min_turn_radius", min_turn_radius, kMinTurnRadius, kMaxTurnRadius);
  requireInRange(p + "work_speed_kmh", work_speed_kmh, kMinSpeedKmh, kMaxSpeedKmh);
  requireInRange(p + "turn_speed_kmh", turn_speed_kmh, kMinSpeedKmh, kMaxSpeedKmh);
  requireInRange(p + "lead_in", lead_in, 0.0, kMaxTurnLeg);
  requireInRange(p + "settle", settle, 0.0, kMaxTurnLeg);
  requireInRange(p + "back_up", back_up, 0.0, kMaxTurnLeg);
  requireInRange(p + "longitudinal_spacing", longitudinal_spacing, 0.0, kMaxLongitudinalSpacing);
  requireInRange(p + "pass_point_spacing", pass_point_spacing, kMinPassPointSpacing, kMaxPassPointSpacing);
  requireInRange(p + "turn_point_spacing", turn_point_spacing, kMinTurnPointSpacing, kMaxTurnPointSpacing);
  requireInRange(p + "boundary_margin", boundary_margin, 0.0, kMaxBoundaryMargin);
  requireInRange(p + "max_side_overshoot", max_side_overshoot, 0.0, kMaxSideOvershootLimit);
  turnOptions().validate();
}

TurnOptions PlanOptions::turnOptions() const {
  TurnOptions t;
  t.min_turn_radius = min_turn_radius;
  t.turn_speed = turnSpeed();
  t.lead_in = lead_in;
  t.settle = settle;
  t.back_up = back_up;
  t.point_spacing = turn_point_spacing;
  return t;
}

PlanOptions PlanOptions::fromYaml(const YamlReader& r) {
  r.rejectUnknownKeys({"order", "skip", "turn_type", "min_turn_radius", "work_speed_kmh", "turn_speed_kmh", "lead_in",
                       "settle", "back_up", "longitudinal_spacing", "pass_point_spacing", "turn_point_spacing",
                       "boundary_margin", "max_side_overshoot", "require_turns_inside", "formation_side"});
  PlanOptions o;
  o.order = r.getEnum("order", orderNames(), o.order);
  o.skip = r.getInt("skip", o.skip);
  o.turn_type = r.getEnum("turn_type", turnChoiceNames(), o.turn_type);
  o.formation_side = r.getEnum("formation_side", formationSideNames(), o.formation_side);
  o.min_turn_radius = r.getDouble("min_turn_radius", o.min_turn_radius);
  o.work_speed_kmh = r.getDouble("work_speed_kmh", o.work_speed_kmh);
  o.turn_speed_kmh = r.getDouble("turn_speed_kmh", o.turn_speed_kmh);
  o.lead_in = r.getDouble("lead_in", o.lead_in);
  o.settle = r.getDouble("settle", o.settle);
  o.back_up = r.getDouble("back_up", o.back_up);
  o.longitudinal_spacing = r.getDouble("longitudinal_spacing", o.longitudinal_spacing);
  o.pass_point_spacing = r.getDouble("pass_point_spacing", o.pass_point_spacing);
  o.turn_point_spacing = r.getDouble("turn_point_spacing", o.turn_point_spacing);
  o.boundary_margin = r.getDouble("boundary_margin", o.boundary_margin);
  o.max_side_overshoot = r.getDouble("max_side_overshoot", o.max_side_overshoot);
  o.require_turns_inside = r.getBool("require_turns_inside", o.require_turns_inside);
  o.validate(r.path().empty() ? "planner" : r.path());
  return o;
}

YAML::Node PlanOptions::toYaml() const {
  YAML::Node n;
  n["order"] = nameOf(orderNames(), order);
  n["skip"] = skip;
  n["turn_type"] = nameOf(turnChoiceNames(), turn_type);
  n["formation_side"] = nameOf(formationSideNames(), formation_side);
  n["min_turn_radius"] = numText(min_turn_radius);
  n["work_speed_kmh"] = numText(work_speed_kmh);
  n["turn_speed_kmh"] = numText(turn_speed_kmh);
  n["lead_in"] = numText(lead_in);
  n["settle"] = numText(settle);
  n["back_up"] = numText(back_up);
  n["longitudinal_spacing"] = numText(longitudinal_spacing);
  n["pass_point_spacing"] = numText(pass_point_spacing);
  n["turn_point_spacing"] = numText(turn_point_spacing);
  n["boundary_margin"] = numText(boundary_margin);
  n["max_side_overshoot"] = numText(max_side_overshoot);
  n["require_turns_inside"] = require_turns_inside;
  return n;
}

const TractorRoute& Plan::route(const std::string& tractor_id) const {
  for (const auto& r : routes) {
    if (r.tractor_id == tractor_id) return r;
  }
  failInput("tractor_id", tractor_id, "has no route in this plan");
}

Plan planFormation(const Field& field, const PlanOptions& options) { return plan(field, options, true); }

Plan planSingle(const Field& field, const PlanOptions& options) { return plan(field, options, false); }

}  // namespace tractor_coop
