#include <gtest/gtest.h>

#include <cmath>

#include "HandRoutes.hpp"
#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/control/PathTracker.hpp"

using namespace tractor_coop;
using tractor_coop::test::SegmentBuilder;

namespace {
Segment reverseStraight(double length) {
  Segment seg;
  SegmentBuilder b(&seg, {0.0, 0.0, 0.0}, 0.1, 0.5);
  b.leg(length, 0.0, Direction::Reverse, 3);  // body faces +x, travels to -x
  return seg;
}
}  // namespace

TEST(PathTracker, LateralErrorIsPositiveLeftOfThePathAndProgressIsArcLength) {
  const Segment pass = test::straightPass({0.0, 0.0, 0.0}, 20.0, 0, 0.8);
  PathTracker tracker{TrackerParams{}};
  tracker.setPath(pass);
  const PathProjection& p = tracker.project({7.25, 0.3, 0.05});
  EXPECT_NEAR(p.lateral_error, 0.3, 1e-12);
  EXPECT_NEAR(p.s, 7.25, 1e-9);
  EXPECT_NEAR(p.remaining, 12.75, 1e-9);
  EXPECT_NEAR(p.heading_error, 0.05, 1e-12);
  EXPECT_EQ(p.turn_state, kWorking);
  EXPECT_NEAR(tracker.project({9.0, -0.2, 0.0}).lateral_error, -0.2, 1e-12);
  // Past the end the last piece is extended: remaining goes negative.
  EXPECT_NEAR(tracker.project({21.0, 0.0, 0.0}).remaining, -1.0, 1e-9);
}

TEST(PathTracker, KeptIndexAdvancesMonotonicallyAndSeekFindsAJump) {
  const Segment pass = test::straightPass({0.0, 0.0, 0.0}, 50.0, 0, 0.8);
  PathTracker tracker{TrackerParams{}};
  tracker.setPath(pass);
  std::size_t prev = 0;
  for (double x = 0.0; x < 50.0; x += 0.37) {
    const PathProjection& p = tracker.project({x, 0.1, 0.0});
    EXPECT_GE(p.index, prev);
    EXPECT_NEAR(p.s, x, 1e-9);
    prev = p.index;
  }
  tracker.setPath(pass);
  tracker.seekNearest({31.04, 0.5, 0.0});
  EXPECT_EQ(tracker.project({31.04, 0.5, 0.0}).index, 310u);
}

TEST(PathTracker, ReverseLegKeepsBodyFrameSignsAndSteersTowardsThePath) {
  const Segment seg = reverseStraight(10.0);
  PathTracker tracker{TrackerParams{}};
  tracker.setPath(seg);
  // Body faces +x: left is +y also when reversing.
  const PathProjection& p = tracker.project({-4.0, 0.2, 0.0});
  EXPECT_NEAR(p.lateral_error, 0.2, 1e-12);
  EXPECT_NEAR(p.s, 4.0, 1e-9);
  EXPECT_EQ(p.direction, Direction::Reverse);
  // Left of the path, heading aligned, reversing: the rear must swing right, i.e. the body yaw must
  // grow (counter-clockwise), which with negative speed needs a negative (right) curvature.
  EXPECT_LT(tracker.steer(-1.0), 0.0);
  // Forward on the same geometry the command is also to the right.
  EXPECT_LT(tracker.steer(1.0), 0.0);
  // Heading error alone: body yawed left while reversing drifts the base to the right (towards -y);
  // the law counters with a left (positive) curvature.
  tracker.project({-4.0, 0.0, 0.1});
  EXPECT_GT(tracker.steer(-1.0), 0.0);
  tracker.project({-4.0, 0.0, 0.1});
  EXPECT_LT(tracker.steer(1.0), 0.0);
}

TEST(PathTracker, FeedForwardGivesThePathCurvatureOnAnArcAndPreviewLooksAhead) {
  Segment seg;
  SegmentBuilder b(&seg, {0.0, 0.0, 0.0}, 0.1, 0.8);
  b.leg(5.0, 0.0, Direction::Forward, 1);
  b.leg(6.0, 0.25, Direction::Forward, 2);
  TrackerParams params;
  params.curvature_preview_time = 0.5;
  PathTracker tracker(params);
  tracker.setPath(seg);
  // On the arc, exactly on the path: the command equals the arc curvature.
  const TrajectoryPoint& q = seg.points[80];
  tracker.project({q.x, q.y, q.yaw}, 0.8);
  EXPECT_NEAR(tracker.steer(1.0), 0.25, 1e-3);
  // 0.3 m before the arc at 0.8 m/s the preview (0.4 m) already reads the arc's curvature.
  tracker.project({4.7, 0.0, 0.0}, 0.8);
  EXPECT_NEAR(tracker.last().curvature_ref, 0.25, 1e-12);
  tracker.setPath(seg);
  tracker.project({4.5, 0.0, 0.0}, 0.0);
  EXPECT_NEAR(tracker.last().curvature_ref, 0.0, 1e-12);
}

TEST(PathTracker, LargeErrorsAskForAtMostTheApproachAngle) {
  const Segment pass = test::straightPass({0.0, 0.0, 0.0}, 50.0, 0, 0.8);
  TrackerParams params;
  params.max_approach_angle = 0.6;
  PathTracker tracker(params);
  tracker.setPath(pass);
  // 5 m to the right, already heading in at the approach angle: no further turn-in is asked for.
  tracker.project({10.0, -5.0, 0.6});
  EXPECT_NEAR(tracker.steer(1.0), 0.0, 1e-12);
}

TEST(PathTracker, RejectsBadStretches) {
  const Segment pass = test::straightPass({0.0, 0.0, 0.0}, 5.0, 0, 0.8);
  PathTracker tracker{TrackerParams{}};
  EXPECT_THROW(tracker.project({0.0, 0.0, 0.0}), InvalidInput);
  EXPECT_THROW(tracker.setPath(pass, 3, 2), InvalidInput);
  EXPECT_THROW(tracker.setPath(pass, 0, pass.points.size()), InvalidInput);
  TrackerParams bad;
  bad.damping = 0.0;
  EXPECT_THROW(PathTracker{bad}, InvalidInput);
}
