#include "tractor_coop_core/control/FollowerObservation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Distance the tractor drives in direction `dir` from the projection (segment `seg`, polyline piece
// starting at point `index`, arc length `s`) before the plan stops it: the next point driven the
// other way (a cusp) or the route end. Walks on into the following segments (a turn continues a pass
// without stopping).
double distanceToPlannedStop(const TractorRoute& route, std::size_t seg, std::size_t index, double s, Direction dir) {
  if (seg >= route.segments.size()) return 0.0;
  const std::vector<TrajectoryPoint>* pts = &route.segments[seg].points;
  if (index >= pts->size()) return 0.0;
  double d = (*pts)[index].s - s;  // back to the piece start, so adding whole pieces below works
  const TrajectoryPoint* prev = &(*pts)[index];
  std::size_t j = index + 1;
  for (;;) {
    if (j >= pts->size()) {
      if (++seg >= route.segments.size()) break;
      pts = &route.segments[seg].points;
      j = 0;
      continue;
    }
    const TrajectoryPoint& p = (*pts)[j];
    if (p.direction != dir) break;
    d += j == 0 ? std::hypot(p.x - prev->x, p.y - prev->y) : p.s - prev->s;
    prev = &p;
    ++j;
  }
  return std::max(d, 0.0);
}

// Along the vehicle's leg from the point nearest to the estimate to the leg's last point (its
// cusp), plus the way to that nearest point: an upper bound within one point spacing.
double distanceToLegEnd(const RouteFollower& follower, const TractorRoute& route, const Pose2& estimate) {
  const std::vector<TrajectoryPoint>& pts = route.segments[follower.vehicleSegmentIndex()].points;
  if (pts.empty()) return kInf;
  const std::size_t last = std::min(follower.vehicleLegLast(), pts.size() - 1);
  std::size_t nearest = std::min(follower.vehicleLegFirst(), last);
  double best = kInf;
  for (std::size_t i = nearest; i <= last; ++i) {
    const double d = std::hypot(pts[i].x - estimate.x, pts[i].y - estimate.y);
    if (d < best) {
      best = d;
      nearest = i;
    }
  }
  return best + pts[last].s - pts[nearest].s;
}

}  // namespace

std::vector<RoutePassRef> routePassTable(const TractorRoute& route) {
  std::vector<RoutePassRef> table(route.segments.size());
  RoutePassRef current;
  int ordinal = -1;
  for (std::size_t i = 0; i < route.segments.size(); ++i) {
    const Segment& seg = route.segments[i];
    if (seg.kind == Segment::Kind::Pass && !seg.points.empty()) {
      ++ordinal;
      current.ordinal = ordinal;
      current.start = {seg.points.front().x, seg.points.front().y};
      current.end = {seg.points.back().x, seg.points.back().y};
    }
    table[i] = current;
    table[i].ordinal = std::max(ordinal, 0);
  }
  return table;
}

TractorObservation observeFollower(const RouteFollower& follower, const TractorRoute& route,
                                   const std::vector<RoutePassRef>& passes, const FollowerObservationInput& in) {
  if (passes.empty()) failInput("passes", "0 entries", "must hold one entry per route segment");
  requirePositive("max_speed", in.max_speed);
  TractorObservation o;
  o.pose = in.estimate;
  o.speed = in.speed;
  o.curvature = in.curvature;
  o.rest_distance = follower.restDistance();
  if (follower.done()) {
    o.intended_speed = 0.0;
    o.stop_distance = 0.0;
  } else {
    // The speed the navigator drives now unless held (it leads the observed one by the dead time,
    // and says where a held tractor goes once let go).
    const PathProjection& cp = follower.commandedProjection();
    double v = cp.speed_ref;
    if (in.command != nullptr) {
      if (follower.turnState() == kWorking && in.command->speed_setpoint) v = *in.command->speed_setpoint;
      v = std::min(v, in.command->speed_limit);
    }
    v = std::min(v, in.max_speed);
    const Direction dir = follower.direction();
    o.intended_speed = dir == Direction::Reverse ? -v : v;
    // The commanded projection is of the pose the navigator predicts dead_time ahead: add the
    // way from the tractor to it (over-estimates at a cusp, which only lengthens the prediction).
    o.stop_distance = distanceToPlannedStop(route, follower.segmentIndex(), cp.index, cp.s, dir) +
                      (follower.predictedPose().position() - in.estimate.position()).norm();
    // Navigator past a cusp the tractor still rolls to: what is left of the vehicle's leg. The leg
    // after the cusp runs back over the way to it (F -> E retraces the settle to F), so from where
    // the tractor is now it ends that leg's length less the rollout away: the projection-based
    // figure above counts the rollout twice and carried the predicted reverse leg up to twice the
    // rollout beyond its planned end.
    if (follower.vehicleDirection() != dir) {
      o.rollout_distance = distanceToLegEnd(follower, route, in.estimate);
      const std::vector<TrajectoryPoint>& pts = route.segments[follower.vehicleSegmentIndex()].points;
      if (!pts.empty() && std::isfinite(o.rollout_distance)) {
        const std::size_t cusp = std::min(follower.vehicleLegLast(), pts.size() - 1);
        const double after_cusp = distanceToPlannedStop(route, follower.vehicleSegmentIndex(), cusp, pts[cusp].s, dir);
        o.stop_distance = std::max(after_cusp - o.rollout_distance, 0.0);
      }
    }
  }
  // The vehicle view (where the tractor is, dead_time behind the commands): the cooperation must
  // not release the other tractor because this navigator has switched to T_F 4 while the tractor
  // itself is still reversing (docs/simulator.md).
  o.turn_state = follower.vehicleTurnState();
  o.route_done = follower.done();
  const RoutePassRef& p = passes[std::min(follower.vehicleSegmentIndex(), passes.size() - 1)];
  o.pass_index = p.ordinal;
  o.pass_start = p.start;
  o.pass_end = p.end;
  return o;
}

}  // namespace tractor_coop
