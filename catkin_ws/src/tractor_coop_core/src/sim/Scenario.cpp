#include "tractor_coop_core/sim/Scenario.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>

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
  requireInRange(name + ".dt", dt, 1e-4, 0.1);
  requirePositive(name + ".nav_period", nav_period);
  if (!isMultiple(nav_period, dt))
    failInput(name + ".nav_period", formatValue(nav_period),
              "must be a whole multiple of " + name + ".dt = " + formatValue(dt));
  requirePositive(name + ".coop_period", coop_period);
  if (!isMultiple(coop_period, nav_period))
    failInput(name + ".coop_period", formatValue(coop_period),
              "must be a whole multiple of " + name + ".nav_period = " + formatValue(nav_period));
  requirePositive(name + ".time_limit", time_limit);
  requirePositive(name + ".record_period", record_period);
  if (!isMultiple(record_period, dt))
    failInput(name + ".record_period", formatValue(record_period),
              "must be a whole multiple of " + name + ".dt = " + formatValue(dt));
  requireNonNegative(name + ".moving_speed", moving_speed);
  if (park_out >= 0.0) requireInRange(name + ".park_out", park_out, 0.0, 50.0);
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
  TractorConfig c;
  c.id = id;
  c.file = file;
  const YamlReader doc = YamlReader::fromFile(file);
  c.document = doc.node();
  const std::string file_id = doc.getString("id", id);
  if (file_id != id) failInput(param, file, "holds tractor id '" + file_id + "', expected '" + id + "'");
  c.footprint = TractorFootprint::fromYaml(doc.child("footprint"));
  c.vehicle = VehicleParams::fromYaml(doc);
  c.gnss = GnssParams::fromYaml(doc);
  c.tracker = TrackerParams::fromYaml(doc);
  return c;
}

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
  plan.validate();
  const double r_vehicle = std::max(rt1.vehicle.min_turn_radius, mode == Mode::Formation ? rt2.vehicle.min_turn_radius : 0.0);
  if (plan.min_turn_radius < r_vehicle)
    failInput("plan.min_turn_radius", formatValue(plan.min_turn_radius),
              "is below the tractors' minimum turning radius " + formatValue(r_vehicle) + " m");
  if (mode == Mode::Formation) {
    // One spacing: RT2 starts planner.longitudinal_spacing behind RT1 and formation control keeps
    // formation.set_spacing (checked against Eq. 17); a start closer than that is not checked by it.
    const double d = formation.set_spacing;
    if (!(std::fabs(plan.longitudinal_spacing - d) <= 1e-9 * std::max(1.0, d)))
      failInput("planner.longitudinal_spacing", formatValue(plan.longitudinal_spacing),
                "must equal formation.set_spacing, range [" + formatValue(d) + ", " + formatValue(d) +
                    "] m (RT2 starts this far behind RT1; leave the key out to take formation.set_spacing)");
    checkPassClearance(planFormation(field, plan), cooperation, rt1.footprint, rt2.footprint);
  }
}

ScenarioOptions ScenarioOptions::fromFile(const std::string& file, const std::string& config_dir) {
  const YamlReader r = YamlReader::fromFile(file);
  const std::string base = dirName(file);
  ScenarioOptions s = fromYaml(r, base, config_dir.empty() ? base + "/.." : config_dir);
  s.file = file;
  return s;
}

ScenarioOptions ScenarioOptions::fromYaml(const YamlReader& r, const std::string& base_dir,
                                          const std::string& config_dir) {
  r.rejectUnknownKeys({"name", "description", "mode", "field", "planner", "baseline_planner", "tractors", "formation", "cooperation", "sim"});
  ScenarioOptions s;
  s.name = r.getString("name");
  s.description = r.getString("description", "");
  const std::string mode = r.getString("mode", "formation");
  if (mode == "formation") {
    s.mode = Mode::Formation;
  } else if (mode == "single") {
    s.mode = Mode::Single;
  } else {
    failInput(r.name("mode"), mode, "must be 'formation' or 'single'");
  }

  // Field: a file whose root holds `field:` (config/fields/*.yaml) or an inline map.
  if (!r.has("field")) failInput(r.name("field"), "<missing>", "is required (a file name or a field map)");
  if (r.node()["field"].IsScalar()) {
    const std::string path = resolveConfigPath(r.name("field"), r.getString("field"), base_dir, config_dir);
    s.field = Field::fromYaml(YamlReader::fromFile(path).child("field"));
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
  const int seed = sim.getInt("seed", 1);
  if (seed < 0) failInput(sim.name("seed"), std::to_string(seed), "must be >= 0");
  s.sim.seed = static_cast<std::uint64_t>(seed);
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
