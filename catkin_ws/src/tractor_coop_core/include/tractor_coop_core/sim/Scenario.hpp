#pragma once

#include <cstdint>
#include <string>

#include <yaml-cpp/yaml.h>

#include "tractor_coop_core/common/YamlRead.hpp"
#include "tractor_coop_core/control/PathTracker.hpp"
#include "tractor_coop_core/coop/FormationController.hpp"
#include "tractor_coop_core/coop/TurningCooperation.hpp"
#include "tractor_coop_core/planning/CoveragePlanner.hpp"
#include "tractor_coop_core/planning/Field.hpp"
#include "tractor_coop_core/safety/TractorFootprint.hpp"
#include "tractor_coop_core/vehicle/GnssImu.hpp"
#include "tractor_coop_core/vehicle/VehicleParams.hpp"

namespace tractor_coop {

/// One tractor as the scenario names it: its config file and what the simulator reads from it.
struct TractorConfig {
  std::string id;              ///< "rt1" | "rt2"
  std::string file;            ///< resolved path of config/tractors/<id>.yaml
  YAML::Node document;         ///< the whole file, for the sensor and tracker options
  TractorFootprint footprint;  ///< `footprint:` (safety zone)
  VehicleParams vehicle;       ///< `type` + `vehicle:`
  GnssParams gnss;             ///< `gnss:`
  TrackerParams tracker;       ///< `tracker:`
};

/// Fixed-step loop settings of the batch simulator.
struct SimOptions {
  std::uint64_t seed = 1;       ///< sensor noise seed (rt2 uses seed + 1)
  double dt = 0.05;             ///< s, plant step and metrics sampling (the plant sub-steps at <= 0.05 s anyway)
  double nav_period = 0.1;      ///< s, GNSS epoch and route-follower cycle (10 Hz navigator); multiple of dt
  double coop_period = 0.1;     ///< s, cooperation cycle (10 Hz, like the server node); multiple of nav_period
  double time_limit = 7200.0;   ///< s, a run still going then is a failure
  double record_period = 0.5;   ///< s, time-series sampling; multiple of dt
  double moving_speed = 0.05;   ///< m/s, |v| above which a tractor counts as moving (both-moving checks)
  bool baseline = true;         ///< formation mode: also run the single-tractor plan for E_w
  /// m RT1 drives on straight past the end of its last pass into the headland, so RT2 can finish
  /// its last pass beside it (on adjacent swaths the 2.3 m zones overlap sideways). < 0: computed as
  /// rt1.l_rear + rt2.l_front + zone limit + hysteresis + 0.5 m. Formation mode only.
  double park_out = -1.0;

  // The ranges validate() checks (docs/simulator.md, "Parameter ranges", says why each).
  static constexpr std::uint64_t kMaxSeed = 2147483647;  ///< the YAML reader's int; --seed alike
  static constexpr double kMinDt = 1e-3;           ///< s
  static constexpr double kMaxDt = 0.1;            ///< s, the navigator's cycle
  static constexpr double kMaxPeriod = 1.0;        ///< s, nav_period and coop_period
  static constexpr double kMinTimeLimit = 1.0;     ///< s
  static constexpr double kMaxTimeLimit = 86400.0; ///< s, a day: longer than any one field job
  static constexpr double kMaxRecordPeriod = 60.0; ///< s
  static constexpr double kMinMovingSpeed = 1e-3;  ///< m/s
  static constexpr double kMaxMovingSpeed = 0.1;   ///< m/s, below the slowest planned speed (0.5 km/h)
  static constexpr double kMaxParkOut = 50.0;      ///< m

  /// Throws InvalidInput naming "<name>.<field>".
  void validate(const std::string& name = "sim") const;
};

/// A complete batch-simulator scenario: field, plan options, tractors, formation and cooperation
/// options, safety model and loop settings. Read from config/scenarios/*.yaml.
struct ScenarioOptions {
  enum class Mode { Formation, Single };

  std::string name;             ///< short name, used in reports
  std::string description;
  std::string file;             ///< the scenario file ("" if built in code)
  Mode mode = Mode::Formation;
  Field field;
  /// The `planner:` map (planning's PlanOptions). In formation mode longitudinal_spacing defaults to
  /// formation.set_spacing, so RT2 starts at the spacing the controller keeps.
  PlanOptions plan;
  /// Planner options of the single-tractor baseline: `planner:` overlaid with `baseline_planner:`
  /// (e.g. require_turns_inside: false where the single tractor's adjacent U-turn at the field's
  /// first swath swings beyond the side edge).
  PlanOptions baseline_plan;
  TractorConfig rt1;
  TractorConfig rt2;            ///< unused in single mode
  FormationOptions formation;
  CooperationOptions cooperation;
  SimOptions sim;

  /// Checks the parts the simulator owns, re-validates the others' options and checks the planned
  /// speeds against the speeds the tractors drive.
  void validate() const;
  /// Plans the job (and its single-tractor baseline when one runs) and refuses it when a route's
  /// driving time plus room for waits exceeds sim.time_limit (docs/simulator.md). fromYaml calls it.
  void checkPlansFit() const;

  /// Reads a scenario file. Keys: name, description, mode (formation | single), field (a file whose
  /// root has `field:`, or an inline field map), planner {...}, baseline_planner {...}, tractors {rt1: FILE, rt2: FILE},
  /// formation {...}, cooperation {...}, sim {...}. Relative file names are tried against the
  /// scenario's directory first, then against `config_dir` (default: the scenario directory's parent,
  /// i.e. the repo's config/). Unknown keys are errors.
  static ScenarioOptions fromFile(const std::string& file, const std::string& config_dir = "");
  /// The same from an already loaded document; `base_dir` resolves relative names.
  static ScenarioOptions fromYaml(const YamlReader& r, const std::string& base_dir, const std::string& config_dir);

  /// The same scenario as a single-tractor baseline (rt1 alone, same field and plan options).
  ScenarioOptions singleBaseline() const;
};

/// "formation" | "single".
std::string toString(ScenarioOptions::Mode mode);

/// Resolves `name` (a config file name) against `base_dir`, then `config_dir`; throws InvalidInput
/// naming `param` when neither holds it.
std::string resolveConfigPath(const std::string& param, const std::string& name, const std::string& base_dir,
                              const std::string& config_dir);

/// Reads a tractor config file into a TractorConfig (id from the file must match `id`).
TractorConfig loadTractorConfig(const std::string& param, const std::string& id, const std::string& file);

}  // namespace tractor_coop
