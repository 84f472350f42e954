#include <gtest/gtest.h>

#include <functional>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/common/YamlRead.hpp"
#include "tractor_coop_core/coop/FormationController.hpp"
#include "tractor_coop_core/testing/ErrorOf.hpp"

using namespace tractor_coop;
using tractor_coop::test_support::errorOf;

namespace {

// Only the named gains; the others zero.
FormationOptions gains(double kp, double ki, double kd, double tau = 0.0, double integral_limit = 10.0) {
  FormationOptions o;
  o.kp = kp;
  o.ki = ki;
  o.kd = kd;
  o.derivative_filter_tau = tau;
  o.integral_limit = integral_limit;
  return o;
}

const double kVset = 3.0 / 3.6;
const double kVmax = 3.5 / 3.6;

}  // namespace

TEST(Eq17, PaperNumbersAndTheirRounding) {
  // 2.7 + 3.3 + 0.5 * (15 / 3.6) * 2.5 = 6 + 5.2083 = 11.2083 m: the paper's "12 m" is this rounded up.
  EXPECT_NEAR(eq17Spacing(2.7, 3.3, 15.0 / 3.6, 2.5), 11.208333333333334, 1e-12);
  // 2.7 + 3.3 + 0.5 * 1 * 2.5 = 7.25 m: the paper's "8 m" is this rounded up.
  EXPECT_NEAR(eq17Spacing(2.7, 3.3, 1.0, 2.5), 7.25, 1e-12);
  FormationOptions o;
  EXPECT_DOUBLE_EQ(o.defaultSpacing(), 12.0);
  EXPECT_DOUBLE_EQ(o.minSpacing(), 8.0);
  o.round_up_to_metre = false;
  EXPECT_NEAR(o.defaultSpacing(), 11.208333333333334, 1e-12);
  EXPECT_DOUBLE_EQ(o.minSpacing(), 7.25);
}

TEST(Eq17, SpacingBelowTheMinimumIsRejectedWithTheNumbers) {
  FormationOptions o;
  o.set_spacing = 7.5;
  EXPECT_EQ(errorOf([&] { o.validate(); }),
            "formation.set_spacing = 7.5: is below the Eq. 17 minimum 8 m (rt1's footprint.l_rear 2.7 + rt2's footprint.l_front 3.3 + "
            "0.5 * 1 m/s * 2.5 s = 7.25 m, rounded up)");
  o.set_spacing = 8.0;
  EXPECT_NO_THROW(o.validate());
  o.round_up_to_metre = false;
  o.set_spacing = 7.2;
  EXPECT_EQ(errorOf([&] { o.validate(); }),
            "formation.set_spacing = 7.2: is below the Eq. 17 minimum 7.25 m (rt1's footprint.l_rear 2.7 + rt2's footprint.l_front 3.3 + "
            "0.5 * 1 m/s * 2.5 s = 7.25 m)");
}

TEST(FormationOptions, FromYamlUsesFootprintsAndDefaultsToEq17) {
  const TractorFootprint rt1{2.3, 3.0, 2.7};
  const TractorFootprint rt2{2.3, 3.3, 2.4};
  const YamlReader r(YAML::Load("{v_set_kmh: 3.6, v_max_kmh: 7.2, gains: {kp: 0.2}}"), "coop.formation");
  const FormationOptions o = FormationOptions::fromYaml(r, rt1, rt2);
  EXPECT_DOUBLE_EQ(o.set_spacing, 12.0);
  EXPECT_DOUBLE_EQ(o.v_set, 1.0);
  EXPECT_DOUBLE_EQ(o.v_max, 2.0);
  EXPECT_DOUBLE_EQ(o.kp, 0.2);
  EXPECT_DOUBLE_EQ(o.ki, FormationOptions{}.ki);

  // Longer tractors: 4 + 5 + 0.5 * 15/3.6 * 2 = 13.17 -> 14 m.
  const FormationOptions big = FormationOptions::fromYaml(
      YamlReader(YAML::Load("{eq17: {t_em_stop: 2.0}}"), "f"), TractorFootprint{2.3, 3.0, 4.0},
      TractorFootprint{2.3, 5.0, 2.4});
  EXPECT_DOUBLE_EQ(big.set_spacing, 14.0);

  EXPECT_EQ(errorOf([&] {
              FormationOptions::fromYaml(YamlReader(YAML::Load("{set_spacing: 6}"), "coop.formation"), rt1, rt2);
            }),
            "coop.formation.set_spacing = 6: is below the Eq. 17 minimum 8 m (rt1's footprint.l_rear 2.7 + rt2's footprint.l_front 3.3 + "
            "0.5 * 1 m/s * 2.5 s = 7.25 m, rounded up)");
  EXPECT_EQ(errorOf([&] {
              FormationOptions::fromYaml(YamlReader(YAML::Load("{v_set_kmh: 4, v_max_kmh: 3.5}"), "f"), rt1, rt2);
            }).rfind("f.v_set = ", 0),
            0u);
  EXPECT_EQ(errorOf([&] { FormationOptions::fromYaml(YamlReader(YAML::Load("{kp: 1}"), "f"), rt1, rt2); }),
            "f.kp = <unknown key>: is not a known parameter (typo?)");
}

TEST(FormationController, ProportionalTermSlowsRT1WhenRT2FallsBehind) {
  FormationController c(gains(0.1, 0.0, 0.0));
  // d = 14 > 12: e = -2, temp = -0.2 m/s, half to each.
  const FormationOutput behind = c.step(0.1, 14.0);
  EXPECT_NEAR(behind.error, -2.0, 1e-12);
  EXPECT_NEAR(behind.p_term, -0.2, 1e-12);
  EXPECT_NEAR(behind.v1, kVset - 0.1, 1e-12);
  EXPECT_NEAR(behind.v2, kVset + 0.1, 1e-12);
  EXPECT_FALSE(behind.saturated);
  // d = 11 < 12: RT2 too close, RT1 speeds up and RT2 slows down.
  const FormationOutput close = c.step(0.1, 11.0);
  EXPECT_NEAR(close.v1, kVset + 0.05, 1e-12);
  EXPECT_NEAR(close.v2, kVset - 0.05, 1e-12);
}

TEST(FormationController, IntegralTermAccumulatesErrorTimesDt) {
  FormationController c(gains(0.0, 0.01, 0.0));
  FormationOutput out;
  for (int i = 0; i < 4; ++i) out = c.step(0.5, 13.0);  // e = -1 for 2 s
  EXPECT_NEAR(c.integral(), -2.0, 1e-12);
  EXPECT_NEAR(out.i_term, -0.02, 1e-12);
  EXPECT_NEAR(out.v1, kVset - 0.01, 1e-12);
  EXPECT_NEAR(out.v2, kVset + 0.01, 1e-12);
}

TEST(FormationController, DerivativeTermOnTheErrorRateWithOptionalFilter) {
  FormationController raw(gains(0.0, 0.0, 0.5));
  EXPECT_DOUBLE_EQ(raw.step(0.5, 12.0).d_term, 0.0);  // first cycle: no history, no kick
  // e goes 0 -> -0.1 in 0.5 s: de/dt = -0.2, d term -0.1.
  const FormationOutput out = raw.step(0.5, 12.1);
  EXPECT_NEAR(out.d_term, -0.1, 1e-12);
  EXPECT_NEAR(out.v1, kVset - 0.05, 1e-12);

  FormationController filtered(gains(0.0, 0.0, 0.5, 0.5));  // alpha = dt / (tau + dt) = 0.5
  filtered.step(0.5, 12.0);
  EXPECT_NEAR(filtered.step(0.5, 12.1).d_term, -0.05, 1e-12);
  EXPECT_NEAR(filtered.step(0.5, 12.1).d_term, -0.025, 1e-12);  // rate 0 now: decays by alpha
}

TEST(FormationController, SpeedsAreClampedToZeroAndVmax) {
  FormationController c(gains(1.0, 0.0, 0.0));
  const FormationOutput out = c.step(0.1, 17.0);  // temp = -5 m/s
  EXPECT_DOUBLE_EQ(out.temp, -5.0);
  EXPECT_DOUBLE_EQ(out.v1, 0.0);
  EXPECT_DOUBLE_EQ(out.v2, kVmax);
  EXPECT_TRUE(out.saturated);
  const FormationOutput other = c.step(0.1, 7.0);  // temp = +5 m/s
  EXPECT_DOUBLE_EQ(other.v1, kVmax);
  EXPECT_DOUBLE_EQ(other.v2, 0.0);
}

TEST(FormationController, AntiWindupIntegralStopsGrowingWhileSaturated) {
  FormationController c(gains(1.0, 0.1, 0.0));
  for (int i = 0; i < 50; ++i) {
    const FormationOutput out = c.step(0.1, 17.0);
    ASSERT_TRUE(out.saturated);
  }
  EXPECT_DOUBLE_EQ(c.integral(), 0.0);  // without anti-windup: 50 * 0.1 * -5 = -25
  // Out of saturation (e = -0.2, temp = -0.2): it integrates again.
  const FormationOutput out = c.step(0.1, 12.2);
  EXPECT_FALSE(out.saturated);
  EXPECT_NEAR(c.integral(), -0.02, 1e-12);
}

TEST(FormationController, IntegralTermIsBoundedByIntegralLimit) {
  FormationController c(gains(0.0, 0.1, 0.0, 0.0, 0.05));
  FormationOutput out;
  for (int i = 0; i < 100; ++i) out = c.step(0.1, 13.0);  // would reach -10 m*s
  EXPECT_NEAR(c.integral(), -0.5, 1e-12);                  // 0.05 / 0.1
  EXPECT_NEAR(out.i_term, -0.05, 1e-12);
  EXPECT_FALSE(out.saturated);
  c.reset();
  EXPECT_DOUBLE_EQ(c.integral(), 0.0);
}

TEST(FormationController, ObservationStepUsesSignedSpacingAlongRT1Pass) {
  FormationController c(gains(0.2, 0.0, 0.0));
  TractorObservation rt1, rt2;
  rt1.pass_start = {0, 3.3};
  rt1.pass_end = {100, 3.3};
  rt1.pose = {50, 3.3, 0};
  rt2.pass_start = {0, 1.1};
  rt2.pass_end = {100, 1.1};
  rt2.pose = {53, 1.1, 0};  // RT2 3 m AHEAD: Eq. 13's unsigned d would say 3 m behind
  const FormationOutput out = c.step(0.1, rt1, rt2);
  EXPECT_NEAR(out.spacing, -3.0, 1e-12);
  EXPECT_NEAR(out.error, 15.0, 1e-12);
  EXPECT_DOUBLE_EQ(out.v1, kVmax);
  EXPECT_DOUBLE_EQ(out.v2, 0.0);
}

TEST(FormationController, RejectsBadOptionsAndInputs) {
  FormationOptions o;
  o.kp = -1;
  EXPECT_EQ(errorOf([&] { FormationController c(o); }), "formation.gains.kp = -1: must be >= 0");
  FormationController c{FormationOptions{}};
  EXPECT_EQ(errorOf([&] { c.step(0.0, 12.0); }), "dt = 0: must be > 0");
  EXPECT_EQ(errorOf([&] { c.step(0.1, NAN); }), "longitudinal_spacing = nan: must be a finite number");
}
