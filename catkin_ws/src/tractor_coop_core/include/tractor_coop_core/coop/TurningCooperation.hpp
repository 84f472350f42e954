#pragma once

#include <string>

#include "tractor_coop_core/common/YamlRead.hpp"
#include "tractor_coop_core/coop/DeadlockDetector.hpp"
#include "tractor_coop_core/coop/FormationController.hpp"
#include "tractor_coop_core/coop/FormationGeometry.hpp"
#include "tractor_coop_core/coop/Observation.hpp"
#include "tractor_coop_core/safety/SafetyModel.hpp"
#include "tractor_coop_core/safety/TractorFootprint.hpp"

namespace tractor_coop {

/// Which part of the cooperation is running (the paper's four turning steps, plus the rest).
enum class CoopStep : int {
  Formation = 0,        ///< both working on their first pass, formation control
  RT1Turning = 1,       ///< step 1: RT1 turning with T_F < 4; RT2 stops at d2 < limit
  TurningTogether = 2,  ///< step 2: RT1 T_F >= 4; RT2 stops while the zones are too close
  RT2Turning = 3,       ///< step 3: RT1 on its next pass, waits beyond d3 - d1 > limit
  FormationResumed = 4, ///< step 4: both on a later pass, formation control again
  Solo = 5,             ///< one tractor finished (or RT2 got ahead): no formation
  Done = 6,             ///< both finished
};

/// Short name of a step for logs ("step1", ...).
std::string toString(CoopStep step);

/// Turning cooperation options (paper values as defaults).
struct CooperationOptions {
  SafetyModel model = SafetyModel::Rectangle;
  double zone_limit_rectangle = 0.5;  ///< m: RT2 waits while the rectangle zone distance is below
  double zone_limit_circle = 0.0;     ///< m: the circle model's limit (Eq. 2: safe while > 0)
  double zone_hysteresis = 0.1;       ///< m: a waiting RT2 resumes above limit + hysteresis
  /// s: the zone rule also looks this far ahead, both tractors extrapolated straight at their observed
  /// and at their intended speed (TractorObservation::intended_speed), so that RT2 is stopped before
  /// the gap closes rather than after: a stop takes the actuator dead time (about 1.8 s in the paper)
  /// plus braking (half of 0.83 / 0.4 s from 3 km/h at 0.4 m/s^2): 2.85 s -> 3 s. 0 = current only.
  double prediction_horizon = 3.0;
  /// s; the scenario loader also asks for at least the tractors' stopping time.
  static constexpr double kMaxPredictionHorizon = 30.0;
  double rt2_d2_limit = 2.0;          ///< m: step 1, RT2 stops when its distance to the pass end is below
  double rt1_wait_limit = 12.0;       ///< m: step 3, RT1 waits beyond d3 - d1 > limit (= set spacing)
  /// Step 3 would deadlock if RT2 is held by the zone rule because of the waiting RT1: then RT1 is
  /// let go on. Not in the paper (its spacing makes it rare); see docs/cooperation.md.
  bool release_rt1_wait_on_zone_block = true;
  double parallel_tolerance = 0.1745;  ///< rad: formation control only on passes this parallel
  DeadlockOptions deadlock;

  /// The limit of the selected model.
  double zoneLimit() const;
  void validate(const std::string& name = "cooperation") const;
  /// Keys safety_model ("circle" | "rectangle"), zone_limit_rectangle, zone_limit_circle,
  /// zone_hysteresis, prediction_horizon, rt2_d2_limit, rt1_wait_limit (default: set_spacing),
  /// release_rt1_wait_on_zone_block, parallel_tolerance, deadlock {...}. All optional. Validated.
  static CooperationOptions fromYaml(const YamlReader& r, double set_spacing);
};

/// What the cooperation decided in one cycle and why (for logs, metrics and tests).
struct CooperationStatus {
  CoopStep step = CoopStep::Formation;
  double zone_distance = 0.0;   ///< m, the selected model's zone distance (circle: may be < 0)
  double predicted_zone_distance = 0.0;  ///< m, minimum over the prediction horizon (<= zone_distance)
  double zone_limit = 0.0;      ///< m, the selected model's limit
  double robot_distance = 0.0;  ///< m, between the observed positions (the paper's "distance between robots")
  FormationGeometry geometry;   ///< Eq. 13 along RT1's current pass
  bool formation_active = false;
  FormationOutput formation;    ///< valid while formation_active
  bool rt2_held_by_zone = false;
  bool rt1_wait_released = false;  ///< step 3 wait lifted because RT2 is held by the zone rule
  bool skip_issued = false;        ///< skip_turn_step sent to RT1 this cycle
  bool deadlocked = false;
  double still_time = 0.0;         ///< s neither tractor has moved
  std::string rt1_wait_reason;
  std::string rt2_wait_reason;
};

/// Commands for both tractors and the status of one cycle.
struct CooperationOutput {
  CooperationCommand rt1;
  CooperationCommand rt2;
  CooperationStatus status;
};

/// The paper's turning cooperation around formation control. RT1 leads; pass k of RT1 pairs with
/// pass k of RT2. Each cycle it classifies the two observations into a step and decides:
///  - formation (both working on the same pass): Eq. 14 speeds;
///  - step 1: RT2 stops while d2 < rt2_d2_limit and RT1 has not passed T_F 4 of the same turn;
///  - always: RT2 stops while the zone distance, now or predicted within prediction_horizon, is
///    below the model's limit (resumes above limit + hysteresis);
///  - deadlock avoidance: RT2 already waiting, RT1 in T_F 7 and zones too close -> RT1 skips to T_F 8
///    (once per turn);
///  - step 3: RT1 on its next pass stops once d3 - d1 > rt1_wait_limit until RT2 is on that pass;
///  - step 4: formation again.
/// Works the same for both safety models and any pass order. Pure and deterministic: the batch
/// simulator and the ROS server call step() at a fixed rate. A DeadlockDetector watches the run.
class TurningCooperation {
 public:
  /// Validates all options and both footprints.
  TurningCooperation(const CooperationOptions& options, const FormationOptions& formation,
                     const TractorFootprint& rt1, const TractorFootprint& rt2);

  /// One cycle of dt seconds (> 0). Throws InvalidInput for invalid observations and DeadlockError
  /// when deadlocked and options.deadlock.throw_on_deadlock.
  CooperationOutput step(double dt, const TractorObservation& rt1, const TractorObservation& rt2);

  const CooperationOptions& options() const { return options_; }
  const FormationController& formation() const { return formation_; }

 private:
  CooperationOptions options_;
  TractorFootprint fp1_;
  TractorFootprint fp2_;
  FormationController formation_;
  DeadlockDetector deadlock_;
  bool rt2_zone_hold_ = false;
  bool rt2_was_stopped_ = false;
  bool rt1_was_stopped_ = false;
  bool formation_was_active_ = false;
  int skip_issued_for_pass_ = -1;
  int reverse_leg_judged_for_pass_ = -1;  ///< RT1's reverse leg after this pass was judged with RT2 at rest
};

}  // namespace tractor_coop
