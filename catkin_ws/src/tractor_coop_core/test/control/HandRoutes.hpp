#pragma once

// Routes built by hand for the control tests (independent of the planning code): straight passes
// and the paper's 9-state reversing U-turn between adjacent passes (Fig. 4).

#include <cmath>
#include <vector>

#include "tractor_coop_core/common/Pose2.hpp"
#include "tractor_coop_core/planning/Trajectory.hpp"

namespace tractor_coop::test {

/// Appends points to a segment, one leg at a time, keeping s continuous. A leg that reverses the
/// direction starts with a duplicate of the cusp point (same x, y, yaw and s).
class SegmentBuilder {
 public:
  SegmentBuilder(Segment* seg, const Pose2& start, double spacing, double speed)
      : seg_(seg), pose_(start), spacing_(spacing), speed_(speed) {}

  /// Drives `length` metres (> 0) along an arc of `curvature` (0 = straight) in `dir`.
  void leg(double length, double curvature, Direction dir, TurnState tf) {
    const bool first = seg_->points.empty();
    const bool cusp = !first && seg_->points.back().direction != dir;
    if (first || cusp) push(tf, dir, curvature);
    else {
      // Continuing in the same direction: the previous leg's end point starts this leg.
    }
    const int n = std::max(1, static_cast<int>(std::ceil(length / spacing_ - 1e-9)));
    const double step = length / n;
    const double sgn = directionSign(dir);
    for (int i = 0; i < n; ++i) {
      const double ds = sgn * step;  // signed along body x
      const double dyaw = curvature * ds;
      const double half = 0.5 * dyaw;
      const double chord = std::abs(half) < 1e-12 ? ds : ds * std::sin(half) / half;
      pose_.x += chord * std::cos(pose_.yaw + half);
      pose_.y += chord * std::sin(pose_.yaw + half);
      pose_.yaw = wrapAngle(pose_.yaw + dyaw);
      s_ += step;
      push(tf, dir, curvature);
    }
  }
  /// A single point at the current pose (e.g. T_F 9 "turn complete at G").
  void mark(TurnState tf) { push(tf, seg_->points.back().direction, 0.0); }
  Pose2 pose() const { return pose_; }

 private:
  void push(TurnState tf, Direction dir, double curvature) {
    TrajectoryPoint p;
    p.x = pose_.x;
    p.y = pose_.y;
    p.yaw = pose_.yaw;
    p.curvature = curvature;
    p.s = s_;
    p.turn_state = tf;
    p.direction = dir;
    p.speed = speed_;
    seg_->points.push_back(p);
  }
  Segment* seg_;
  Pose2 pose_;
  double spacing_;
  double speed_;
  double s_ = 0.0;
};

inline Segment straightPass(const Pose2& start, double length, int swath, double speed, double spacing = 0.1) {
  Segment seg;
  seg.kind = Segment::Kind::Pass;
  seg.swath = swath;
  SegmentBuilder b(&seg, start, spacing, speed);
  b.leg(length, 0.0, Direction::Forward, kWorking);
  return seg;
}

/// An empty turn segment from `swath` to the next one.
inline Segment turnSegment(int swath) {
  Segment seg;
  seg.kind = Segment::Kind::Turn;
  seg.swath = swath;
  seg.next_swath = swath + 1;
  return seg;
}

/// The paper's reversing U-turn to the adjacent pass on the left (w < 2r): 1 A->B straight, 2
/// quarter arc to C, 3 reverse C->D (2r - w), 5 quarter arc onto the next pass, 6 forward to F, 7
/// back to E, 8 forward E->G (the next pass start, level with A), 9 done at G.
inline Segment reversingUTurn(const Pose2& a, double w, double r, int swath, double speed, double spacing = 0.1) {
  Segment seg = turnSegment(swath);
  const double b_len = 1.0, f_len = 4.0, e_len = 6.0;
  SegmentBuilder b(&seg, a, spacing, speed);
  b.leg(b_len, 0.0, Direction::Forward, 1);
  b.leg(0.5 * M_PI * r, 1.0 / r, Direction::Forward, 2);
  b.leg(2.0 * r - w, 0.0, Direction::Reverse, 3);
  b.leg(0.5 * M_PI * r, 1.0 / r, Direction::Forward, 5);
  b.leg(f_len, 0.0, Direction::Forward, 6);
  b.leg(e_len, 0.0, Direction::Reverse, 7);
  b.leg(e_len - f_len + b_len, 0.0, Direction::Forward, 8);
  b.mark(9);
  return seg;
}

/// Forward-only U-turn for w >= 2r (skip-path case): 1, 2, 4 (forward C->D, w - 2r), 5, 8, 9.
inline Segment forwardUTurn(const Pose2& a, double w, double r, int swath, double speed, double spacing = 0.1) {
  Segment seg = turnSegment(swath);
  SegmentBuilder b(&seg, a, spacing, speed);
  b.leg(1.0, 0.0, Direction::Forward, 1);
  b.leg(0.5 * M_PI * r, 1.0 / r, Direction::Forward, 2);
  if (w > 2.0 * r) b.leg(w - 2.0 * r, 0.0, Direction::Forward, 4);
  b.leg(0.5 * M_PI * r, 1.0 / r, Direction::Forward, 5);
  b.leg(1.0, 0.0, Direction::Forward, 8);
  b.mark(9);
  return seg;
}

/// Pass along +x from (0, 0), the reversing U-turn, and the next pass back along -x at y = w.
inline TractorRoute passTurnPass(double length, double w, double r, double speed, bool forward_turn = false) {
  TractorRoute route;
  route.tractor_id = "rt1";
  route.segments.push_back(straightPass({0.0, 0.0, 0.0}, length, 0, speed));
  route.segments.push_back(forward_turn ? forwardUTurn({length, 0.0, 0.0}, w, r, 0, speed)
                                        : reversingUTurn({length, 0.0, 0.0}, w, r, 0, speed));
  const TrajectoryPoint& g = route.segments.back().points.back();
  route.segments.push_back(straightPass({g.x, g.y, g.yaw}, length, 1, speed));
  return route;
}

}  // namespace tractor_coop::test
