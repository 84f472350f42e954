#pragma once

#include <Eigen/Core>

namespace tractor_coop {

/// The formation quantities of Eq. 13 for RT1's current pass (x0, y0) -> (x0', y0'), as printed in
/// the paper, plus the signed forms the controllers use. Eq. 13 uses unsigned distances, so its d
/// cannot say which tractor is ahead and its d1, d2 stay positive past the pass end; the signed
/// fields can. All values in m.
struct FormationGeometry {
  // Eq. 13 as printed.
  double L1 = 0.0;  ///< |distance| of RT1 to the pass line
  double L2 = 0.0;  ///< |distance| of RT2 to the pass line
  double l = 0.0;   ///< L1 - L2 (lateral displacement)
  double d = 0.0;   ///< sqrt(|RT1 - RT2|^2 - l^2) (longitudinal distance, unsigned)
  double d1 = 0.0;  ///< sqrt(|RT1 - end|^2 - L1^2): RT1's distance to the pass end
  double d2 = 0.0;  ///< sqrt(|RT2 - end|^2 - L2^2): RT2's distance to the pass end
  double d3 = 0.0;  ///< pass length |end - start|
  // Signed forms; u is the unit pass direction, n = u turned +90 deg (left, REP 103).
  double longitudinal = 0.0;  ///< (RT1 - RT2) . u: > 0 while RT1 leads
  double lateral = 0.0;       ///< (RT1 - RT2) . n: > 0 while RT1 is left of RT2
  double rt1_to_end = 0.0;    ///< d3 - (RT1 - start) . u: signed d1, < 0 beyond the end
  double rt2_to_end = 0.0;    ///< d3 - (RT2 - start) . u: signed d2, < 0 beyond the end
  double rt1_progress = 0.0;  ///< (RT1 - start) . u: the paper's d3 - d1, signed
};

/// Computes Eq. 13 and the signed forms. Throws InvalidInput for non-finite inputs or a pass
/// shorter than 1 mm (no direction).
FormationGeometry formationGeometry(const Eigen::Vector2d& pass_start, const Eigen::Vector2d& pass_end,
                                    const Eigen::Vector2d& rt1, const Eigen::Vector2d& rt2);

/// Signed distance from `p` to the end of the pass start -> end along the pass direction
/// (d3 - progress): > 0 before the end, < 0 beyond it. Same validation as formationGeometry.
double signedDistanceToPassEnd(const Eigen::Vector2d& pass_start, const Eigen::Vector2d& pass_end,
                               const Eigen::Vector2d& p);

}  // namespace tractor_coop
