#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "SafetyTestUtil.hpp"
#include "tractor_coop_core/safety/FclDistance.hpp"
#include "tractor_coop_core/safety/RectangleZone.hpp"

using namespace tractor_coop;
using safety_test::errorOf;
using safety_test::rt1;
using safety_test::rt2;

namespace {

struct PosePair {
  Pose2 a, b;
};

/// Places b at (lon, lat) in a's body frame with yaw a.yaw + dyaw.
Pose2 relativeTo(const Pose2& a, double lon, double lat, double dyaw) {
  const Eigen::Vector2d p = a.toMap({lon, lat});
  return {p.x(), p.y(), a.yaw + dyaw};
}

/// 100 000 pose pairs, fixed seed, four kinds of 25 000: general; same heading abreast at a random
/// lateral offset; opposite heading abreast; field poses (map-aligned yaw 0 or pi, swaths 2.2 m apart,
/// 0.1 m grid along the rows: the exact symmetries where GJK implementations struggle).
std::vector<PosePair> makePosePairs(std::vector<int>* kind) {
  std::mt19937_64 rng(20160401);
  std::uniform_real_distribution<double> pos(-20.0, 20.0), yaw(-M_PI, M_PI), lon(-10.0, 10.0), lat(1.5, 7.0);
  std::uniform_int_distribution<int> side(0, 1), grid(-150, 150), swath(-3, 3);
  std::vector<PosePair> out;
  for (int i = 0; i < 100000; ++i) {
    const int k = i % 4;
    Pose2 a{pos(rng), pos(rng), yaw(rng)};
    Pose2 b;
    const double sign = side(rng) ? 1.0 : -1.0;
    if (k == 0) {
      b = {pos(rng), pos(rng), yaw(rng)};
    } else if (k == 1) {
      b = relativeTo(a, lon(rng), sign * lat(rng), 0.0);
    } else if (k == 2) {
      b = relativeTo(a, lon(rng), sign * lat(rng), M_PI);
    } else {
      a = {0.1 * grid(rng), 2.2 * swath(rng), side(rng) ? 0.0 : M_PI};
      b = {0.1 * grid(rng), 2.2 * swath(rng), side(rng) ? 0.0 : M_PI};
    }
    out.push_back({a, b});
    kind->push_back(k);
  }
  return out;
}

}  // namespace

TEST(FclCrossCheck, AnalyticMatchesBruteForceAndFclIndepOn100kPosePairs) {
  std::vector<int> kind;
  const std::vector<PosePair> pairs = makePosePairs(&kind);
  const char* names[4] = {"general", "same heading abreast", "opposite heading abreast", "field grid"};
  int separated[4] = {0, 0, 0, 0}, fcl_collisions[4] = {0, 0, 0, 0}, fcl_outliers[4] = {0, 0, 0, 0};
  double max_err[4] = {0, 0, 0, 0};
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const Pose2& a = pairs[i].a;
    const Pose2& b = pairs[i].b;
    const int k = kind[i];
    const double d = rectangleZoneDistance(a, rt1(), b, rt2());
    // The analytic kernel against the paper's route (16 segment pairs plus a brute-force overlap test).
    const double ref = safety_test::bruteDistance(a, rt1(), b, rt2());
    ASSERT_NEAR(d, ref, 1e-9) << names[k] << " pair " << i;
    const double fcl = fclRectangleDistance(a, rt1(), b, rt2());
    if (fcl == 0.0) {
      // FCL says collision (it returned -1): the analytic distance must be 0 up to rounding at contact.
      ++fcl_collisions[k];
      EXPECT_LE(d, 1e-9) << names[k] << " pair " << i;
      continue;
    }
    ++separated[k];
    const double err = std::fabs(d - fcl);
    if (err > 1e-9) {
      // GJK did not converge. Counted, printed and bounded below; the analytic value matched the
      // independent reference above, so the error is FCL's.
      ++fcl_outliers[k];
      std::printf("FCL GST_INDEP outlier (%s): a = {%.17g, %.17g, %.17g} b = {%.17g, %.17g, %.17g} analytic %.12f fcl %.12f\n",
                  names[k], a.x, a.y, a.yaw, b.x, b.y, b.yaw, d, fcl);
    } else {
      max_err[k] = std::max(max_err[k], err);
    }
  }
  for (int k = 0; k < 4; ++k) {
    std::printf("%-25s: %5d separated, %5d FCL collisions, %d FCL outliers, max |analytic - fcl| otherwise %.2e m\n",
                names[k], separated[k], fcl_collisions[k], fcl_outliers[k], max_err[k]);
    EXPECT_GT(separated[k], 10000) << names[k];
    EXPECT_GT(fcl_collisions[k], 50) << names[k];  // the set really has contacts to handle
  }
  // Measured with FCL 0.7.0 (Debian 0.7.0-3): none in this set; GJK misses are rare (2 in 96 204
  // general separated pairs of another seed, see the next test). The bound on the general kind leaves
  // room for another std library's random streams; the structured kinds are expected to be exact.
  EXPECT_LE(fcl_outliers[0], 10);
  EXPECT_EQ(fcl_outliers[1], 0);
  EXPECT_EQ(fcl_outliers[2], 0);
  EXPECT_EQ(fcl_outliers[3], 0);
}

TEST(FclCrossCheck, IndepSolverAlsoMissesOnRarePoses) {
  // Found by a 100 000-pair general scan (seed 42): GST_INDEP is not exact either, so the cross-check
  // bounds its misses instead of trusting it. Both analytic values match the brute-force reference.
  const Pose2 overlap_a{10.437543814891166, 15.692579033023941, 0.68748760706719036};
  const Pose2 overlap_b{11.955456227168444, 19.404660353196675, -3.0669078163470633};
  EXPECT_TRUE(safety_test::bruteIntersect(overlap_a, rt1(), overlap_b, rt2()));
  EXPECT_EQ(rectangleZoneDistance(overlap_a, rt1(), overlap_b, rt2()), 0.0);
  const double missed = fclRectangleDistance(overlap_a, rt1(), overlap_b, rt2());
  std::printf("GST_INDEP on an overlapping pair: %.6f m (a missed collision)\n", missed);
  EXPECT_GT(missed, 0.01);  // measured 0.054088 m

  const Pose2 near_a{14.427621825045694, 7.6744636490107565, 3.0402161882391754};
  const Pose2 near_b{13.278973286439669, 11.765473688097403, -0.68057522121445668};
  const double d = rectangleZoneDistance(near_a, rt1(), near_b, rt2());
  EXPECT_NEAR(d, safety_test::bruteDistance(near_a, rt1(), near_b, rt2()), 1e-12);
  EXPECT_NEAR(d, 0.035056002462, 1e-11);
  const double over = fclRectangleDistance(near_a, rt1(), near_b, rt2());
  std::printf("GST_INDEP on a 0.035 m gap: %.6f m\n", over);
  EXPECT_GT(over - d, 0.1);  // measured 0.242763 m
}

TEST(FclCrossCheck, DefaultLibccdSolverIsWrongOnSymmetricAbreastAndCrossingPoses) {
  // Why fclRectangleDistance uses GST_INDEP. RT2 on the path 8 m over, working the other way, zone
  // centres abreast (base_links 0.6 m apart): gap 8.0 - 2.3 = 5.7 m. libccd (FCL's default) returned
  // 8.061 m with FCL 0.7.0 here: it overstates the clearance by 2.36 m. If FCL fixes this, this test
  // fails and the choice of solver can be revisited.
  const Pose2 a{0, 0, 0}, b{0.6, 8.0, M_PI};
  EXPECT_NEAR(rectangleZoneDistance(a, rt1(), b, rt2()), 5.7, 1e-12);
  EXPECT_NEAR(fclRectangleDistance(a, rt1(), b, rt2()), 5.7, 1e-9);
  const double ccd = fclRectangleDistance(a, rt1(), b, rt2(), FclSolver::Libccd);
  std::printf("libccd abreast, opposite headings: %.6f m (true 5.7, error %.3f m)\n", ccd, ccd - 5.7);
  EXPECT_GT(std::fabs(ccd - 5.7), 1.0);

  // Symmetric crossing at 90 deg, zone centred on base_link: 10 - 2.85 - 1.15 = 6.0 m (libccd: 7.211).
  const TractorFootprint centred{2.3, 2.85, 2.85};
  const Pose2 c{10, 0, M_PI / 2};
  EXPECT_NEAR(rectangleZoneDistance(a, centred, c, centred), 6.0, 1e-12);
  EXPECT_NEAR(fclRectangleDistance(a, centred, c, centred), 6.0, 1e-9);
  const double ccd90 = fclRectangleDistance(a, centred, c, centred, FclSolver::Libccd);
  std::printf("libccd crossing at 90 deg: %.6f m (true 6.0, error %.3f m)\n", ccd90, ccd90 - 6.0);
  EXPECT_GT(std::fabs(ccd90 - 6.0), 1.0);

  // Same heading side by side (DESIGN.md's case). With RT1/RT2 libccd was exact on every same-heading
  // pose tried; with 4 m x 2 m zones centred on base_link, 5.8 m apart and 1.2 m staggered, the
  // gap is 5.8 - 2.0 = 3.8 m and libccd returned 6.4405 m.
  const TractorFootprint box{2.0, 2.0, 2.0};
  const Pose2 s{1.2, -5.8, 0.0};
  EXPECT_NEAR(rectangleZoneDistance(a, box, s, box), 3.8, 1e-12);
  EXPECT_NEAR(fclRectangleDistance(a, box, s, box), 3.8, 1e-9);
  const double ccd_sbs = fclRectangleDistance(a, box, s, box, FclSolver::Libccd);
  std::printf("libccd side by side, same heading: %.6f m (true 3.8, error %.3f m)\n", ccd_sbs, ccd_sbs - 3.8);
  EXPECT_GT(std::fabs(ccd_sbs - 3.8), 1.0);
}

TEST(FclCrossCheck, LibccdFailsOnTheFieldGridWhereIndepDoesNot) {
  // RT1 at the origin heading +x, RT2 heading back (-x) anywhere on a 0.1 m x 0.2 m grid.
  int separated = 0, ccd_bad = 0, indep_bad = 0;
  double ccd_max = 0.0;
  for (int ix = -150; ix <= 150; ix += 3) {
    for (int iy = -100; iy <= 100; iy += 2) {
      const Pose2 a{0, 0, 0}, b{0.1 * ix, 0.1 * iy, M_PI};
      const double d = rectangleZoneDistance(a, rt1(), b, rt2());
      if (d <= 0.0) continue;
      ++separated;
      const double ccd = fclRectangleDistance(a, rt1(), b, rt2(), FclSolver::Libccd);
      const double indep = fclRectangleDistance(a, rt1(), b, rt2(), FclSolver::Indep);
      ccd_bad += std::fabs(ccd - d) > 1e-9;
      indep_bad += std::fabs(indep - d) > 1e-9;
      ccd_max = std::max(ccd_max, std::fabs(ccd - d));
    }
  }
  std::printf("field grid, opposite headings: %d separated poses, libccd wrong on %d (max error %.3f m), indep on %d\n",
              separated, ccd_bad, ccd_max, indep_bad);
  EXPECT_GT(separated, 9000);
  EXPECT_GT(ccd_bad, 0);
  EXPECT_EQ(indep_bad, 0);
}

TEST(FclCrossCheck, ContactIsZeroAndBadInputsThrow) {
  EXPECT_EQ(fclRectangleDistance({0, 2.2, 0}, rt1(), {0, 0, 0}, rt2()), 0.0);  // overlap (FCL: -1)
  EXPECT_EQ(fclRectangleDistance({0, 2.3, 0}, rt1(), {0, 0, 0}, rt2()), 0.0);  // touching (FCL: -1)
  EXPECT_EQ(fclRectangleDistance({0, 0, 0}, rt1(), {0, 0, 0.3}, rt2()), 0.0);  // same place
  EXPECT_NEAR(fclRectangleDistance({0, 2.4, 0}, rt1(), {0, 0, 0}, rt2()), 0.1, 1e-9);
  EXPECT_EQ(errorOf([] { fclRectangleDistance({0, 0, 0}, rt1(), {NAN, 0, 0}, rt2()); }),
            "pose_b.x = nan: must be a finite number");
  EXPECT_EQ(errorOf([] { fclRectangleDistance({0, 0, 0}, TractorFootprint{2.3, -1, 2}, {0, 0, 0}, rt2()); }),
            "footprint_a.l_front = -1: must be >= 0");
}
