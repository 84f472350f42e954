#include <gtest/gtest.h>

#include <cmath>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/coop/FormationGeometry.hpp"

using namespace tractor_coop;
using Eigen::Vector2d;

namespace {
// Eq. 13's L1, L2, l, d, d1, d2, d3 and the signed spacing (longitudinal, lateral), by hand.
struct Eq13 {
  double L1, L2, l, d, d1, d2, d3, longitudinal, lateral;
};
void expectEq13(const FormationGeometry& g, const Eq13& hand) {
  EXPECT_NEAR(g.L1, hand.L1, 1e-12);
  EXPECT_NEAR(g.L2, hand.L2, 1e-12);
  EXPECT_NEAR(g.l, hand.l, 1e-12);
  EXPECT_NEAR(g.d, hand.d, 1e-12);
  EXPECT_NEAR(g.d1, hand.d1, 1e-12);
  EXPECT_NEAR(g.d2, hand.d2, 1e-12);
  EXPECT_NEAR(g.d3, hand.d3, 1e-12);
  EXPECT_NEAR(g.longitudinal, hand.longitudinal, 1e-12);
  EXPECT_NEAR(g.lateral, hand.lateral, 1e-12);
}
}  // namespace

// Pass along +x; RT1 0.1 m left of the line, RT2 2.1 m right of it, 12 m behind.
TEST(FormationGeometry, Eq13ByHandOnAnAxisAlignedPass) {
  const FormationGeometry g = formationGeometry({0, 0}, {100, 0}, {60, 0.1}, {48, -2.1});
  // d: |RT1 - RT2|^2 = 12^2 + 2.2^2 = 148.84; minus l^2 = 4 -> 144.84. Eq. 13's d is not 12 here
  // because the tractors are on opposite sides of the line and L1, L2 are unsigned.
  expectEq13(g, {0.1, 2.1, -2.0, std::sqrt(144.84), 40.0, 52.0, 100.0, 12.0, 2.2});
  EXPECT_NEAR(g.rt1_progress, 60.0, 1e-12);
  EXPECT_NEAR(g.rt1_to_end, 40.0, 1e-12);
  EXPECT_NEAR(g.rt2_to_end, 52.0, 1e-12);
}

// Pass from (10,20) to (40,60): u = (0.6, 0.8), n = (-0.8, 0.6), length 50.
// RT1 = start + 20 u + 1 n = (21.2, 36.6); RT2 = start + 8 u - 1.2 n = (15.76, 25.68).
TEST(FormationGeometry, Eq13ByHandOnADiagonalPass) {
  const FormationGeometry g = formationGeometry({10, 20}, {40, 60}, {21.2, 36.6}, {15.76, 25.68});
  expectEq13(g, {1.0, 1.2, -0.2, std::sqrt(148.84 - 0.04), 30.0, 42.0, 50.0, 12.0, 2.2});
}

// Same side of the line: Eq. 13's d equals the longitudinal spacing exactly.
TEST(FormationGeometry, Eq13DistanceEqualsSignedSpacingWhenBothOnOneSide) {
  const FormationGeometry g = formationGeometry({0, 0}, {100, 0}, {30, 0.0}, {18, -2.2});
  EXPECT_NEAR(g.L2, 2.2, 1e-12);
  EXPECT_NEAR(g.l, -2.2, 1e-12);
  EXPECT_NEAR(g.d, 12.0, 1e-12);
  EXPECT_NEAR(g.longitudinal, 12.0, 1e-12);
}

// Eq. 13 is unsigned: past the pass end d1 stays positive and with RT2 ahead d stays positive.
TEST(FormationGeometry, SignedFormsTellBeyondTheEndAndWhoLeads) {
  const FormationGeometry beyond = formationGeometry({0, 0}, {100, 0}, {103, 0}, {91, 2.2});
  EXPECT_NEAR(beyond.d1, 3.0, 1e-12);
  EXPECT_NEAR(beyond.rt1_to_end, -3.0, 1e-12);
  EXPECT_NEAR(beyond.d2, 9.0, 1e-12);
  EXPECT_NEAR(beyond.rt2_to_end, 9.0, 1e-12);
  EXPECT_NEAR(beyond.lateral, -2.2, 1e-12);

  const FormationGeometry rt2_ahead = formationGeometry({0, 0}, {100, 0}, {50, 0}, {53, 2.2});
  EXPECT_NEAR(rt2_ahead.d, 3.0, 1e-12);
  EXPECT_NEAR(rt2_ahead.longitudinal, -3.0, 1e-12);
}

TEST(FormationGeometry, SignedDistanceToPassEnd) {
  EXPECT_NEAR(signedDistanceToPassEnd({100, 7.7}, {0, 7.7}, {20, 5.5}), 20.0, 1e-12);
  EXPECT_NEAR(signedDistanceToPassEnd({100, 7.7}, {0, 7.7}, {-1.5, 7.7}), -1.5, 1e-12);
}

TEST(FormationGeometry, RejectsDegeneratePassAndNonFiniteInput) {
  EXPECT_THROW(formationGeometry({1, 1}, {1, 1}, {0, 0}, {0, 0}), InvalidInput);
  EXPECT_THROW(formationGeometry({0, 0}, {1, 0}, {NAN, 0}, {0, 0}), InvalidInput);
  try {
    formationGeometry({0, 0}, {1, 0}, {0, 0}, {0, INFINITY});
    FAIL() << "no error";
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), "rt2.y = inf: must be a finite number");
  }
}
