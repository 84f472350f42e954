#include "tractor_coop_core/sim/Scenario.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <utility>
#include <vector>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/sim/PassClearance.hpp"

namespace tractor_coop {
namespace {

bool fileExists(const std::string& path) {
  std::ifstream f(path);
  return f.good();
}

std::string dirName(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

// A map child or an empty map when the key is absent (every option then takes its default).
YamlReader optionalChild(const YamlReader& r, const std::string& key) {
  if (r.has(key)) return r.child(key);
  return YamlReader(YAML::Node(YAML::NodeType::Map), r.name(key));
}

// True when `period` is a whole multiple of `dt` (the loop counts steps, not time).
bool isMultiple(double period, double dt) {
  const double k = period / dt;
  return std::fabs(k - std::round(k)) < 1e-9 * std::max(1.0, k) && std::round(k) >= 1.0;
}

}  // namespace

std::string toString(ScenarioOptions::Mode mode) {
  return mode == ScenarioOptions::Mode::Formation ? "formation" : "single";
}

void SimOptions::validate(const std::string& name) const {
  requireIntInRange(name + ".seed", static_cast<long long>(seed), 0, static_cast<long long>(kMaxSeed));
  requireInRange(name + ".dt", dt, kMinDt, kMaxDt);
  requireInRange(name + ".nav_period", nav_period, kMinDt, kMaxPeriod);
  if (!isMultiple(nav_period, dt))
    failInput(name + ".nav_period", formatValue(nav_period),
              "must be a whole multiple of " + name + ".dt = " + formatValue(dt));
  requireInRange(name + ".coop_period", coop_period, kMinDt, kMaxPeriod);
  if (!isMultiple(coop_period, nav_period))
    failInput(name + ".coop_period", formatValue(coop_period),
              "must be a whole multiple of " + name + ".nav_period = " + formatValue(nav_period));
  requireInRange(name + ".time_limit", time_limit, kMinTimeLimit, kMaxTimeLimit);
  requireInRange(name + ".record_period", record_period, kMinDt, kMaxRecordPeriod);
  if (!isMultiple(record_period, dt))
    failInput(name + ".record_period", formatValue(record_period),
              "must be a whole multiple of " + name + ".dt = " + formatValue(dt));
  requireInRange(name + ".moving_speed", moving_speed, kMinMovingSpeed, kMaxMovingSpeed);
  if (!(park_out < 0.0)) requireInRange(name + ".park_out", park_out, 0.0, kMaxParkOut);
}

std::string resolveConfigPath(const std::string& param, const std::string& name, const std::string& base_dir,
                              const std::string& config_dir) {
  if (name.empty()) failInput(param, "\"\"", "must name a file");
  if (name.front() == '/') {
    if (!fileExists(name)) failInput(param, name, "no such file");
    return name;
  }
  const std::string a = base_dir + "/" + name;
  if (fileExists(a)) return a;
  const std::string b = config_dir + "/" + name;
  if (!config_dir.empty() && fileExists(b)) return b;
  failInput(param, name, "not found in " + base_dir + (config_dir.empty() ? "" : " nor in " + config_dir));
}

TractorConfig loadTractorConfig(const std::string& param, const std::string& id, const std::string& file) {
  return readConfigFile(file, [&] {
    TractorConfig c;
    c.id = id;
    c.file = file;
    const YamlReader doc = YamlReader::fromFile(file);
    c.document = doc.node();
    const std::string file_id = doc.getString("id", id);
    if (file_id != id) failInput(param, file, "holds tractor id '" + file_id + "', expected '" + id + "'");
    c.footprint = TractorFootprint::fromYaml(doc.child("footprint"));
    if (doc.has("body")) {
      // Only the URDF draws the body; its size is checked here so the safety zone covers it.
      const YamlReader body = doc.child("body");
      const double length = body.getDoubleIn("length", 1.0, 20.0);
      const double width = body.getDoubleIn("width", 0.5, 10.0);
      body.getDoubleIn("height", 0.5, 10.0);
      body.getDoubleIn("mass", 100.0, 50000.0);
      if (c.footprint.l_width < width)
        failInput("footprint.l_width", formatValue(c.footprint.l_width),
                  "is narrower than the body (body.width = " + formatValue(width) + " m): the safety zone must cover it");
      if (c.footprint.l_front + c.footprint.l_rear < length)
        failInput("footprint.l_front + footprint.l_rear", formatValue(c.footprint.l_front + c.footprint.l_rear),
                  "is shorter than the body (body.length = " + formatValue(length) + " m): the safety zone must cover it");
    }
    c.vehicle = VehicleParams::fromYaml(doc);
    c.gnss = GnssParams::fromYaml(doc);
    c.tracker = TrackerParams::fromYaml(doc);
    return c;
  });
}

namespace {

// The planned speeds must be ones the route follower drives: it never exceeds the tractor's
// vehicle.robot_max_speed_kmh (<= max_speed_kmh), so a faster plan would never be driven as planned.
// Speeds in km/h are checked against [PlanOptions::kMinSpeedKmh, the slowest tractor's cap].
void checkSpeeds(const std::vector<std::pair<std::string, double>>& speeds_kmh,
                 const std::vector<const TractorConfig*>& tractors) {
  double cap = PlanOptions::kMaxSpeedKmh;
  std::string who;
  for (const TractorConfig* t : tractors) {
    // Rounded to 1e-9 km/h: the cap is stored in m/s (3.5 km/h reads back as 3.5000000000000004).
    const double kmh = std::round(t->vehicle.robot_max_speed * 3.6 * 1e9) / 1e9;
    if (kmh < cap) {
      cap = kmh;
      who = t->id;
    }
  }
  const std::string note = who.empty() ? "" : "the upper bound is " + who + "'s vehicle.robot_max_speed_kmh";
  for (const auto& [name, kmh] : speeds_kmh) requireInRange(name, kmh, PlanOptions::kMinSpeedKmh, cap, note);
}

void checkPlanSpeeds(const std::string& name, const PlanOptions& plan, const std::vector<const TractorConfig*>& tractors) {
  checkSpeeds({{name + ".work_speed_kmh", plan.work_speed_kmh}, {name + ".turn_speed_kmh", plan.turn_speed_kmh}}, tractors);
}

// Refuses a run that could not end within sim.time_limit: each route's driving time at the planned
// speeds, plus twice its turning time as room for cooperative waits (the shipped runs wait 0.6 to
// 1.1 turn durations per turn), plus a minute to start and park, must fit in the limit.
void checkTimeBudget(const std::string& plan_name, const ScenarioOptions& s, const PlanOptions& options, bool formation) {
  const Plan plan = formation ? planFormation(s.field, options) : planSingle(s.field, options);
  for (std::size_t r = 0; r < plan.routes.size(); ++r) {
    double work = 0.0, turn = 0.0;
    std::size_t poses = 0;
    for (const auto& seg : plan.routes[r].segments) {
      (seg.kind == Segment::Kind::Pass ? work : turn) += seg.length();
      poses += seg.points.size();
    }
    if (r == 1) work += options.longitudinal_spacing;
    const double driving = work / options.workSpeed() + turn / options.turnSpeed();
    const double needed = driving + 2.0 * turn / options.turnSpeed() + 60.0;
    if (needed > s.sim.time_limit) {
      failInput("sim.time_limit", formatValue(s.sim.time_limit),
                "is below the time the " + std::string(formation ? "formation" : "single-tractor") + " plan (" +
                    plan_name + ") needs: " + plan.routes[r].tractor_id + "'s route of " + std::to_string(poses) +
                    " poses drives " + formatValue(std::round(work)) + " m at " + plan_name + ".work_speed_kmh = " +
                    formatValue(options.work_speed_kmh) + " and turns " + formatValue(std::round(turn)) + " m at " +
                    plan_name + ".turn_speed_kmh = " + formatValue(options.turn_speed_kmh) + ": " +
                    formatValue(std::round(driving)) + " s, with room for waits " + formatValue(std::round(needed)) +
                    " s (" + std::to_string(s.field.swaths().size()) + " swaths; " + fieldKeysText(s.field.spec()) +
                    "; planner.min_turn_radius = " + formatValue(options.min_turn_radius) + " m)");
    }
  }
}

// The zone prediction (at constant intended speed) must cover the distance a tractor still drives
// after a stop command: its dead time at full speed, then braking from the fastest planned speed at
// vehicle.max_decel, which covers the distance of half the braking time at full speed (2.85 s for
// the paper's tractors at 3 km/h; CooperationOptions::prediction_horizon). Shorter, the zones close
// before the stop takes hold.
void checkPredictionHorizon(const ScenarioOptions& s) {
  double stop_time = 0.0;
  std::string why;
  const double v = std::max(s.plan.workSpeed(), s.plan.turnSpeed());
  for (const TractorConfig* t : {&s.rt1, &s.rt2}) {
    const double ts = t->vehicle.dead_time + v / (2.0 * t->vehicle.max_decel);
    if (ts > stop_time) {
      stop_time = ts;
      why = "the lower bound is " + t->id + "'s stopping time: vehicle.dead_time " + formatValue(t->vehicle.dead_time) +
            " s + max(planner.work_speed_kmh, planner.turn_speed_kmh) / (2 vehicle.max_decel = " +
            formatValue(t->vehicle.max_decel) + " m/s^2)";
    }
  }
  stop_time = std::ceil(stop_time * 1000.0) / 1000.0;
  requireInRange("cooperation.prediction_horizon", s.cooperation.prediction_horizon, stop_time, CooperationOptions::kMaxPredictionHorizon, why);
}

}  // namespace

void ScenarioOptions::validate() const {
  if (name.empty()) failInput("name", "\"\"", "must not be empty");
  if (field.swaths().empty()) failInput("field", "<empty>", "has no swaths");
  rt1.footprint.validate("tractors.rt1.footprint");
  rt1.vehicle.validate("tractors.rt1.vehicle");
  if (mode == Mode::Formation) {
    rt2.footprint.validate("tractors.rt2.footprint");
    rt2.vehicle.validate("tractors.rt2.vehicle");
    formation.validate("formation");
    cooperation.validate("cooperation");
  }
  sim.validate("sim");
  plan.validate("planner");
  const bool rt2_tighter = mode == Mode::Formation && rt2.vehicle.min_turn_radius > rt1.vehicle.min_turn_radius;
  const TractorConfig& wider = rt2_tighter ? rt2 : rt1;
  if (plan.min_turn_radius < wider.vehicle.min_turn_radius)
    failInput("planner.min_turn_radius", formatValue(plan.min_turn_radius),
              "is below " + wider.id + "'s minimum turning radius (vehicle.min_turn_radius = " +
                  formatValue(wider.vehicle.min_turn_radius) + " m in " + wider.file + ")");
  const bool formation_mode = mode == Mode::Formation;
  std::vector<const TractorConfig*> tractors{&rt1};
  if (formation_mode) tractors.push_back(&rt2);
  checkPlanSpeeds("planner", plan, tractors);
  if (formation_mode) {
    // Rounded alike: v_set and v_max are stored in m/s.
    const auto kmh = [](double ms) { return std::round(ms * 3.6 * 1e9) / 1e9; };
    checkSpeeds({{"formation.v_set_kmh", kmh(formation.v_set)}, {"formation.v_max_kmh", kmh(formation.v_max)}}, tractors);
    // One spacing: RT2 starts planner.longitudinal_spacing behind RT1 and formation control keeps
    // formation.set_spacing (checked against Eq. 17); a start closer than that is not checked by it.
    const double d = formation.set_spacing;
    if (!(std::fabs(plan.longitudinal_spacing - d) <= 1e-9 * std::max(1.0, d)))
      failInput("planner.longitudinal_spacing", formatValue(plan.longitudinal_spacing),
                "must equal formation.set_spacing, range [" + formatValue(d) + ", " + formatValue(d) +
                    "] m (RT2 starts this far behind RT1; leave the key out to take formation.set_spacing)");
    checkPassClearance(planFormation(field, plan), cooperation, rt1.footprint, rt2.footprint);
  }
  if (formation_mode && sim.baseline) {
    baseline_plan.validate("baseline_planner");
    checkPlanSpeeds("baseline_planner", baseline_plan, {&rt1});
  }
}

void ScenarioOptions::checkPlansFit() const {
  const bool formation_mode = mode == Mode::Formation;
  checkTimeBudget("planner", *this, plan, formation_mode);
  if (formation_mode && sim.baseline) checkTimeBudget("baseline_planner", *this, baseline_plan, false);
}

ScenarioOptions ScenarioOptions::fromFile(const std::string& file, const std::string& config_dir) {
  return readConfigFile(file, [&] {
    const YamlReader r = YamlReader::fromFile(file);
    const std::string base = dirName(file);
    ScenarioOptions s = fromYaml(r, base, config_dir.empty() ? base + "/.." : config_dir);
    s.file = file;
    return s;
  });
}

ScenarioOptions ScenarioOptions::fromYaml(const YamlReader& r, const std::string& base_dir,
                                          const std::string& config_dir) {
  r.rejectUnknownKeys({"name", "description", "mode", "field", "planner", "baseline_planner", "tractors", "formation", "cooperation", "sim"});
  ScenarioOptions s;
  s.name = r.getString("name");
  s.description = r.getString("description", "");
  s.mode = r.getEnum<Mode>("mode", {{"formation", Mode::Formation}, {"single", Mode::Single}}, Mode::Formation);

  // Field: a file whose root holds `field:` (config/fields/*.yaml) or an inline map.
  if (!r.has("field")) failInput(r.name("field"), "<missing>", "is required (a file name or a field map)");
  if (r.node()["field"].IsScalar()) {
    const std::string path = resolveConfigPath(r.name("field"), r.getString("field"), base_dir, config_dir);
    s.field = readConfigFile(path, [&] { return Field::fromYaml(YamlReader::fromFile(path).child("field")); });
  } else {
    s.field = Field::fromYaml(r.child("field"));
  }

  const YamlReader tractors = r.child("tractors");
  tractors.rejectUnknownKeys({"rt1", "rt2"});
  s.rt1 = loadTractorConfig(tractors.name("rt1"), "rt1",
                            resolveConfigPath(tractors.name("rt1"), tractors.getString("rt1"), base_dir, config_dir));
  if (s.mode == Mode::Formation) {
    s.rt2 = loadTractorConfig(tractors.name("rt2"), "rt2",
                              resolveConfigPath(tractors.name("rt2"), tractors.getString("rt2"), base_dir, config_dir));
    s.formation = FormationOptions::fromYaml(optionalChild(r, "formation"), s.rt1.footprint, s.rt2.footprint);
    s.cooperation = CooperationOptions::fromYaml(optionalChild(r, "cooperation"), s.formation.set_spacing);
  } else if (tractors.has("rt2")) {
    failInput(tractors.name("rt2"), tractors.getString("rt2"), "must be absent in single mode");
  }

  const YamlReader plan = optionalChild(r, "planner");
  s.plan = PlanOptions::fromYaml(plan);
  if (s.mode == Mode::Formation && !plan.has("longitudinal_spacing")) s.plan.longitudinal_spacing = s.formation.set_spacing;
  YAML::Node merged = YAML::Clone(plan.node());
  if (r.has("baseline_planner")) {
    const YamlReader overlay = r.child("baseline_planner");
    for (const auto& kv : overlay.node()) merged[kv.first.as<std::string>()] = YAML::Clone(kv.second);
  }
  s.baseline_plan = PlanOptions::fromYaml(YamlReader(merged, r.has("baseline_planner") ? r.name("baseline_planner") : plan.path()));

  const YamlReader sim = optionalChild(r, "sim");
  sim.rejectUnknownKeys({"seed", "dt", "nav_period", "coop_period", "time_limit", "record_period", "moving_speed", "baseline", "park_out"});
  s.sim.seed = static_cast<std::uint64_t>(sim.getIntIn("seed", 0, static_cast<int>(SimOptions::kMaxSeed), 1));
  s.sim.dt = sim.getDouble("dt", s.sim.dt);
  s.sim.nav_period = sim.getDouble("nav_period", s.sim.nav_period);
  s.sim.coop_period = sim.getDouble("coop_period", s.sim.coop_period);
  s.sim.time_limit = sim.getDouble("time_limit", s.sim.time_limit);
  s.sim.record_period = sim.getDouble("record_period", s.sim.record_period);
  s.sim.moving_speed = sim.getDouble("moving_speed", s.sim.moving_speed);
  s.sim.baseline = sim.getBool("baseline", s.mode == Mode::Formation);
  s.sim.park_out = sim.getDouble("park_out", s.sim.park_out);
  s.sim.validate(sim.path());
  s.validate();
  if (s.mode == Mode::Formation) checkPredictionHorizon(s);
  s.checkPlansFit();
  return s;
}

ScenarioOptions ScenarioOptions::singleBaseline() const {
  ScenarioOptions s = *this;
  s.name = name + "_single";
  s.description = "single-tractor baseline of " + name;
  s.mode = Mode::Single;
  s.rt2 = TractorConfig{};
  s.sim.baseline = false;
  s.plan = baseline_plan;
  return s;
}

}  // namespace tractor_coop
