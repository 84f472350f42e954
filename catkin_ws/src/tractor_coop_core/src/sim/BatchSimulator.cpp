#include "tractor_coop_core/sim/BatchSimulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/control/FollowerObservation.hpp"
#include "tractor_coop_core/control/RouteFollower.hpp"
#include "tractor_coop_core/coop/TurningCooperation.hpp"
#include "tractor_coop_core/planning/CoveragePlanner.hpp"
#include "tractor_coop_core/safety/SafetyModel.hpp"
#include "tractor_coop_core/sim/TractorSums.hpp"
#include "tractor_coop_core/vehicle/GnssImu.hpp"
#include "tractor_coop_core/vehicle/VehiclePlant.hpp"

namespace tractor_coop {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// One simulated tractor: plant, sensor, follower and the running figures.
struct SimTractor {
  SimTractor(const TractorConfig& cfg, const TractorRoute& r, const Pose2& start, std::uint64_t seed,
             double park_out)
      : route(withParkOut(r, park_out)),
        plant(cfg.vehicle, start),
        sensor(cfg.gnss, seed),
        follower(route, cfg.vehicle, cfg.tracker),
        passes(routePassTable(r)),
        footprint(cfg.footprint),
        plant_max_speed(cfg.vehicle.robot_max_speed) {
    metrics.id = cfg.id;
    estimate = start;
  }

  TractorRoute route;  // own copy: the follower keeps a pointer to it
  VehiclePlant plant;
  GnssImuSensor sensor;
  RouteFollower follower;
  std::vector<RoutePassRef> passes;  // from the planned route (without the park-out leg)
  TractorFootprint footprint;
  Pose2 estimate;
  TractorMetrics metrics;
  CooperationCommand command;  // the last one applied (its speed setpoint and limit)
  double plant_max_speed;

  // Running figures.
  bool done = false;
  bool held = false;
  TractorSums sums;  // lateral error and turn times
  std::size_t vehicle_segment = 0;
  double pass_max_abs_lat = 0.0;
  bool turning = false;          // commanded T_F != 0
  double turn_started = 0.0, turn_held = 0.0;

  // The cooperation's view of this tractor: the one way shared with the ROS navigator.
  TractorObservation observe() const {
    FollowerObservationInput in;
    in.estimate = estimate;
    in.speed = plant.speed();
    in.curvature = plant.curvature();
    in.command = &command;
    in.max_speed = plant_max_speed;
    return observeFollower(follower, route, passes, in);
  }

  void apply(const CooperationCommand& c) {
    command = c;
    if (c.stop) {
      follower.stop();
    } else {
      follower.resume();
    }
    follower.setSpeedLimit(c.speed_limit);
    follower.setSpeedSetpoint(c.speed_setpoint ? *c.speed_setpoint : kNaN);
    if (c.skip_turn_step && follower.turnState() == 7 && follower.skipTurnStep()) ++metrics.skipped_turn_steps;
  }
};

// Counts a pass as covered when the tractor left it near its end and stayed on its swath.
void accountPassExit(SimTractor& tr, std::size_t segment, const Field& field, std::vector<int>& coverage) {
  if (segment >= tr.route.segments.size()) return;
  const Segment& seg = tr.route.segments[segment];
  if (seg.kind != Segment::Kind::Pass || seg.points.empty()) return;
  const RoutePassRef& pass = tr.passes[segment];
  const Eigen::Vector2d u = (pass.end - pass.start).normalized();
  const double to_end = (pass.end - tr.plant.pose().position()).dot(u);
  const double half_swath = 0.5 * field.spec().swath_width;
  if (to_end < 1.0 && tr.pass_max_abs_lat < half_swath && seg.swath >= 0 &&
      seg.swath < static_cast<int>(coverage.size()))
    ++coverage[static_cast<std::size_t>(seg.swath)];
  tr.pass_max_abs_lat = 0.0;
}

}  // namespace

RunResult runScenario(const ScenarioOptions& sc) {
  sc.validate();
  const bool formation = sc.mode == ScenarioOptions::Mode::Formation;
  const Plan plan = formation ? planFormation(sc.field, sc.plan) : planSingle(sc.field, sc.plan);

  RunResult result;
  RunMetrics& m = result.metrics;
  m.scenario = sc.name;
  m.mode = toString(sc.mode);
  m.safety_model = formation ? toString(sc.cooperation.model) : "";
  m.pass_order = sc.plan.order == PlanOptions::Order::Adjacent ? "adjacent" : "skip" + std::to_string(sc.plan.skip);
  m.seed = sc.sim.seed;
  m.dt = sc.sim.dt;
  m.swath_coverage.assign(sc.field.swaths().size(), 0);

  std::vector<std::unique_ptr<SimTractor>> tractors;
  tractors.push_back(std::make_unique<SimTractor>(sc.rt1, plan.route("rt1"), plan.start_poses.at(0), sc.sim.seed,
                                                  parkOutLength(sc, plan)));
  if (formation)
    tractors.push_back(
        std::make_unique<SimTractor>(sc.rt2, plan.route("rt2"), plan.start_poses.at(1), sc.sim.seed + 1, 0.0));
  const std::size_t n = tractors.size();

  std::optional<TurningCooperation> coop;
  if (formation) {
    coop.emplace(sc.cooperation, sc.formation, sc.rt1.footprint, sc.rt2.footprint);
    m.zone_limit = sc.cooperation.zoneLimit();
  }

  const double dt = sc.sim.dt;
  const long nav_every = std::lround(sc.sim.nav_period / dt);
  const long coop_every = std::lround(sc.sim.coop_period / dt);
  const long record_every = std::lround(sc.sim.record_period / dt);
  const long max_steps = static_cast<long>(std::ceil(sc.sim.time_limit / dt));
  result.series.reserve(static_cast<std::size_t>(std::min<long>(max_steps / record_every + 2, 2000000)));

  // Turn episodes (formation): episode k runs from RT1 leaving its pass k (T_F 1) until both
  // tractors work on pass k + 1; each tractor's hold time inside it is its wait in turn k.
  const int n_turns = static_cast<int>(plan.routes.front().segments.size() / 2);
  m.turns = n_turns;
  for (auto& t : tractors) t->metrics.wait_per_turn.assign(static_cast<std::size_t>(n_turns), 0.0);
  int episode = -1;
  bool in_episode = false;

  double min_zone = kInf, min_zone_t = kNaN, min_rect = kInf, min_rect_t = kNaN, min_ant = kInf, min_ant_t = kNaN;
  double min_base = kInf, min_zone_moving = kInf;
  CoopStep last_step = CoopStep::Formation;
  double t = 0.0;
  long k = 0;
  for (;; ++k) {
    t = static_cast<double>(k) * dt;
    bool all_done = true;
    for (auto& tr : tractors) all_done = all_done && tr->done;
    if (all_done) break;
    if (k >= max_steps) {
      m.failure = "time limit " + formatValue(sc.sim.time_limit) + " s reached";
      m.deadlock = true;
      break;
    }
    const bool nav_tick = k % nav_every == 0;
    // Sensors.
    if (nav_tick)
      for (auto& tr : tractors) tr->estimate = tr->sensor.measure(tr->plant.pose(), sc.sim.nav_period).pose;
    // Cooperation at its own rate.
    if (formation && k % coop_every == 0) {
      const TractorObservation o1 = tractors[0]->observe();
      const TractorObservation o2 = tractors[1]->observe();
      CooperationOutput out;
      try {
        out = coop->step(sc.sim.coop_period, o1, o2);
      } catch (const DeadlockError& e) {
        m.failure = e.what();
        m.deadlock = true;
        break;
      }
      if (out.status.deadlocked) {
        m.failure = out.rt1.wait_reason;
        m.deadlock = true;
        break;
      }
      tractors[0]->apply(out.rt1);
      tractors[1]->apply(out.rt2);
      last_step = out.status.step;
      // Turn episodes.
      if (!in_episode && o1.turning() && o1.pass_index == episode + 1 && o1.pass_index < n_turns) {
        episode = o1.pass_index;
        in_episode = true;
      } else if (in_episode) {
        const auto on_next = [&](const TractorObservation& o) {
          return o.route_done || (!o.turning() && o.pass_index >= episode + 1);
        };
        if (on_next(o1) && on_next(o2)) in_episode = false;
      }
    }
    // Route followers.
    if (nav_tick) {
      for (auto& tr : tractors) {
        const FollowerCommand c = tr->follower.update(tr->estimate, sc.sim.nav_period);
        tr->plant.command(c.curvature, c.speed);
        // Lateral error (tracker's, against the estimate) by what the vehicle is on.
        const double e = tr->follower.lateralError();
        const bool on_pass = tr->follower.vehicleTurnState() == kWorking;
        tr->sums.addLateral(e, on_pass);
        if (on_pass) {
          tr->pass_max_abs_lat = std::max(tr->pass_max_abs_lat, std::fabs(e));
          tr->metrics.max_abs_lateral_pass = std::max(tr->metrics.max_abs_lateral_pass, std::fabs(e));
        }
      }
    }
    // Plants.
    for (auto& tr : tractors) tr->plant.step(dt);
    const double t_after = static_cast<double>(k + 1) * dt;

    // Per-tractor bookkeeping over this step.
    for (std::size_t i = 0; i < n; ++i) {
      SimTractor& tr = *tractors[i];
      if (tr.done) continue;
      const bool held = tr.follower.stopped() && !tr.follower.done();
      if (held) {
        tr.metrics.total_wait += dt;
        if (in_episode && episode >= 0) tr.metrics.wait_per_turn[static_cast<std::size_t>(episode)] += dt;
        if (tr.turning) tr.turn_held += dt;
      }
      if (held && !tr.held) ++tr.metrics.stops;
      tr.held = held;
      const bool turning = tr.follower.turnState() != kWorking;
      if (turning && !tr.turning) {
        tr.turn_started = t;
        tr.turn_held = 0.0;
      } else if (!turning && tr.turning) {
        tr.sums.addTurn(t_after - tr.turn_started, tr.turn_held);
      }
      tr.turning = turning;
      const std::size_t vseg = tr.follower.vehicleSegmentIndex();
      if (vseg != tr.vehicle_segment) {
        accountPassExit(tr, tr.vehicle_segment, sc.field, m.swath_coverage);
        tr.vehicle_segment = vseg;
      }
      if (tr.follower.done()) {
        accountPassExit(tr, tr.vehicle_segment, sc.field, m.swath_coverage);
        tr.done = true;
        tr.metrics.route_done = true;
        tr.metrics.finish_time = t_after;
      }
    }

    // Distances between the true poses.
    double zone = kNaN, rect = kNaN, ant = kNaN, spacing = kNaN;
    if (formation) {
      const Pose2 p1 = tractors[0]->plant.pose(), p2 = tractors[1]->plant.pose();
      zone = zoneDistance(sc.cooperation.model, p1, sc.rt1.footprint, p2, sc.rt2.footprint);
      rect = sc.cooperation.model == SafetyModel::Rectangle
                 ? zone
                 : zoneDistance(SafetyModel::Rectangle, p1, sc.rt1.footprint, p2, sc.rt2.footprint);
      ant = (tractors[0]->sensor.antennaPosition(p1) - tractors[1]->sensor.antennaPosition(p2)).norm();
      const double base = (p1.position() - p2.position()).norm();
      min_base = std::min(min_base, base);
      if (zone < min_zone) {
        min_zone = zone;
        min_zone_t = t_after;
      }
      if (rect < min_rect) {
        min_rect = rect;
        min_rect_t = t_after;
      }
      if (ant < min_ant) {
        min_ant = ant;
        min_ant_t = t_after;
      }
      const bool both_moving = std::fabs(tractors[0]->plant.speed()) > sc.sim.moving_speed &&
                               std::fabs(tractors[1]->plant.speed()) > sc.sim.moving_speed;
      if (both_moving) min_zone_moving = std::min(min_zone_moving, zone);
      const RoutePassRef& pr = tractors[0]->passes[std::min(tractors[0]->follower.segmentIndex(), tractors[0]->passes.size() - 1)];
      spacing = (p1.position() - p2.position()).dot((pr.end - pr.start).normalized());
    }
    if ((k + 1) % record_every == 0) {
      TimeSeriesRow row;
      row.t = t_after;
      for (std::size_t i = 0; i < n; ++i) {
        const SimTractor& tr = *tractors[i];
        const Pose2 p = tr.plant.pose();
        row.x[i] = p.x;
        row.y[i] = p.y;
        row.yaw[i] = p.yaw;
        row.v[i] = tr.plant.speed();
        row.turn_state[i] = tr.follower.turnState();
        row.held[i] = tr.held ? 1 : 0;
        row.lateral_error[i] = tr.follower.lateralError();
      }
      row.antenna_distance = ant;
      row.zone_distance = zone;
      row.rect_distance = rect;
      row.spacing = spacing;
      row.coop_step = static_cast<int>(last_step);
      result.series.push_back(row);
    }
  }

  m.total_time = t;
  for (auto& trp : tractors) {
    SimTractor& tr = *trp;
    TractorMetrics& tm = tr.metrics;
    if (!tr.done) tm.finish_time = t;
    tm.distance_travelled = tr.plant.odometer();
    tr.sums.finish(tm);
    m.tractors.push_back(tm);
  }
  if (formation) {
    m.min_zone_distance = min_zone;
    m.min_zone_distance_time = min_zone_t;
    m.min_rect_distance = min_rect;
    m.min_rect_distance_time = min_rect_t;
    m.min_antenna_distance = min_ant;
    m.min_antenna_distance_time = min_ant_t;
    m.min_base_distance = min_base;
    m.min_zone_distance_both_moving = std::isfinite(min_zone_moving) ? min_zone_moving : kNaN;
    // Circle zones may be < 0 (overlap, Eq. 2); rectangles touch at 0.
    m.collision = sc.cooperation.model == SafetyModel::Circle ? min_zone < 0.0 : min_rect <= 0.0;
    m.limit_violated_moving = std::isfinite(min_zone_moving) && min_zone_moving < m.zone_limit;
  }
  m.coverage_ok = std::all_of(m.swath_coverage.begin(), m.swath_coverage.end(), [](int c) { return c == 1; });
  return result;
}

std::vector<SinglePlanCandidate> singlePlanCandidates(const ScenarioOptions& scenario) {
  const auto name = [](const PlanOptions& p) {
    std::string n = p.order == PlanOptions::Order::Adjacent || p.skip == 0 ? "adjacent" : "skip" + std::to_string(p.skip);
    if (p.turn_type == PlanOptions::TurnChoice::UTurn9) n += " (u_turn)";
    if (p.turn_type == PlanOptions::TurnChoice::Forward) n += " (forward)";
    return n;
  };
  std::vector<SinglePlanCandidate> out{{name(scenario.baseline_plan), scenario.baseline_plan}};
  for (int k = 0; k <= kMaxBaselineSkip; ++k) {
    PlanOptions p = scenario.baseline_plan;
    p.order = k == 0 ? PlanOptions::Order::Adjacent : PlanOptions::Order::Skip;
    p.skip = k == 0 ? 1 : k;
    p.turn_type = PlanOptions::TurnChoice::Auto;
    const std::string n = name(p);
    if (std::none_of(out.begin(), out.end(), [&](const SinglePlanCandidate& c) { return c.name == n; }))
      out.push_back({n, p});
  }
  return out;
}

RunResult runWithBaseline(const ScenarioOptions& scenario) {
  RunResult r = runScenario(scenario);
  if (scenario.mode != ScenarioOptions::Mode::Formation || !scenario.sim.baseline) return r;
  RunMetrics& m = r.metrics;
  constexpr double kRobots = 2.0;
  const bool timed = m.total_time > 0.0;
  bool first = true;
  for (const SinglePlanCandidate& c : singlePlanCandidates(scenario)) {
    ScenarioOptions single = scenario.singleBaseline();
    single.plan = c.plan;
    RunMetrics s;
    try {
      s = runScenario(single).metrics;
    } catch (const InvalidInput&) {
      if (first) throw;  // the scenario's own baseline must plan; another order may not fit the field
      continue;
    }
    const bool ok = s.failure.empty() && s.coverage_ok;
    if (first) {
      m.single_total_time = s.total_time;
      if (s.failure.empty() && timed) {
        m.efficiency_improvement = s.total_time / m.total_time - 1.0;
        m.efficiency_per_robot = s.total_time / (kRobots * m.total_time);
      }
      first = false;
    }
    if (ok && timed && !(s.total_time >= m.best_single_total_time)) {
      m.best_single_plan = c.name;
      m.best_single_total_time = s.total_time;
      m.efficiency_improvement_best = s.total_time / m.total_time - 1.0;
      m.efficiency_per_robot_best = s.total_time / (kRobots * m.total_time);
    }
  }
  return r;
}

namespace {

// The last point of a route's last non-empty segment; nullptr for a route without points.
const TrajectoryPoint* routeEnd(const TractorRoute& route) {
  for (auto it = route.segments.rbegin(); it != route.segments.rend(); ++it)
    if (!it->points.empty()) return &it->points.back();
  return nullptr;
}

}  // namespace

double parkOutLength(const ScenarioOptions& sc, const Plan& plan) {
  if (sc.mode != ScenarioOptions::Mode::Formation) return 0.0;
  if (sc.sim.park_out >= 0.0) return sc.sim.park_out;
  const double clear = sc.rt1.footprint.l_rear + sc.rt2.footprint.l_front + sc.cooperation.zoneLimit() +
                       sc.cooperation.zone_hysteresis + 0.5;
  const TrajectoryPoint* e1 = routeEnd(plan.route("rt1"));
  const TrajectoryPoint* e2 = routeEnd(plan.route("rt2"));
  if (e1 == nullptr || e2 == nullptr) return clear;
  // How far RT2's route ends beyond RT1's along RT1's last heading; below a millimetre (abreast
  // ends, rounding) it counts as none.
  const double ahead = (e2->x - e1->x) * std::cos(e1->yaw) + (e2->y - e1->y) * std::sin(e1->yaw);
  return ahead > 1e-3 ? clear + ahead : clear;
}

TractorRoute withParkOut(TractorRoute route, double length) {
  constexpr double kStep = 0.5;  // m, longest gap between park-out points
  if (length <= 0.0 || route.segments.empty() || route.segments.back().points.size() < 2) return route;
  std::vector<TrajectoryPoint>& pts = route.segments.back().points;
  const TrajectoryPoint last = pts.back();
  const int n = static_cast<int>(std::ceil(length / kStep));
  for (int i = 1; i <= n; ++i) {
    TrajectoryPoint p = last;
    const double ds = length * i / n;
    p.x = last.x + ds * std::cos(last.yaw);
    p.y = last.y + ds * std::sin(last.yaw);
    p.s = last.s + ds;
    p.curvature = 0.0;
    pts.push_back(p);
  }
  return route;
}

}  // namespace tractor_coop
