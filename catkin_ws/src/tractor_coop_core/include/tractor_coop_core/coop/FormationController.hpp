#pragma once

#include <string>

#include "tractor_coop_core/common/YamlRead.hpp"
#include "tractor_coop_core/coop/FormationGeometry.hpp"
#include "tractor_coop_core/coop/Observation.hpp"
#include "tractor_coop_core/safety/TractorFootprint.hpp"

namespace tractor_coop {

/// Eq. 17: set longitudinal spacing RT1.l_rear + RT2.l_front + 0.5 * speed * t_em_stop, m (raw, not
/// rounded). With the paper's numbers: 2.7 + 3.3 + 0.5 * (15 km/h) * 2.5 s = 11.21 m ("12 m") and
/// 2.7 + 3.3 + 0.5 * 1 m/s * 2.5 s = 7.25 m ("8 m"): the paper rounds up to the whole metre.
double eq17Spacing(double rt1_l_rear, double rt2_l_front, double speed, double t_em_stop);

/// Formation control options (Eq. 14 gains, speeds, and the Eq. 17 inputs that give the default
/// and the minimum spacing). Defaults are the paper's tractors and speeds.
struct FormationOptions {
  // Eq. 17 inputs.
  double rt1_l_rear = 2.7;            ///< m, RT1 safety zone behind base_link
  double rt2_l_front = 3.3;           ///< m, RT2 safety zone ahead of base_link
  double design_speed = 15.0 / 3.6;   ///< m/s, the tractor's top speed used for the default spacing
  double min_speed = 1.0;             ///< m/s, the speed used for the minimum spacing
  double t_em_stop = 2.5;             ///< s, emergency stopping time
  bool round_up_to_metre = true;      ///< as the paper: 11.21 -> 12, 7.25 -> 8
  double set_spacing = 12.0;          ///< m, d_set; must be >= minSpacing()
  static constexpr double kMaxSetSpacing = 500.0;  ///< m, beyond it the two no longer work one field together
  // Eq. 14 gains on the error e = d_set - d (see docs/cooperation.md for the sign).
  double kp = 0.1;                    ///< 1/s ("k")
  double ki = 0.005;                  ///< 1/s^2 ("a")
  double kd = 0.1;                    ///< dimensionless ("b")
  double derivative_filter_tau = 1.0; ///< s, first-order low-pass on de/dt (GNSS noise); 0 = none
  double integral_limit = 0.1;        ///< m/s, bound on |ki * integral|
  double v_set = 3.0 / 3.6;           ///< m/s, work speed (3.0 km/h)
  double v_max = 3.5 / 3.6;           ///< m/s, robot speed limit (3.5 km/h)

  /// Eq. 17 at design_speed, rounded up if round_up_to_metre.
  double defaultSpacing() const;
  /// Eq. 17 at min_speed, rounded up if round_up_to_metre.
  double minSpacing() const;
  /// Throws InvalidInput naming "<name>.<field>"; a set spacing below minSpacing() is rejected with
  /// the Eq. 17 terms in the message.
  void validate(const std::string& name = "formation") const;
  /// Reads keys set_spacing (default: defaultSpacing()), v_set_kmh, v_max_kmh, gains {kp, ki, kd,
  /// derivative_filter_tau, integral_limit}, eq17 {design_speed_kmh, min_speed, t_em_stop,
  /// round_up_to_metre}; the Eq. 17 footprint terms come from the two tractors' footprints.
  /// Validated.
  static FormationOptions fromYaml(const YamlReader& r, const TractorFootprint& rt1,
                                   const TractorFootprint& rt2);
};

/// One formation control cycle: the speeds and the terms that made them.
struct FormationOutput {
  double v1 = 0.0;           ///< RT1 speed setpoint, m/s, in [0, v_max]
  double v2 = 0.0;           ///< RT2 speed setpoint, m/s, in [0, v_max]
  double spacing = 0.0;      ///< measured signed longitudinal spacing d, m
  double error = 0.0;        ///< d_set - d, m
  double p_term = 0.0;       ///< kp * e, m/s
  double i_term = 0.0;       ///< ki * integral(e), m/s
  double d_term = 0.0;       ///< kd * filtered de/dt, m/s
  double temp = 0.0;         ///< p + i + d, m/s (Eq. 14 "temp", before the clamp)
  bool saturated = false;    ///< a clamp changed v1 or v2
};

/// Eq. 14 leader-follower speed control on the longitudinal spacing: PID on e = d_set - d, temp split
/// half to each tractor (V1 = V_set + temp/2, V2 = V_set - temp/2), each clamped to [0, v_max].
/// RT2 behind (d > d_set) gives e < 0: RT1 slows down and RT2 speeds up. Anti-windup by conditional
/// integration: while a clamp is active the integral does not grow in the clamped direction.
/// Deterministic, fixed-step; call reset() when formation resumes after a turn.
class FormationController {
 public:
  /// Validates the options.
  explicit FormationController(const FormationOptions& options);

  /// One cycle of dt seconds (> 0) with the measured signed longitudinal spacing (m, > 0 RT1 leads).
  FormationOutput step(double dt, double longitudinal_spacing);
  /// Same, with the spacing taken from Eq. 13 along RT1's current pass.
  FormationOutput step(double dt, const TractorObservation& rt1, const TractorObservation& rt2);
  /// Forgets the integral and the derivative history.
  void reset();

  double integral() const { return integral_; }  ///< integral of e dt, m*s
  const FormationOptions& options() const { return options_; }

 private:
  FormationOptions options_;
  double integral_ = 0.0;
  double filtered_derivative_ = 0.0;
  double previous_error_ = 0.0;
  bool has_previous_ = false;
};

}  // namespace tractor_coop
