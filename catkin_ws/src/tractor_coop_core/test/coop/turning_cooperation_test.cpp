#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/common/YamlRead.hpp"
#include "tractor_coop_core/coop/TurningCooperation.hpp"

using namespace tractor_coop;
using Eigen::Vector2d;

namespace tractor_coop {
// Readable parameter names in gtest output.
void PrintTo(SafetyModel m, std::ostream* os) { *os << toString(m); }
}  // namespace tractor_coop

namespace {

const TractorFootprint kRT1{2.3, 3.0, 2.7};  // the paper's tractors
const TractorFootprint kRT2{2.3, 3.3, 2.4};
const double kVset = 3.0 / 3.6;
const double kVmax = 3.5 / 3.6;
const double kPi = 3.141592653589793;

// Paper field: 2.2 m swaths, 100 m rows; formation pass p covers swaths 2p (RT2) and 2p + 1 (RT1).
struct PassLine {
  Vector2d start, end;
};
PassLine rt1Pass(int p, double y_step = 4.4) {
  const double y = 3.3 + p * y_step;
  return p % 2 == 0 ? PassLine{{0, y}, {100, y}} : PassLine{{100, y}, {0, y}};
}
PassLine rt2Pass(int p, double y_step = 4.4) {
  const double y = 1.1 + p * y_step;
  return p % 2 == 0 ? PassLine{{0, y}, {100, y}} : PassLine{{100, y}, {0, y}};
}

TractorObservation obs(const Pose2& pose, int pass, TurnState tf, const PassLine& line) {
  TractorObservation o;
  o.pose = pose;
  o.pass_index = pass;
  o.turn_state = tf;
  o.pass_start = line.start;
  o.pass_end = line.end;
  o.speed = 0.5;
  return o;
}

CooperationOptions coopOptions(SafetyModel model) {
  CooperationOptions o;
  o.model = model;
  return o;
}

// The options of the prediction tests: the 2.5 s horizon set explicitly.
CooperationOptions predictiveOptions(SafetyModel model) {
  CooperationOptions o = coopOptions(model);
  o.prediction_horizon = 2.5;
  return o;
}

FormationOptions pOnly() {
  FormationOptions f;
  f.ki = 0.0;
  f.kd = 0.0;
  return f;  // kp = 0.1
}

// Centre gap between two same-heading tractors in line, RT1 ahead, for a wanted zone distance.
double centreGapFor(SafetyModel model, double zone_distance) {
  if (model == SafetyModel::Rectangle) return zone_distance + kRT1.l_rear + kRT2.l_front;  // rear to front
  const double r1 = std::sqrt(1.15 * 1.15 + 3.0 * 3.0);  // Eq. 1
  const double r2 = std::sqrt(1.15 * 1.15 + 3.3 * 3.3);
  return zone_distance + r1 + r2;  // Eq. 2
}

// RT1 at (150, 20) heading +x, RT2 in line behind it with `clearance` m of zone distance; both on
// formation pass `pass` (lines of pass 0) with the given T_F and speeds.
struct InLine {
  TractorObservation rt1, rt2;
};
InLine inLine(SafetyModel model, double clearance, int pass, TurnState rt1_tf, double rt1_speed, TurnState rt2_tf,
              double rt2_speed) {
  InLine p{obs({150, 20, 0}, pass, rt1_tf, rt1Pass(0)),
           obs({150.0 - centreGapFor(model, clearance), 20, 0}, pass, rt2_tf, rt2Pass(0))};
  p.rt1.speed = rt1_speed;
  p.rt2.speed = rt2_speed;
  return p;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST(TurningCooperation, FormationControlOnFirstPassAndStep4OnLaterPass) {
  TurningCooperation coop(coopOptions(SafetyModel::Rectangle), pOnly(), kRT1, kRT2);
  // Pass 0 along +x, RT2 14 m behind: e = -2, temp = -0.2.
  CooperationOutput out = coop.step(0.1, obs({60, 3.3, 0}, 0, 0, rt1Pass(0)), obs({46, 1.1, 0}, 0, 0, rt2Pass(0)));
  EXPECT_EQ(out.status.step, CoopStep::Formation);
  ASSERT_TRUE(out.status.formation_active);
  ASSERT_TRUE(out.rt1.speed_setpoint && out.rt2.speed_setpoint);
  EXPECT_NEAR(*out.rt1.speed_setpoint, kVset - 0.1, 1e-12);
  EXPECT_NEAR(*out.rt2.speed_setpoint, kVset + 0.1, 1e-12);
  EXPECT_FALSE(out.rt1.stop || out.rt2.stop);
  EXPECT_DOUBLE_EQ(out.rt1.speed_limit, kVmax);
  EXPECT_NEAR(out.status.geometry.longitudinal, 14.0, 1e-12);

  // Pass 1 runs along -x: spacing is measured along RT1's pass direction, RT2 10 m behind.
  out = coop.step(0.1, obs({40, 7.7, kPi}, 1, 0, rt1Pass(1)), obs({50, 5.5, kPi}, 1, 0, rt2Pass(1)));
  EXPECT_EQ(out.status.step, CoopStep::FormationResumed);
  ASSERT_TRUE(out.status.formation_active);
  EXPECT_NEAR(out.status.geometry.longitudinal, 10.0, 1e-12);
  EXPECT_NEAR(*out.rt1.speed_setpoint, kVset + 0.1, 1e-12);
  EXPECT_NEAR(*out.rt2.speed_setpoint, kVset - 0.1, 1e-12);
}

class ByModel : public ::testing::TestWithParam<SafetyModel> {};

TEST_P(ByModel, Step1RT2StopsAtD2LimitWhileRT1TurnStateBelow4) {
  TurningCooperation coop(coopOptions(GetParam()), pOnly(), kRT1, kRT2);
  const Pose2 rt1_in_headland{106, 8, kPi / 2};
  auto rt2At = [](double x) {  // standing, so the prediction equals the current position
    TractorObservation o = obs({x, 1.1, 0}, 0, 0, rt2Pass(0));
    o.speed = 0.0;
    return o;
  };
  // d2 = 2.5 m: RT2 keeps working.
  CooperationOutput out = coop.step(0.1, obs(rt1_in_headland, 0, 2, rt1Pass(0)), rt2At(97.5));
  EXPECT_EQ(out.status.step, CoopStep::RT1Turning);
  EXPECT_GT(out.status.zone_distance, out.status.zone_limit + 0.1);  // the zone rule is not what acts here
  EXPECT_FALSE(out.rt2.stop);
  EXPECT_FALSE(out.status.formation_active);
  EXPECT_FALSE(out.rt2.speed_setpoint.has_value());  // formation suspended: plan speed

  for (TurnState tf : {1, 2, 3}) {  // d2 = 1.5 m < 2 m and T_F < 4: RT2 waits
    out = coop.step(0.1, obs(rt1_in_headland, 0, tf, rt1Pass(0)), rt2At(98.5));
    EXPECT_TRUE(out.rt2.stop) << "T_F " << tf;
    EXPECT_TRUE(contains(out.rt2.wait_reason, "step 1: d2 = 1.500 m (predicted 1.500 m) below 2.000 m")) << out.rt2.wait_reason;
    EXPECT_FALSE(out.rt1.stop);
  }
  // RT1 reaches T_F 4: RT2 continues (step 2).
  out = coop.step(0.1, obs(rt1_in_headland, 0, 4, rt1Pass(0)), rt2At(98.5));
  EXPECT_EQ(out.status.step, CoopStep::TurningTogether);
  EXPECT_FALSE(out.rt2.stop) << out.rt2.wait_reason;
}

TEST_P(ByModel, Step1PredictsD2SoRT2StopsBeforeItsLimitNotBeyond) {
  CooperationOptions o = predictiveOptions(GetParam());
  const TractorObservation rt1 = obs({106, 8, kPi / 2}, 0, 2, rt1Pass(0));
  TractorObservation rt2 = obs({95.0, 1.1, 0}, 0, 0, rt2Pass(0));  // d2 = 5 m
  rt2.speed = 0.5;
  rt2.intended_speed = 0.8;  // 2.5 s ahead at 0.8 m/s: d2 = 3 m, still clear
  TurningCooperation coop(o, pOnly(), kRT1, kRT2);
  EXPECT_FALSE(coop.step(0.1, rt1, rt2).rt2.stop);
  rt2.intended_speed = 1.4;  // 2.5 s ahead at 1.4 m/s: d2 = 1.5 m < 2 m
  CooperationOutput out = coop.step(0.1, rt1, rt2);
  EXPECT_TRUE(out.rt2.stop);
  EXPECT_TRUE(contains(out.rt2.wait_reason, "step 1: d2 = 5.000 m (predicted 1.500 m)")) << out.rt2.wait_reason;
  o.prediction_horizon = 0.0;
  TurningCooperation current_only(o, pOnly(), kRT1, kRT2);
  EXPECT_FALSE(current_only.step(0.1, rt1, rt2).rt2.stop);
}

TEST_P(ByModel, Step2RT2StopsAndWaitsWhileZonesTooClose) {
  const SafetyModel model = GetParam();
  TurningCooperation coop(coopOptions(model), pOnly(), kRT1, kRT2);
  const double limit = coop.options().zoneLimit();
  EXPECT_DOUBLE_EQ(limit, model == SafetyModel::Rectangle ? 0.5 : 0.0);
  auto cycle = [&](double zone) {
    const double x2 = 150.0 - centreGapFor(model, zone);
    return coop.step(0.1, obs({150, 20, 0}, 0, 5, rt1Pass(0)), obs({x2, 20, 0}, 0, 1, rt2Pass(0)));
  };
  CooperationOutput out = cycle(limit + 0.05);  // just above the limit: go
  EXPECT_EQ(out.status.step, CoopStep::TurningTogether);
  EXPECT_NEAR(out.status.zone_distance, limit + 0.05, 1e-9);
  EXPECT_FALSE(out.rt2.stop);

  out = cycle(limit - 0.2);  // too close: RT2 stops, RT1 goes on
  EXPECT_NEAR(out.status.zone_distance, limit - 0.2, 1e-9);
  EXPECT_TRUE(out.rt2.stop);
  EXPECT_TRUE(out.status.rt2_held_by_zone);
  EXPECT_TRUE(contains(out.rt2.wait_reason, "zone distance")) << out.rt2.wait_reason;
  EXPECT_FALSE(out.rt1.stop);

  out = cycle(limit + 0.05);  // waiting RT2 resumes only above limit + hysteresis (0.1 m)
  EXPECT_TRUE(out.rt2.stop);
  out = cycle(limit + 0.15);
  EXPECT_FALSE(out.rt2.stop);
  EXPECT_FALSE(out.status.rt2_held_by_zone);
}

TEST_P(ByModel, DeadlockAvoidanceRT1SkipsReverseLegWhenRT2WaitsAndZonesTooClose) {
  const SafetyModel model = GetParam();
  TurningCooperation coop(coopOptions(model), pOnly(), kRT1, kRT2);
  const double limit = coop.options().zoneLimit();
  auto cycle = [&](int pass, TurnState tf, double zone) {
    const double x2 = 150.0 - centreGapFor(model, zone);
    return coop.step(0.1, obs({150, 20, 0}, pass, tf, rt1Pass(pass)), obs({x2, 20, 0}, pass, 0, rt2Pass(pass)));
  };
  // T_F 6 (not the reverse leg): no skip even with RT2 waiting.
  EXPECT_FALSE(cycle(0, 6, limit - 0.2).rt1.skip_turn_step);
  EXPECT_FALSE(cycle(0, 6, limit - 0.2).rt1.skip_turn_step);
  // T_F 7, RT2 already waiting, zones too close: skip 7 -> 8.
  CooperationOutput out = cycle(0, 7, limit - 0.2);
  EXPECT_TRUE(out.rt1.skip_turn_step);
  EXPECT_TRUE(out.status.skip_issued);
  EXPECT_TRUE(out.rt2.stop);
  EXPECT_FALSE(out.rt1.stop);
  // Sent once per turn: the observation may still say T_F 7 for a cycle or two.
  EXPECT_FALSE(cycle(0, 7, limit - 0.2).rt1.skip_turn_step);
  // The next turn may skip again.
  EXPECT_TRUE(cycle(1, 7, limit - 0.2).rt1.skip_turn_step);
}

// The reverse leg is judged when the navigator starts it: the tractor, a dead time behind, still
// settles to F (vehicle T_F 6) while the intended speed is already the reverse one.
TEST_P(ByModel, ReverseLegJudgedWhenTheNavigatorStartsIt) {
  const SafetyModel model = GetParam();
  TurningCooperation coop(coopOptions(model), pOnly(), kRT1, kRT2);
  const double limit = coop.options().zoneLimit();
  auto cycle = [&](TurnState tf, double intended, double zone) {
    const double x2 = 150.0 - centreGapFor(model, zone);
    TractorObservation o1 = obs({150, 20, 0}, 0, tf, rt1Pass(0));
    o1.intended_speed = intended;
    return coop.step(0.1, o1, obs({x2, 20, 0}, 0, 0, rt2Pass(0)));
  };
  EXPECT_FALSE(cycle(6, 0.5, limit - 0.2).rt1.skip_turn_step);  // settling forward: RT2 told to wait
  EXPECT_TRUE(cycle(6, -0.5, limit - 0.2).rt1.skip_turn_step);  // navigator now reversing: skip
}

// Judged once per leg with RT2 at rest: a later cycle whose (noisy) estimate dips below the limit
// does not abandon a leg that was judged clear; RT2 coming to rest anew is judged again.
TEST_P(ByModel, ReverseLegJudgedOncePerRt2Rest) {
  const SafetyModel model = GetParam();
  TurningCooperation coop(coopOptions(model), pOnly(), kRT1, kRT2);
  const double limit = coop.options().zoneLimit();
  auto cycle = [&](double zone) {
    const double x2 = 150.0 - centreGapFor(model, zone);
    return coop.step(0.1, obs({150, 20, 0}, 0, 7, rt1Pass(0)), obs({x2, 20, 0}, 0, 0, rt2Pass(0)));
  };
  EXPECT_FALSE(cycle(limit - 0.2).rt1.skip_turn_step);  // RT2 told to stop: not waiting yet
  EXPECT_FALSE(cycle(limit + 0.05).rt1.skip_turn_step);  // waiting (hysteresis); judged: clear
  EXPECT_FALSE(cycle(limit - 0.01).rt1.skip_turn_step);  // the same leg: not judged again
  EXPECT_FALSE(cycle(limit + 1.0).rt2.stop);              // RT2 let go ...
  EXPECT_TRUE(cycle(limit - 0.2).rt2.stop);               // ... and stopped anew
  EXPECT_TRUE(cycle(limit - 0.2).rt1.skip_turn_step);     // judged again, too close: skip
}

TEST_P(ByModel, NoSkipUnlessRT2WasAlreadyWaitingAndZonesTooClose) {
  const SafetyModel model = GetParam();
  TurningCooperation coop(coopOptions(model), pOnly(), kRT1, kRT2);
  const double limit = coop.options().zoneLimit();
  auto cycle = [&](double zone) {
    const double x2 = 150.0 - centreGapFor(model, zone);
    return coop.step(0.1, obs({150, 20, 0}, 0, 7, rt1Pass(0)), obs({x2, 20, 0}, 0, 0, rt2Pass(0)));
  };
  // First close cycle: RT2 was not waiting yet; it is told to stop now, RT1 does not skip yet.
  CooperationOutput out = cycle(limit - 0.2);
  EXPECT_TRUE(out.rt2.stop);
  EXPECT_FALSE(out.rt1.skip_turn_step);
  // Zones clear again (RT2 was waiting): no skip.
  out = cycle(limit + 1.0);
  EXPECT_FALSE(out.rt1.skip_turn_step);
  EXPECT_FALSE(out.rt2.stop);
}

TEST_P(ByModel, PredictionStopsRT2BeforeTheGapCloses) {
  const SafetyModel model = GetParam();
  CooperationOptions o = predictiveOptions(model);
  const double limit = o.zoneLimit();
  // RT1 standing, RT2 closing in at 0.5 m/s with 1.0 m of clearance: 2.5 s * 0.5 m/s = 1.25 m ahead
  // the gap is -0.25 m, so with the default horizon RT2 is stopped now, while the gap is still 1.0 m.
  auto [rt1, rt2] = inLine(model, limit + 1.0, 0, 5, 0.0, 1, 0.5);
  TurningCooperation predictive(o, pOnly(), kRT1, kRT2);
  CooperationOutput out = predictive.step(0.1, rt1, rt2);
  EXPECT_NEAR(out.status.zone_distance, limit + 1.0, 1e-9);
  EXPECT_NEAR(out.status.predicted_zone_distance, limit - 0.25, 1e-9);
  EXPECT_TRUE(out.rt2.stop);
  EXPECT_TRUE(contains(out.rt2.wait_reason, "predicted")) << out.rt2.wait_reason;

  o.prediction_horizon = 0.0;  // current distance only
  TurningCooperation current_only(o, pOnly(), kRT1, kRT2);
  out = current_only.step(0.1, rt1, rt2);
  EXPECT_DOUBLE_EQ(out.status.predicted_zone_distance, out.status.zone_distance);
  EXPECT_FALSE(out.rt2.stop);

  // Reversing away is no reason to stop.
  rt2.speed = -0.5;
  TurningCooperation away(coopOptions(model), pOnly(), kRT1, kRT2);
  EXPECT_FALSE(away.step(0.1, rt1, rt2).rt2.stop);
}

TEST_P(ByModel, PredictionStopsAtTheTractorsOwnStoppingPoint) {
  const SafetyModel model = GetParam();
  CooperationOptions o = predictiveOptions(model);
  const double limit = o.zoneLimit();
  // RT1 parked (route done); RT2 1.0 m of clearance away, intending 0.5 m/s, but its own route ends
  // 0.3 m further on: predicted clearance 0.7 m, so it may drive there.
  auto [rt1, rt2] = inLine(model, limit + 1.0, 3, 0, 0.0, 0, 0.5);
  rt1.route_done = true;
  rt2.intended_speed = 0.5;
  rt2.stop_distance = 0.3;
  TurningCooperation coop(o, pOnly(), kRT1, kRT2);
  CooperationOutput out = coop.step(0.1, rt1, rt2);
  EXPECT_NEAR(out.status.predicted_zone_distance, limit + 0.7, 1e-9);
  EXPECT_FALSE(out.rt2.stop) << out.rt2.wait_reason;
  rt2.stop_distance = std::numeric_limits<double>::infinity();  // unknown: 1.25 m ahead, too close
  EXPECT_TRUE(coop.step(0.1, rt1, rt2).rt2.stop);
  rt2.stop_distance = -1.0;
  EXPECT_THROW(coop.step(0.1, rt1, rt2), InvalidInput);
}

TEST_P(ByModel, PredictionStopsARolloutAtItsCusp) {
  const SafetyModel model = GetParam();
  CooperationOptions o = predictiveOptions(model);
  const double limit = o.zoneLimit();
  // RT1 parked; RT2 1.0 m of clearance behind it still rolls towards it at 0.5 m/s, but its
  // navigator already reverses (intended -0.5 m/s) after a cusp 0.3 m ahead: predicted clearance
  // 0.7 m, no stop. Unknown rollout: 1.25 m ahead at the observed speed, too close.
  auto [rt1, rt2] = inLine(model, limit + 1.0, 3, 0, 0.0, 0, 0.5);
  rt1.route_done = true;
  rt2.intended_speed = -0.5;
  rt2.rollout_distance = 0.3;
  TurningCooperation coop(o, pOnly(), kRT1, kRT2);
  CooperationOutput out = coop.step(0.1, rt1, rt2);
  EXPECT_NEAR(out.status.predicted_zone_distance, limit + 0.7, 1e-9);
  EXPECT_FALSE(out.rt2.stop) << out.rt2.wait_reason;
  rt2.rollout_distance = std::numeric_limits<double>::infinity();
  TurningCooperation unknown(o, pOnly(), kRT1, kRT2);
  EXPECT_TRUE(unknown.step(0.1, rt1, rt2).rt2.stop);
  // The rollout caps only the motion against the intended direction: driving on towards RT1 as
  // intended, the same 0.3 m does not shorten the prediction.
  rt2.intended_speed = 0.5;
  rt2.rollout_distance = 0.3;
  TurningCooperation ahead(o, pOnly(), kRT1, kRT2);
  EXPECT_TRUE(ahead.step(0.1, rt1, rt2).rt2.stop);
  rt2.rollout_distance = -1.0;
  EXPECT_THROW(ahead.step(0.1, rt1, rt2), InvalidInput);
}

TEST(TurningCooperation, PredictionFollowsTheCurrentArc) {
  // RT1 on a 4 m radius left arc heading +y, centre (146, 20): after a quarter circle (6.283 m) it
  // is at (146, 24) heading -x. RT2 stands at (140, 24.0) heading +x: its front is at 143.3, RT1's
  // rear (2.7 m behind, now towards +x) at 148.7, front at 143.0: overlapping, so predicted 0.
  TractorObservation rt1 = obs({150, 20, kPi / 2}, 0, 5, rt1Pass(0));
  rt1.speed = 6.283185307179586 / 2.5;  // the quarter circle within the 2.5 s horizon
  rt1.curvature = 0.25;
  TractorObservation rt2 = obs({140, 24.0, 0}, 0, 1, rt2Pass(0));
  rt2.speed = 0.0;
  const CooperationOptions o = predictiveOptions(SafetyModel::Rectangle);
  TurningCooperation coop(o, pOnly(), kRT1, kRT2);
  CooperationOutput out = coop.step(0.1, rt1, rt2);
  EXPECT_GT(out.status.zone_distance, 2.0);
  EXPECT_NEAR(out.status.predicted_zone_distance, 0.0, 1e-9);
  EXPECT_TRUE(out.rt2.stop);
  // Straight on, RT1 would run to (150, 26.3) heading +y: clear of RT2 by 5.55 m in x.
  rt1.curvature = 0.0;
  TurningCooperation straight(o, pOnly(), kRT1, kRT2);
  out = straight.step(0.1, rt1, rt2);
  EXPECT_GT(out.status.predicted_zone_distance, 2.0);
  EXPECT_FALSE(out.rt2.stop);
}

TEST_P(ByModel, PredictionLetsRT1SkipItsReverseLegBeforeTheGapCloses) {
  const SafetyModel model = GetParam();
  TurningCooperation coop(coopOptions(model), pOnly(), kRT1, kRT2);
  const double limit = coop.options().zoneLimit();
  // RT1 reversing (T_F 7) at 0.5 m/s towards a standing RT2, 1.0 m of clearance now.
  const auto [rt1, rt2] = inLine(model, limit + 1.0, 0, 7, -0.5, 0, 0.0);
  EXPECT_TRUE(coop.step(0.1, rt1, rt2).rt2.stop);          // RT2 told to wait
  EXPECT_TRUE(coop.step(0.1, rt1, rt2).rt1.skip_turn_step);  // and RT1 abandons the reverse leg
}

TEST_P(ByModel, DeadlockAvoidanceJudgesTheHeldRT2WhereItComesToRest) {
  // RT1 reversing (T_F 7) with 1.0 m of its leg left towards RT2, which closes in at 0.5 m/s and is
  // held: 1.5 m of clearance beyond the limit now. Whether RT1 abandons the leg depends on where
  // RT2 comes to rest, not on where it would go if let go (4 s * 0.5 m/s).
  const SafetyModel model = GetParam();
  auto run = [&](double rest_distance) {
    CooperationOptions o = coopOptions(model);
    o.prediction_horizon = 4.0;
    TurningCooperation coop(o, pOnly(), kRT1, kRT2);
    auto [rt1, rt2] = inLine(model, o.zoneLimit() + 1.5, 0, 7, -0.5, 0, 0.5);
    rt1.stop_distance = 1.0;
    rt2.rest_distance = rest_distance;
    EXPECT_TRUE(coop.step(0.1, rt1, rt2).rt2.stop);  // RT2 held by the prediction
    return coop.step(0.1, rt1, rt2).rt1.skip_turn_step;
  };
  EXPECT_FALSE(run(0.3));  // rests 0.2 m beyond the limit from RT1's leg end: RT1 drives it
  EXPECT_TRUE(run(0.8));   // would rest 0.3 m inside the limit: RT1 abandons the leg
  EXPECT_TRUE(run(std::numeric_limits<double>::infinity()));  // unknown: the full prediction
}

INSTANTIATE_TEST_SUITE_P(Models, ByModel, ::testing::Values(SafetyModel::Rectangle, SafetyModel::Circle),
                         [](const auto& info) { return toString(info.param); });

// Pass orders: the next formation pass 4.4 m over (adjacent) or 13.2 m over (skip 2 passes).
class ByOrder : public ::testing::TestWithParam<double> {};

TEST_P(ByOrder, Step3RT1WaitsBeyondLimitUntilRT2TurnedThenStep4) {
  const double y_step = GetParam();
  TurningCooperation coop(coopOptions(SafetyModel::Rectangle), pOnly(), kRT1, kRT2);
  const double y1 = rt1Pass(1, y_step).start.y();
  const double y2 = rt2Pass(1, y_step).start.y();
  const TractorObservation rt2_turning = obs({104, 4, kPi / 2}, 0, 5, rt2Pass(0, y_step));
  // RT1 11 m into its next pass (d3 - d1 = 11 < 12): drives on.
  CooperationOutput out = coop.step(0.1, obs({89, y1, kPi}, 1, 0, rt1Pass(1, y_step)), rt2_turning);
  EXPECT_EQ(out.status.step, CoopStep::RT2Turning);
  EXPECT_NEAR(out.status.geometry.rt1_progress, 11.0, 1e-12);
  EXPECT_FALSE(out.rt1.stop);
  EXPECT_FALSE(out.status.formation_active);
  // 12.5 m: waits.
  out = coop.step(0.1, obs({87.5, y1, kPi}, 1, 0, rt1Pass(1, y_step)), rt2_turning);
  EXPECT_TRUE(out.rt1.stop);
  EXPECT_TRUE(contains(out.rt1.wait_reason, "step 3: d3 - d1 = 12.500 m beyond 12.000 m")) << out.rt1.wait_reason;
  EXPECT_FALSE(out.rt2.stop) << out.rt2.wait_reason;
  // RT2 at T_F 9 is still turning: RT1 keeps waiting.
  out = coop.step(0.1, obs({87.5, y1, kPi}, 1, 0, rt1Pass(1, y_step)),
                  obs({100, y2, kPi}, 0, 9, rt2Pass(0, y_step)));
  EXPECT_TRUE(out.rt1.stop);
  // RT2 on its next pass: step 4, formation control again (12.5 m: e = -0.5).
  out = coop.step(0.1, obs({87.5, y1, kPi}, 1, 0, rt1Pass(1, y_step)),
                  obs({100, y2, kPi}, 1, 0, rt2Pass(1, y_step)));
  EXPECT_EQ(out.status.step, CoopStep::FormationResumed);
  EXPECT_FALSE(out.rt1.stop || out.rt2.stop);
  ASSERT_TRUE(out.status.formation_active);
  EXPECT_NEAR(*out.rt1.speed_setpoint, kVset - 0.025, 1e-12);
  EXPECT_NEAR(*out.rt2.speed_setpoint, kVset + 0.025, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Orders, ByOrder, ::testing::Values(4.4, 13.2),
                         [](const auto& info) { return info.param < 5 ? "adjacent" : "skip2"; });

TEST(TurningCooperation, Step3WaitIsReleasedWhenRT2IsHeldByTheZoneRule) {
  // RT2 finishing its turn right behind the waiting RT1: zones overlap, RT2 waits for RT1.
  const TractorObservation rt1 = obs({87.5, 7.7, kPi}, 1, 0, rt1Pass(1));
  const TractorObservation rt2 = obs({93, 5.5, kPi}, 0, 6, rt2Pass(0));
  TurningCooperation coop(coopOptions(SafetyModel::Rectangle), pOnly(), kRT1, kRT2);
  CooperationOutput out = coop.step(0.1, rt1, rt2);
  EXPECT_TRUE(out.rt2.stop);
  EXPECT_TRUE(out.status.rt2_held_by_zone);
  EXPECT_FALSE(out.rt1.stop);  // it moves on and clears the way
  EXPECT_TRUE(out.status.rt1_wait_released);

  CooperationOptions strict = coopOptions(SafetyModel::Rectangle);
  strict.release_rt1_wait_on_zone_block = false;  // the paper's rule as printed
  TurningCooperation paper(strict, pOnly(), kRT1, kRT2);
  out = paper.step(0.1, rt1, rt2);
  EXPECT_TRUE(out.rt1.stop);
  EXPECT_TRUE(out.rt2.stop);
}

TEST(TurningCooperation, LeaderTooFarAheadOrFollowerAheadWaits) {
  TurningCooperation coop(coopOptions(SafetyModel::Rectangle), pOnly(), kRT1, kRT2);
  // RT1 turning away from pass 1 while RT2 is still on pass 0.
  CooperationOutput out =
      coop.step(0.1, obs({-3, 9, kPi}, 1, 2, rt1Pass(1)), obs({60, 1.1, 0}, 0, 0, rt2Pass(0)));
  EXPECT_TRUE(out.rt1.stop);
  EXPECT_TRUE(contains(out.rt1.wait_reason, "more than one pass ahead"));
  // RT2 on pass 1 while RT1 still turns from pass 0.
  out = coop.step(0.1, obs({106, 8, kPi / 2}, 0, 6, rt1Pass(0)), obs({90, 5.5, kPi}, 1, 0, rt2Pass(1)));
  EXPECT_EQ(out.status.step, CoopStep::Solo);
  EXPECT_TRUE(out.rt2.stop);
  EXPECT_FALSE(out.rt1.stop);
}

TEST(TurningCooperation, NoFormationControlOnNonParallelPasses) {
  TurningCooperation coop(coopOptions(SafetyModel::Rectangle), pOnly(), kRT1, kRT2);
  const PassLine skewed{{0, -20}, {70.7, 50.7}};  // 45 deg off RT1's pass
  const CooperationOutput out =
      coop.step(0.1, obs({60, 3.3, 0}, 0, 0, rt1Pass(0)), obs({20, 0, kPi / 4}, 0, 0, skewed));
  EXPECT_EQ(out.status.step, CoopStep::Formation);
  EXPECT_FALSE(out.status.formation_active);
  EXPECT_FALSE(out.rt1.speed_setpoint.has_value());
}

TEST(TurningCooperation, FinishedTractorsStopAndBothFinishedIsNoDeadlock) {
  CooperationOptions o = coopOptions(SafetyModel::Rectangle);
  o.deadlock.timeout = 5.0;
  TurningCooperation coop(o, pOnly(), kRT1, kRT2);
  TractorObservation rt1 = obs({100, 3.3, 0}, 5, 0, rt1Pass(0));
  TractorObservation rt2 = obs({60, 1.1, 0}, 5, 0, rt2Pass(0));
  rt1.route_done = true;
  CooperationOutput out = coop.step(0.1, rt1, rt2);
  EXPECT_EQ(out.status.step, CoopStep::Solo);
  EXPECT_TRUE(out.rt1.stop);
  EXPECT_EQ(out.rt1.wait_reason, "route done");
  EXPECT_FALSE(out.rt2.stop);
  EXPECT_FALSE(out.rt2.speed_setpoint.has_value());
  rt2.route_done = true;
  for (int i = 0; i < 200; ++i) out = coop.step(0.1, rt1, rt2);  // 20 s standing, timeout 5 s
  EXPECT_EQ(out.status.step, CoopStep::Done);
  EXPECT_FALSE(out.status.deadlocked);
}

TEST(TurningCooperation, DeadlockMessageSaysWhenAFinishedRT1BlocksRT2) {
  // Adjacent 2.2 m swaths and 2.3 m wide zones: RT2 cannot come alongside an RT1 parked at the end.
  TractorObservation rt1 = obs({7, 25.3, kPi}, 5, 0, rt1Pass(5));
  rt1.route_done = true;
  const TractorObservation rt2 = obs({11, 23.1, kPi}, 5, 0, rt2Pass(5));
  CooperationOptions o = coopOptions(SafetyModel::Rectangle);
  o.deadlock.timeout = 1.0;
  TurningCooperation coop(o, pOnly(), kRT1, kRT2);
  coop.step(0.5, rt1, rt2);
  coop.step(0.5, rt1, rt2);
  try {
    coop.step(0.5, rt1, rt2);
    FAIL() << "no DeadlockError";
  } catch (const DeadlockError& e) {
    EXPECT_TRUE(contains(e.what(), "RT1 finished inside RT2's way")) << e.what();
  }
}

TEST(TurningCooperation, DeadlockDetectorFailsTheRunLoudly) {
  // The paper's step 3 as printed, with RT2 held by the zone of the waiting RT1: nobody moves.
  const TractorObservation rt1 = obs({87.5, 7.7, kPi}, 1, 0, rt1Pass(1));
  const TractorObservation rt2 = obs({93, 5.5, kPi}, 0, 6, rt2Pass(0));
  CooperationOptions o = coopOptions(SafetyModel::Rectangle);
  o.release_rt1_wait_on_zone_block = false;
  o.deadlock.timeout = 10.0;
  TurningCooperation coop(o, pOnly(), kRT1, kRT2);
  // dt = 0.5 s: the first cycle sets the reference, then 19 cycles = 9.5 s: not yet.
  for (int i = 0; i < 20; ++i) {
    const CooperationOutput out = coop.step(0.5, rt1, rt2);
    ASSERT_FALSE(out.status.deadlocked) << i;
  }
  try {
    coop.step(0.5, rt1, rt2);  // 10 s
    FAIL() << "no DeadlockError";
  } catch (const DeadlockError& e) {
    EXPECT_TRUE(contains(e.what(), "deadlock: neither tractor moved more than 0.200 m for 10.000 s")) << e.what();
    EXPECT_TRUE(contains(e.what(), "step 3")) << e.what();
  }

  o.deadlock.throw_on_deadlock = false;
  TurningCooperation reporting(o, pOnly(), kRT1, kRT2);
  CooperationOutput out;
  for (int i = 0; i < 21; ++i) out = reporting.step(0.5, rt1, rt2);
  EXPECT_TRUE(out.status.deadlocked);
  EXPECT_TRUE(out.rt1.stop && out.rt2.stop);
  EXPECT_TRUE(contains(out.status.rt1_wait_reason, "deadlock"));
}

TEST(CooperationOptions, FromYaml) {
  const CooperationOptions o = CooperationOptions::fromYaml(
      YamlReader(YAML::Load("{safety_model: circle, zone_limit_circle: 0.2, deadlock: {timeout: 30}}"), "coop"), 14.0);
  EXPECT_EQ(o.model, SafetyModel::Circle);
  EXPECT_DOUBLE_EQ(o.zoneLimit(), 0.2);
  EXPECT_DOUBLE_EQ(o.rt1_wait_limit, 14.0);  // the paper: RT1's limit is the set spacing
  EXPECT_DOUBLE_EQ(o.rt2_d2_limit, 2.0);
  EXPECT_DOUBLE_EQ(o.deadlock.timeout, 30.0);

  auto errorOf = [](const std::string& yaml) {
    try {
      CooperationOptions::fromYaml(YamlReader(YAML::Load(yaml), "coop"), 12.0);
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("<no error>");
  };
  EXPECT_EQ(errorOf("{safety_model: triangle}"), "coop.safety_model = triangle: must be \"circle\" or \"rectangle\"");
  EXPECT_EQ(errorOf("{zone_limit_rectangle: -0.5}"), "coop.zone_limit_rectangle = -0.5: must be in [0, 5]");
  EXPECT_EQ(errorOf("{deadlock: {timeout: 0}}"), "coop.deadlock.timeout = 0: must be in [10, 3600]");
  EXPECT_EQ(errorOf("{zone_limit: 1}"), "coop.zone_limit = <unknown key>: is not a known parameter (typo?)");
}

TEST(TurningCooperation, RejectsInvalidObservations) {
  TurningCooperation coop(coopOptions(SafetyModel::Rectangle), pOnly(), kRT1, kRT2);
  TractorObservation bad = obs({60, 3.3, 0}, 0, 10, rt1Pass(0));
  try {
    coop.step(0.1, bad, obs({46, 1.1, 0}, 0, 0, rt2Pass(0)));
    FAIL() << "no error";
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), "rt1.turn_state = 10: must be 0 (working) or a turn state 1..9");
  }
  TractorObservation nan_pose = obs({60, NAN, 0}, 0, 0, rt2Pass(0));
  EXPECT_THROW(coop.step(0.1, obs({60, 3.3, 0}, 0, 0, rt1Pass(0)), nan_pose), InvalidInput);
  EXPECT_THROW(coop.step(-0.1, obs({60, 3.3, 0}, 0, 0, rt1Pass(0)), obs({46, 1.1, 0}, 0, 0, rt2Pass(0))), InvalidInput);
}
