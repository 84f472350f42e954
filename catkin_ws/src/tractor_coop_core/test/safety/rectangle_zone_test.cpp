#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "SafetyTestUtil.hpp"
#include "tractor_coop_core/safety/RectangleZone.hpp"

using namespace tractor_coop;
using safety_test::errorOf;
using safety_test::rt1;
using safety_test::rt2;

namespace {
// RT1 at the origin heading +x covers x in [-2.7, 3.0], y in [-1.15, 1.15].
double dist(const Pose2& a, const TractorFootprint& fa, const Pose2& b, const TractorFootprint& fb) {
  const double d = rectangleZoneDistance(a, fa, b, fb);
  // The corner-based entry point must give the same number.
  EXPECT_NEAR(d, rectangleDistance(RectangleZone::fromPose(a, fa), RectangleZone::fromPose(b, fb)), 1e-12);
  return d;
}
bool intersect(const Pose2& a, const TractorFootprint& fa, const Pose2& b, const TractorFootprint& fb) {
  return rectanglesIntersect(RectangleZone::fromPose(a, fa), RectangleZone::fromPose(b, fb));
}
double depth(const Pose2& a, const TractorFootprint& fa, const Pose2& b, const TractorFootprint& fb) {
  return rectanglePenetrationDepth(RectangleZone::fromPose(a, fa), RectangleZone::fromPose(b, fb));
}
}  // namespace

TEST(RectangleZone, FromPoseCornersAreCounterClockwiseInThePapersOrder) {
  const RectangleZone z = RectangleZone::fromPose({0, 0, 0}, rt1());
  EXPECT_TRUE(z.corners[0].isApprox(Eigen::Vector2d(3.0, -1.15)));   // P1 front-right
  EXPECT_TRUE(z.corners[1].isApprox(Eigen::Vector2d(3.0, 1.15)));    // P2 front-left
  EXPECT_TRUE(z.corners[2].isApprox(Eigen::Vector2d(-2.7, 1.15)));   // P3 rear-left
  EXPECT_TRUE(z.corners[3].isApprox(Eigen::Vector2d(-2.7, -1.15)));  // P4 rear-right
  // Heading +y (yaw 90 deg, paper theta 0): the front is at +y and the right side at +x, as in Eq. 3.
  const RectangleZone n = RectangleZone::fromPose({10, 20, M_PI / 2}, rt1());
  EXPECT_NEAR((n.corners[0] - Eigen::Vector2d(10 + 1.15, 20 + 3.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((n.corners[2] - Eigen::Vector2d(10 - 1.15, 20 - 2.7)).norm(), 0.0, 1e-12);
}

TEST(RectangleZone, MatchesPaperEq4WithThetaEqualToHalfPiMinusYaw) {
  // Paper Eq. 3-4 about the reference point: x right, y forward, rotated clockwise by theta.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  const TractorFootprint fp = rt2();
  const double px[4] = {0.5 * fp.l_width, -0.5 * fp.l_width, -0.5 * fp.l_width, 0.5 * fp.l_width};
  const double py[4] = {fp.l_front, fp.l_front, -fp.l_rear, -fp.l_rear};
  for (int k = 0; k < 100; ++k) {
    const Pose2 pose{5.0, -7.0, u(rng)};
    const double theta = M_PI / 2 - pose.yaw;
    const RectangleZone z = RectangleZone::fromPose(pose, fp);
    for (int j = 0; j < 4; ++j) {
      const double x = px[j] * std::cos(theta) + py[j] * std::sin(theta);
      const double y = py[j] * std::cos(theta) - px[j] * std::sin(theta);
      EXPECT_NEAR((z.corners[j] - Eigen::Vector2d(pose.x + x, pose.y + y)).norm(), 0.0, 1e-12) << "corner " << j;
    }
  }
}

TEST(RectangleZone, SideBySideOnSwathsIsLateralOffsetMinusWidth) {
  // Same heading, RT1 on the path 4.4 m to the left (one path skipped): gap 4.4 - 2.3 = 2.1 m,
  // whatever the longitudinal offset while the zones are abreast.
  for (double lon : {0.0, 0.5, -2.0, 2.5}) {
    EXPECT_NEAR(dist({lon, 4.4, 0}, rt1(), {0, 0, 0}, rt2()), 2.1, 1e-12) << lon;
    EXPECT_NEAR(dist({0, 0, 0}, rt1(), {lon, -4.4, 0}, rt2()), 2.1, 1e-12) << lon;
  }
  // Three paths over (6.6 m): 4.3 m. Rotated frame, same answer.
  EXPECT_NEAR(dist({0, 0, 0.7}, rt1(), {-6.6 * std::sin(0.7), 6.6 * std::cos(0.7), 0.7}, rt2()), 4.3, 1e-12);
  // Opposite heading on the neighbouring path (RT2 working back): still 2.1.
  EXPECT_NEAR(dist({0, 0, 0}, rt1(), {0.6, 4.4, M_PI}, rt2()), 2.1, 1e-12);
  // Adjacent 2.2 m swaths with the 2.3 m implements abreast: they overlap by 0.1 m.
  EXPECT_EQ(dist({0, 2.2, 0}, rt1(), {0, 0, 0}, rt2()), 0.0);
  EXPECT_TRUE(intersect({0, 2.2, 0}, rt1(), {0, 0, 0}, rt2()));
  EXPECT_NEAR(depth({0, 2.2, 0}, rt1(), {0, 0, 0}, rt2()), 0.1, 1e-12);
}

TEST(RectangleZone, NoseToTailAt12m) {
  // RT1 leads 12 m ahead on the same line: RT1's rear at 12 - 2.7 = 9.3, RT2's front at 3.3: 6.0 m.
  EXPECT_NEAR(dist({12, 0, 0}, rt1(), {0, 0, 0}, rt2()), 6.0, 1e-12);
  // Formation on adjacent 2.2 m swaths (lateral overlap of the strips): still 6.0 m longitudinally.
  EXPECT_NEAR(dist({12, 2.2, 0}, rt1(), {0, 0, 0}, rt2()), 6.0, 1e-12);
  // Skipping a path (4.4 m): corner to corner, sqrt(6.0^2 + 2.1^2).
  EXPECT_NEAR(dist({12, 4.4, 0}, rt1(), {0, 0, 0}, rt2()), std::sqrt(36.0 + 2.1 * 2.1), 1e-12);
  // Head on: RT2 at x = 15 facing back spans [11.7, 17.4]; RT1's front at 3.0: 8.7 m.
  EXPECT_NEAR(dist({0, 0, 0}, rt1(), {15, 0, M_PI}, rt2()), 8.7, 1e-12);
}

TEST(RectangleZone, CrossingAt90Degrees) {
  // RT2 heading +y at x = 10 spans x in [8.85, 11.15], y in [-2.4, 3.3]; RT1's front at 3.0.
  EXPECT_NEAR(dist({0, 0, 0}, rt1(), {10, 0, M_PI / 2}, rt2()), 5.85, 1e-12);
  // Shifted up by 5: corner (3.0, 1.15) to corner (8.85, 2.6).
  EXPECT_NEAR(dist({0, 0, 0}, rt1(), {10, 5, M_PI / 2}, rt2()), std::hypot(5.85, 1.45), 1e-12);
  // A plus sign: the zones cross with no corner of either inside the other.
  const Pose2 a{0.15, 0, 0}, b{0, 0, M_PI / 2};
  for (const auto& c : RectangleZone::fromPose(a, rt1()).corners) EXPECT_FALSE(RectangleZone::fromPose(b, rt2()).contains(c));
  for (const auto& c : RectangleZone::fromPose(b, rt2()).corners) EXPECT_FALSE(RectangleZone::fromPose(a, rt1()).contains(c));
  EXPECT_TRUE(intersect(a, rt1(), b, rt2()));
  EXPECT_EQ(dist(a, rt1(), b, rt2()), 0.0);
  // Cheapest escape: push RT2 (y in [-2.4, 3.3]) up by 1.15 + 2.4 = 3.55 past RT1's side.
  EXPECT_NEAR(depth(a, rt1(), b, rt2()), 3.55, 1e-12);
}

TEST(RectangleZone, CornerOfOneFacingTheSideOfTheOther) {
  // RT2 turned 45 deg with its rear-right corner 1.0 m above the middle of RT1's left side. The
  // closest pair is that corner and a point inside RT1's edge, so the paper's one-sided Eq. 12
  // (RT1's corners to RT2's edges only) would miss it; we consider both directions.
  const double yaw = M_PI / 4;
  const Eigen::Vector2d target(0.2, 1.15 + 1.0);
  const Eigen::Vector2d rr(-2.4, -1.15);  // RT2 rear-right in its body frame
  const Pose2 b{target.x() - (std::cos(yaw) * rr.x() - std::sin(yaw) * rr.y()),
                target.y() - (std::sin(yaw) * rr.x() + std::cos(yaw) * rr.y()), yaw};
  EXPECT_NEAR((RectangleZone::fromPose(b, rt2()).corners[3] - target).norm(), 0.0, 1e-12);
  EXPECT_NEAR(dist({0, 0, 0}, rt1(), b, rt2()), 1.0, 1e-12);
  double one_sided = std::numeric_limits<double>::infinity();
  const RectangleZone za = RectangleZone::fromPose({0, 0, 0}, rt1()), zb = RectangleZone::fromPose(b, rt2());
  for (const auto& p : za.corners) {
    for (int j = 0; j < 4; ++j) one_sided = std::min(one_sided, segmentDistance(p, p, zb.corners[j], zb.corners[(j + 1) % 4]));
  }
  EXPECT_GT(one_sided, 1.5);
}

TEST(RectangleZone, TouchingCountsAsIntersectingWithZeroDepth) {
  // Abreast at exactly one implement width (exactly representable arithmetic at yaw 0).
  EXPECT_TRUE(intersect({0, 2.3, 0}, rt1(), {0, 0, 0}, rt2()));
  EXPECT_EQ(dist({0, 2.3, 0}, rt1(), {0, 0, 0}, rt2()), 0.0);
  EXPECT_EQ(depth({0, 2.3, 0}, rt1(), {0, 0, 0}, rt2()), 0.0);
  // Corner to corner with dyadic sizes: (1, 1) meets (1, 1).
  const TractorFootprint sq{2.0, 1.0, 1.0};
  EXPECT_TRUE(intersect({0, 0, 0}, sq, {2, 2, 0}, sq));
  EXPECT_EQ(dist({0, 0, 0}, sq, {2, 2, 0}, sq), 0.0);
  EXPECT_FALSE(intersect({0, 0, 0}, sq, {2, 2.0000001, 0}, sq));
  EXPECT_NEAR(dist({0, 0, 0}, sq, {2, 2.0000001, 0}, sq), 1e-7, 1e-15);
  // Rotated touching is touching up to rounding.
  EXPECT_NEAR(dist({0, 0, 0.9}, rt1(), {-2.3 * std::sin(0.9), 2.3 * std::cos(0.9), 0.9}, rt2()), 0.0, 1e-12);
}

TEST(RectangleZone, OneInsideTheOther) {
  const TractorFootprint big{10.0, 10.0, 10.0};  // x in [-10, 10], y in [-5, 5]
  const Pose2 a{0, 0, 0}, b{0, 0, 0};
  const RectangleZone outer = RectangleZone::fromPose(a, big), inner = RectangleZone::fromPose(b, rt1());
  for (const auto& c : inner.corners) EXPECT_TRUE(outer.contains(c));
  EXPECT_TRUE(rectanglesIntersect(outer, inner));
  EXPECT_TRUE(rectanglesIntersect(inner, outer));
  EXPECT_EQ(rectangleDistance(outer, inner), 0.0);
  // Escape sideways: 5 + 1.15 = 6.15 (forward would be 10 + 2.7 = 12.7).
  EXPECT_NEAR(rectanglePenetrationDepth(outer, inner), 6.15, 1e-12);
  EXPECT_NEAR(rectanglePenetrationDepth(inner, outer), 6.15, 1e-12);
}

TEST(RectangleZone, ContainsIsClosedAndAgreesWithBodyFrameCheck) {
  const Pose2 pose{3, -4, 2.0};
  const RectangleZone z = RectangleZone::fromPose(pose, rt2());
  for (const auto& c : z.corners) EXPECT_TRUE(z.contains(c));
  EXPECT_TRUE(z.contains(pose.position()));
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-6.0, 6.0);
  int inside = 0;
  for (int k = 0; k < 20000; ++k) {
    const Eigen::Vector2d p(pose.x + u(rng), pose.y + u(rng));
    const bool expected = safety_test::insideBody(pose, rt2(), p);
    EXPECT_EQ(z.contains(p), expected) << p.transpose();
    inside += expected;
  }
  EXPECT_GT(inside, 1000);  // ~13.1 of 144 m^2: the sample exercises both outcomes
  EXPECT_EQ(errorOf([&] { z.contains({NAN, 0}); }), "point = (nan, 0): must be finite");
}

TEST(RectangleZone, SegmentDistanceHandCases) {
  using V = Eigen::Vector2d;
  EXPECT_EQ(segmentDistance(V(0, 0), V(2, 2), V(0, 2), V(2, 0)), 0.0);                // crossing
  EXPECT_EQ(segmentDistance(V(0, 0), V(2, 0), V(1, 0), V(1, 5)), 0.0);                // T touch
  EXPECT_NEAR(segmentDistance(V(0, 0), V(4, 0), V(1, 3), V(3, 3)), 3.0, 1e-15);       // parallel, overlapping span
  EXPECT_NEAR(segmentDistance(V(0, 0), V(4, 0), V(6, 3), V(9, 3)), std::hypot(2, 3), 1e-15);  // parallel, apart
  EXPECT_EQ(segmentDistance(V(0, 0), V(4, 0), V(2, 0), V(7, 0)), 0.0);                // collinear overlap
  EXPECT_NEAR(segmentDistance(V(0, 0), V(4, 0), V(5, 0), V(7, 0)), 1.0, 1e-15);       // collinear apart
  EXPECT_NEAR(segmentDistance(V(1, 1), V(1, 1), V(0, 0), V(4, 0)), 1.0, 1e-15);       // zero-length
  EXPECT_NEAR(segmentDistance(V(0, 0), V(1, 1), V(3, 0), V(4, -1)), std::sqrt(5.0), 1e-15);
}

TEST(RectangleZone, SegmentDistanceAgreesWithDenseSampling) {
  // Reference: minimum over 4001 points of p0-p1 of the exact point-to-segment distance; the true
  // minimum is never above any sample and at most |p1-p0| / 8000 below the best one.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (int k = 0; k < 2000; ++k) {
    Eigen::Vector2d p0(u(rng), u(rng)), p1(u(rng), u(rng)), q0(u(rng), u(rng)), q1(u(rng), u(rng));
    if (k % 4 == 0) q1 = q0 + (p1 - p0) * 0.7;  // parallel pairs
    const double d = segmentDistance(p0, p1, q0, q1);
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= 4000; ++i) {
      const Eigen::Vector2d m = p0 + (p1 - p0) * (i / 4000.0);
      best = std::min(best, segmentDistance(m, m, q0, q1));
    }
    EXPECT_LE(d, best + 1e-12);
    EXPECT_GE(d, best - (p1 - p0).norm() / 8000.0 - 1e-12);
  }
}

TEST(RectangleZone, IntersectionAgreesWithBruteForce) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> pos(-7.0, 7.0), yaw(-M_PI, M_PI);
  int hits = 0;
  for (int k = 0; k < 20000; ++k) {
    const Pose2 a{pos(rng), pos(rng), yaw(rng)}, b{pos(rng), pos(rng), yaw(rng)};
    const bool expected = safety_test::bruteIntersect(a, rt1(), b, rt2());
    ASSERT_EQ(intersect(a, rt1(), b, rt2()), expected) << k;
    EXPECT_EQ(rectangleZoneDistance(a, rt1(), b, rt2()) == 0.0, expected) << k;
    hits += expected;
  }
  EXPECT_GT(hits, 2000);
  EXPECT_LT(hits, 18000);
}

TEST(RectangleZone, PenetrationDepthIsTheShortestSeparatingTranslation) {
  // Moving B by any vector shorter than the depth leaves the zones overlapping; moving it by just
  // over the depth along the best face normal separates them.
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> pos(-3.0, 3.0), yaw(-M_PI, M_PI);
  int checked = 0;
  for (int k = 0; k < 500; ++k) {
    const Pose2 a{pos(rng), pos(rng), yaw(rng)}, b{pos(rng), pos(rng), yaw(rng)};
    const double d = depth(a, rt1(), b, rt2());
    if (d < 1e-3) continue;
    ++checked;
    bool separated_by_some_normal = false;
    for (int i = 0; i < 64; ++i) {
      const double phi = 2 * M_PI * i / 64.0;
      const Pose2 near_b{b.x + 0.999 * d * std::cos(phi), b.y + 0.999 * d * std::sin(phi), b.yaw};
      EXPECT_TRUE(intersect(a, rt1(), near_b, rt2())) << k << " dir " << i;
    }
    for (double n : {a.yaw, a.yaw + M_PI / 2, a.yaw + M_PI, a.yaw - M_PI / 2, b.yaw, b.yaw + M_PI / 2, b.yaw + M_PI,
                     b.yaw - M_PI / 2}) {
      const Pose2 moved{b.x + (d + 1e-9) * std::cos(n), b.y + (d + 1e-9) * std::sin(n), b.yaw};
      separated_by_some_normal |= !intersect(a, rt1(), moved, rt2());
    }
    EXPECT_TRUE(separated_by_some_normal) << k;
  }
  EXPECT_GT(checked, 200);
}

TEST(RectangleZone, RejectsBadInputs) {
  EXPECT_EQ(errorOf([] { rectangleZoneDistance({0, 0, NAN}, rt1(), {0, 0, 0}, rt2()); }),
            "pose_a.yaw = nan: must be a finite number");
  EXPECT_EQ(errorOf([] { rectangleZoneDistance({0, 0, 0}, rt1(), {0, 0, 0}, TractorFootprint{-1, 3, 2}); }),
            "footprint_b.l_width = -1: must be > 0");
  EXPECT_EQ(errorOf([] { RectangleZone::fromPose({INFINITY, 0, 0}, rt1()); }), "pose.x = inf: must be a finite number");
  EXPECT_EQ(errorOf([] { RectangleZone::fromPose({0, 0, 0}, TractorFootprint{2.3, 3, -2.7}); }),
            "footprint.l_rear = -2.7: must be >= 0");
  const RectangleZone good = RectangleZone::fromPose({0, 0, 0}, TractorFootprint{2, 1, 1});
  RectangleZone nan_corner = good;
  nan_corner.corners[2].x() = NAN;
  EXPECT_EQ(errorOf([&] { rectangleDistance(good, nan_corner); }), "zone_b.corners[2] = (nan, 1): must be finite");
  RectangleZone skewed = good;
  skewed.corners[1].x() += 0.5;
  EXPECT_EQ(errorOf([&] { rectanglesIntersect(skewed, good); }),
            "zone_a.corners = [(1, -1), (1.5, 1), (-1, 1), (-1, -1)]: must be a rectangle");
  RectangleZone clockwise = good;
  std::swap(clockwise.corners[1], clockwise.corners[3]);
  EXPECT_EQ(errorOf([&] { rectanglePenetrationDepth(good, clockwise); }),
            "zone_b.corners = [(1, -1), (-1, -1), (-1, 1), (1, 1)]: must be counter-clockwise");
  RectangleZone flat{{Eigen::Vector2d(0, 0), Eigen::Vector2d(0, 0), Eigen::Vector2d(-1, 0), Eigen::Vector2d(-1, 0)}};
  EXPECT_EQ(errorOf([&] { rectangleDistance(flat, good); }),
            "zone_a.corners = [(0, 0), (0, 0), (-1, 0), (-1, 0)]: must span a non-zero area");
}
