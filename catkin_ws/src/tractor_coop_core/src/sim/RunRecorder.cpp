#include "tractor_coop_core/sim/RunRecorder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/planning/Trajectory.hpp"

namespace tractor_coop {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<RecorderPass> passesOf(const TractorRoute& route) {
  std::vector<RecorderPass> out;
  for (std::size_t i = 0; i < route.segments.size(); ++i) {
    const Segment& seg = route.segments[i];
    if (seg.kind != Segment::Kind::Pass || seg.points.empty()) continue;
    RecorderPass p;
    p.segment = i;
    p.swath = seg.swath;
    p.start = {seg.points.front().x, seg.points.front().y};
    p.end = {seg.points.back().x, seg.points.back().y};
    out.push_back(p);
  }
  return out;
}

Eigen::Vector2d antennaOf(const Pose2& p, const Eigen::Vector2d& offset) {
  const double c = std::cos(p.yaw), s = std::sin(p.yaw);
  return {p.x + c * offset.x() - s * offset.y(), p.y + s * offset.x() + c * offset.y()};
}

}  // namespace

void RunRecorderOptions::validate(const std::string& name) const {
  if (tractors != 1 && tractors != 2) failInput(name + ".tractors", std::to_string(tractors), "must be 1 or 2");
  requireNonNegative(name + ".zone_limit", zone_limit);
  requireNonNegative(name + ".moving_speed", moving_speed);
  requirePositive(name + ".record_period", record_period);
  requirePositive(name + ".swath_width", swath_width);
  if (turns < 0) failInput(name + ".turns", std::to_string(turns), "must be >= 0");
  if (swaths < 0) failInput(name + ".swaths", std::to_string(swaths), "must be >= 0");
  for (int i = 0; i < tractors; ++i) {
    const std::string tn = name + ".passes[" + std::to_string(i) + "]";
    for (const RecorderPass& p : passes[static_cast<std::size_t>(i)]) {
      if (p.segment >= segments[static_cast<std::size_t>(i)])
        failInput(tn + ".segment", std::to_string(p.segment), "must be < the route's segment count");
      if (p.swath >= swaths) failInput(tn + ".swath", std::to_string(p.swath), "must be < swaths");
    }
  }
}

RunRecorderOptions RunRecorderOptions::fromScenario(const ScenarioOptions& sc, const Plan& plan) {
  RunRecorderOptions o;
  const bool formation = sc.mode == ScenarioOptions::Mode::Formation;
  o.header.scenario = sc.name;
  o.header.mode = toString(sc.mode);
  o.header.safety_model = formation ? toString(sc.cooperation.model) : "";
  o.header.pass_order = sc.plan.order == PlanOptions::Order::Adjacent ? "adjacent" : "skip" + std::to_string(sc.plan.skip);
  o.header.seed = sc.sim.seed;
  o.header.dt = sc.sim.dt;
  o.tractors = formation ? 2 : 1;
  o.model = sc.cooperation.model;
  o.footprints = {sc.rt1.footprint, formation ? sc.rt2.footprint : sc.rt1.footprint};
  o.antennas = {Eigen::Vector2d(sc.rt1.gnss.antenna_offset.head<2>()),
                Eigen::Vector2d((formation ? sc.rt2 : sc.rt1).gnss.antenna_offset.head<2>())};
  o.zone_limit = sc.cooperation.zoneLimit();
  o.moving_speed = sc.sim.moving_speed;
  o.record_period = sc.sim.record_period;
  o.swath_width = sc.field.spec().swath_width;
  o.swaths = static_cast<int>(sc.field.swaths().size());
  const TractorRoute& r1 = plan.route("rt1");
  // As the batch simulator counts them: one turn episode per turn of RT1's route.
  o.turns = static_cast<int>(r1.segments.size() / 2);
  o.passes[0] = passesOf(r1);
  o.segments[0] = r1.segments.size();
  if (formation) {
    const TractorRoute& r2 = plan.route("rt2");
    o.passes[1] = passesOf(r2);
    o.segments[1] = r2.segments.size();
  }
  o.validate();
  return o;
}

RunRecorder::RunRecorder(RunRecorderOptions options)
    : o_(std::move(options)),
      min_zone_(kInf), min_zone_t_(kNaN), min_rect_(kInf), min_rect_t_(kNaN), min_ant_(kInf), min_ant_t_(kNaN),
      min_base_(kInf), min_zone_moving_(kInf) {
  o_.validate();
  coverage_.assign(static_cast<std::size_t>(o_.swaths), 0);
  for (int i = 0; i < o_.tractors; ++i) {
    Tractor& t = tr_[static_cast<std::size_t>(i)];
    t.metrics.id = i == 0 ? "rt1" : "rt2";
    t.metrics.wait_per_turn.assign(static_cast<std::size_t>(o_.turns), 0.0);
  }
}

const RecorderPass* RunRecorder::passAt(std::size_t tractor, std::size_t segment) const {
  for (const RecorderPass& p : o_.passes[tractor])
    if (p.segment == segment) return &p;
  return nullptr;
}

// Coverage, with the batch simulator's criteria (reached to within 1 m of the pass end, |lateral
// error| below half a swath on it), judged on the furthest point reached along the pass line. The
// navigator reports the segment it commands, which runs the dead time ahead of the vehicle, so
// the progress still counts on the next segment while the vehicle is on the pass line.
void RunRecorder::trackCoverage(std::size_t tractor, const RecorderTractorSample& x) {
  Tractor& t = tr_[tractor];
  const RecorderPass* on = passAt(tractor, x.segment);
  if (on != nullptr && on != t.eval_pass) {
    judgePass(tractor);
    t.eval_pass = on;
    t.pass_progress = -std::numeric_limits<double>::infinity();
    t.pass_max_abs_lat = 0.0;
  }
  if (t.eval_pass == nullptr || x.segment > t.eval_pass->segment + 1) return;
  const Eigen::Vector2d d = t.eval_pass->end - t.eval_pass->start;
  const Eigen::Vector2d u = d.normalized();
  const Eigen::Vector2d r = x.pose.position() - t.eval_pass->start;
  const double across = u.x() * r.y() - u.y() * r.x();
  if (std::fabs(across) < 0.5 * o_.swath_width) t.pass_progress = std::max(t.pass_progress, r.dot(u));
  if (x.segment == t.eval_pass->segment && x.turn_state == kWorking)
    t.pass_max_abs_lat = std::max(t.pass_max_abs_lat, std::fabs(x.lateral_error));
}

void RunRecorder::judgePass(std::size_t tractor) {
  Tractor& t = tr_[tractor];
  if (t.eval_pass == nullptr) return;
  const RecorderPass& p = *t.eval_pass;
  const double length = (p.end - p.start).norm();
  if (t.pass_progress > length - 1.0 && t.pass_max_abs_lat < 0.5 * o_.swath_width && p.swath >= 0 &&
      p.swath < static_cast<int>(coverage_.size()))
    ++coverage_[static_cast<std::size_t>(p.swath)];
  t.eval_pass = nullptr;
}

void RunRecorder::add(const RecorderSample& s) {
  requireFinite("sample.t", s.t);
  if (any_ && !(s.t > last_t_))
    failInput("sample.t", formatValue(s.t), "must be later than the previous sample (" + formatValue(last_t_) + ")");
  if (allDone() && any_) return;
  const double dt = any_ ? s.t - last_t_ : 0.0;
  const double t_before = any_ ? last_t_ : s.t;
  if (!any_) next_record_ = s.t + o_.record_period;
  any_ = true;
  last_t_ = s.t;
  const std::size_t n = static_cast<std::size_t>(o_.tractors);
  const bool formation = n == 2;

  // Turn episodes (formation): episode k runs from RT1 leaving its pass k until both tractors
  // work on pass k + 1 (or are done).
  if (formation) {
    const RecorderTractorSample& a = s.tractors[0];
    const RecorderTractorSample& b = s.tractors[1];
    if (!in_episode_ && a.turn_state != kWorking && a.pass_index == episode_ + 1 && a.pass_index < o_.turns) {
      episode_ = a.pass_index;
      in_episode_ = true;
    } else if (in_episode_) {
      const auto on_next = [&](const RecorderTractorSample& x) {
        return x.route_done || (x.turn_state == kWorking && x.pass_index >= episode_ + 1);
      };
      if (on_next(a) && on_next(b)) in_episode_ = false;
    }
  }

  bool moving = false;
  for (std::size_t i = 0; i < n; ++i) {
    const RecorderTractorSample& x = s.tractors[i];
    Tractor& t = tr_[i];
    moving = moving || std::fabs(x.speed) > o_.moving_speed;
    if (t.done) continue;
    t.pose = x.pose;
    t.metrics.distance_travelled += std::fabs(x.speed) * dt;
    t.metrics.skipped_turn_steps = std::max(t.metrics.skipped_turn_steps, x.skipped_turn_steps);
    const double e = x.lateral_error;
    trackCoverage(i, x);
    const bool on_pass = x.turn_state == kWorking;
    t.sums.addLateral(e, on_pass);
    if (on_pass) t.metrics.max_abs_lateral_pass = std::max(t.metrics.max_abs_lateral_pass, std::fabs(e));
    const bool held = x.held && !x.route_done;
    if (held) {
      t.metrics.total_wait += dt;
      if (in_episode_ && episode_ >= 0 && episode_ < o_.turns)
        t.metrics.wait_per_turn[static_cast<std::size_t>(episode_)] += dt;
      if (t.turning) t.turn_held += dt;
    }
    if (held && !t.held) ++t.metrics.stops;
    t.held = held;
    const bool turning = x.turn_state != kWorking;
    if (turning && !t.turning) {
      t.turn_started = t_before;
      t.turn_held = 0.0;
    } else if (!turning && t.turning) {
      t.sums.addTurn(s.t - t.turn_started, t.turn_held);
    }
    t.turning = turning;
    t.segment = x.segment;
    if (x.route_done) {
      judgePass(i);
      t.done = true;
      t.metrics.route_done = true;
      t.metrics.finish_time = s.t;
    }
  }
  if (moving) last_motion_t_ = s.t;

  double zone = kNaN, rect = kNaN, ant = kNaN, spacing = kNaN;
  if (formation) {
    const Pose2& p1 = s.tractors[0].pose;
    const Pose2& p2 = s.tractors[1].pose;
    zone = zoneDistance(o_.model, p1, o_.footprints[0], p2, o_.footprints[1]);
    rect = o_.model == SafetyModel::Rectangle ? zone
                                              : zoneDistance(SafetyModel::Rectangle, p1, o_.footprints[0], p2, o_.footprints[1]);
    ant = (antennaOf(p1, o_.antennas[0]) - antennaOf(p2, o_.antennas[1])).norm();
    min_base_ = std::min(min_base_, (p1.position() - p2.position()).norm());
    if (zone < min_zone_) {
      min_zone_ = zone;
      min_zone_t_ = s.t;
    }
    if (rect < min_rect_) {
      min_rect_ = rect;
      min_rect_t_ = s.t;
    }
    if (ant < min_ant_) {
      min_ant_ = ant;
      min_ant_t_ = s.t;
    }
    if (std::fabs(s.tractors[0].speed) > o_.moving_speed && std::fabs(s.tractors[1].speed) > o_.moving_speed)
      min_zone_moving_ = std::min(min_zone_moving_, zone);
    // Signed longitudinal spacing along RT1's current (or last) pass.
    const RecorderPass* ref = nullptr;
    for (const RecorderPass& p : o_.passes[0])
      if (p.segment <= s.tractors[0].segment) ref = &p;
    if (ref == nullptr && !o_.passes[0].empty()) ref = &o_.passes[0].front();
    if (ref != nullptr) spacing = (p1.position() - p2.position()).dot((ref->end - ref->start).normalized());
  }

  if (s.t >= next_record_ - 1e-9) {
    TimeSeriesRow row;
    row.t = s.t;
    for (std::size_t i = 0; i < n; ++i) {
      const RecorderTractorSample& x = s.tractors[i];
      row.x[i] = x.pose.x;
      row.y[i] = x.pose.y;
      row.yaw[i] = x.pose.yaw;
      row.v[i] = x.speed;
      row.turn_state[i] = x.turn_state;
      row.held[i] = tr_[i].held ? 1 : 0;
      row.lateral_error[i] = x.lateral_error;
    }
    row.antenna_distance = ant;
    row.zone_distance = zone;
    row.rect_distance = rect;
    row.spacing = spacing;
    row.coop_step = s.coop_step;
    series_.push_back(row);
    while (next_record_ <= s.t + 1e-9) next_record_ += o_.record_period;
  }
}

bool RunRecorder::allDone() const {
  for (int i = 0; i < o_.tractors; ++i)
    if (!tr_[static_cast<std::size_t>(i)].done) return false;
  return true;
}

int RunRecorder::passesTotal() const {
  std::size_t total = 0;
  for (int i = 0; i < o_.tractors; ++i) total += o_.passes[static_cast<std::size_t>(i)].size();
  return static_cast<int>(total);
}

int RunRecorder::passesDone() const {
  int done = 0;
  for (int i = 0; i < o_.tractors; ++i) {
    const Tractor& t = tr_[static_cast<std::size_t>(i)];
    for (const RecorderPass& p : o_.passes[static_cast<std::size_t>(i)])
      if (p.segment < t.segment || (t.done && p.segment <= t.segment)) ++done;
  }
  return done;
}

RunMetrics RunRecorder::metrics(const std::string& failure) const {
  RunMetrics m = o_.header;
  m.turns = o_.turns;
  m.failure = failure;
  m.deadlock = !failure.empty();
  double end = 0.0;
  for (int i = 0; i < o_.tractors; ++i) {
    const Tractor& t = tr_[static_cast<std::size_t>(i)];
    TractorMetrics tm = t.metrics;
    if (!t.done) tm.finish_time = last_t_;
    end = std::max(end, tm.finish_time);
    t.sums.finish(tm);
    m.tractors.push_back(tm);
  }
  m.total_time = allDone() ? end : last_t_;
  if (o_.tractors == 2) {
    const auto finite = [](double v) { return std::isfinite(v) ? v : kNaN; };
    m.min_zone_distance = finite(min_zone_);
    m.min_zone_distance_time = min_zone_t_;
    m.min_rect_distance = finite(min_rect_);
    m.min_rect_distance_time = min_rect_t_;
    m.min_antenna_distance = finite(min_ant_);
    m.min_antenna_distance_time = min_ant_t_;
    m.min_base_distance = finite(min_base_);
    m.min_zone_distance_both_moving = finite(min_zone_moving_);
    m.zone_limit = o_.zone_limit;
    // Circle zones may be < 0 (overlap, Eq. 2); rectangles touch at 0.
    m.collision = std::isfinite(min_zone_) && (o_.model == SafetyModel::Circle ? min_zone_ < 0.0 : min_rect_ <= 0.0);
    m.limit_violated_moving = std::isfinite(min_zone_moving_) && min_zone_moving_ < o_.zone_limit;
  }
  m.swath_coverage = coverage_;
  m.coverage_ok = std::all_of(coverage_.begin(), coverage_.end(), [](int c) { return c == 1; });
  return m;
}

}  // namespace tractor_coop
