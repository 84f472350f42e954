#pragma once

#include <string>
#include <vector>

#include "tractor_coop_core/coop/TurningCooperation.hpp"
#include "tractor_coop_core/planning/CoveragePlanner.hpp"
#include "tractor_coop_core/safety/TractorFootprint.hpp"

namespace tractor_coop {

/// m each tractor may deviate from its swath line while it passes the other (the largest lateral
/// error on passes measured in the batch simulator is 0.11 m, RTK noise included): the pass-by check
/// asks for twice this on top of the zone limit.
constexpr double kPassByTrackingAllowance = 0.1;

/// One headland turn of a formation plan seen as a pass-by: after turn `turn` RT1 drives its whole
/// next pass (swath rt1_swath) while RT2 is still on, or waits at the end of, its pass (swath
/// rt2_swath), the two driving towards each other. `distance` is the smallest distance between the two
/// swath lines, m.
struct PassBy {
  int turn = 0;       ///< 0-based turn of the formation (formation pass turn -> turn + 1)
  int from_pass = 0;  ///< formation pass (0-based, low-y first) the turn leaves
  int to_pass = 0;    ///< formation pass it enters
  int rt1_swath = 0;  ///< RT1's swath on to_pass (0-based)
  int rt2_swath = 0;  ///< RT2's swath on from_pass (0-based)
  double distance = 0.0;
};

/// Every pass-by of a formation plan, in turn order.
std::vector<PassBy> passBys(const Plan& plan);

/// m the two zones need between the swath lines to pass each other with the zone distance at or
/// above the limit: circle r1 + r2 (Eq. 1), rectangle (l_width1 + l_width2) / 2, plus the limit and
/// twice kPassByTrackingAllowance.
double passByClearanceNeeded(SafetyModel model, const TractorFootprint& rt1, const TractorFootprint& rt2,
                             double zone_limit);

/// The safety invariant of the plan's geometry: the cooperation holds RT2 at its pass end while RT1
/// turns, but nothing can hold RT1 off its next pass, and RT2 cannot leave its pass before RT1 has
/// left the headland; so the zones must clear each other on every pass-by, or the configuration is
/// refused. Throws InvalidInput naming `model_key` (the model and its numbers) for a model that cannot
/// pass on any order of the field, else `order_key` (the turn, both swaths, the distance and the
/// range), with what would fit.
void checkPassClearance(const Plan& plan, const CooperationOptions& cooperation, const TractorFootprint& rt1,
                        const TractorFootprint& rt2, const std::string& order_key = "planner.order",
                        const std::string& model_key = "cooperation.safety_model");

}  // namespace tractor_coop
