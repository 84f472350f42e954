#pragma once

// Closed-loop harness for the control tests: plant -> GNSS/IMU sensor -> route follower -> plant at a
// fixed step, with the true lateral error measured independently of the follower (brute force over
// the leg the vehicle is on) and summarised per segment type.

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "tractor_coop_core/control/RouteFollower.hpp"
#include "tractor_coop_core/vehicle/GnssImu.hpp"
#include "tractor_coop_core/vehicle/VehiclePlant.hpp"

namespace tractor_coop::test {

/// Mean, mean |e|, RMS and max |e| of a lateral error series, m.
struct ErrorStats {
  long n = 0;
  double sum = 0.0, sum_abs = 0.0, sum_sq = 0.0, max_abs = 0.0;
  void add(double e) {
    ++n;
    sum += e;
    sum_abs += std::abs(e);
    sum_sq += e * e;
    max_abs = std::max(max_abs, std::abs(e));
  }
  double mean() const { return n ? sum / n : 0.0; }
  double meanAbs() const { return n ? sum_abs / n : 0.0; }
  double rms() const { return n ? std::sqrt(sum_sq / n) : 0.0; }
};

/// Signed distance of `p` from the polyline points[first..last] (nearest piece, + = left of the body
/// x axis of the piece), by exhaustive search.
inline double trueLateralError(const Segment& seg, std::size_t first, std::size_t last, const Pose2& p) {
  double best = std::numeric_limits<double>::infinity();
  double best_e = 0.0;
  for (std::size_t i = first; i < last; ++i) {
    const auto& a = seg.points[i];
    const auto& b = seg.points[i + 1];
    const double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
    if (l2 < 1e-12) continue;
    const double t = std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / l2, 0.0, 1.0);
    const double ex = p.x - (a.x + t * dx), ey = p.y - (a.y + t * dy);
    const double d2 = ex * ex + ey * ey;
    if (d2 < best) {
      best = d2;
      const double sgn = b.direction == Direction::Forward ? 1.0 : -1.0;
      const double l = std::sqrt(l2);
      best_e = sgn * (dx / l * ey - dy / l * ex);
    }
  }
  return best_e;
}

/// One tractor in the loop, stepped by hand (for tests that intervene mid-run).
struct ClosedLoopSim {
  ClosedLoopSim(const TractorRoute& route, const VehicleParams& v, const GnssParams& g, const TrackerParams& t,
                std::uint64_t seed, double step)
      : plant(v, route.segments.front().points.front().pose()), sensor(g, seed), follower(route, v, t), dt(step) {}
  void step() {
    const GnssImuMeasurement m = sensor.measure(plant.pose(), dt);
    cmd = follower.update(m.pose, dt);
    plant.command(cmd.curvature, cmd.speed);
    plant.step(dt);
    time += dt;
  }
  /// Steps until `pred` holds or `max_time` more seconds have passed; returns whether it held.
  template <class Pred>
  bool runUntil(Pred pred, double max_time) {
    const double end = time + max_time;
    while (time < end) {
      if (pred()) return true;
      step();
    }
    return pred();
  }
  VehiclePlant plant;
  GnssImuSensor sensor;
  RouteFollower follower;
  double dt;
  double time = 0.0;
  FollowerCommand cmd;
};

struct ClosedLoopResult {
  ErrorStats straight, turn_forward, turn_reverse;
  std::vector<TurnState> commanded_states;  ///< distinct consecutive T_F values commanded
  std::vector<TurnState> vehicle_states;    ///< same, vehicle view
  bool done = false;
  double time = 0.0;
  Pose2 final_pose;
  long steps = 0;
};

/// Runs until the follower is done or `max_time`. Samples errors only while the vehicle moves
/// (> 0.05 m/s), so standing at a cusp does not weigh in.
inline ClosedLoopResult runClosedLoop(const TractorRoute& route, const VehicleParams& plant_params,
                                      const VehicleParams& follower_params, const GnssParams& gnss,
                                      const TrackerParams& tracker, std::uint64_t seed, double dt,
                                      double max_time) {
  const TrajectoryPoint& s0 = route.segments.front().points.front();
  VehiclePlant plant(plant_params, {s0.x, s0.y, s0.yaw});
  GnssImuSensor sensor(gnss, seed);
  RouteFollower follower(route, follower_params, tracker);
  ClosedLoopResult r;
  auto note = [](std::vector<TurnState>& v, TurnState tf) {
    if (v.empty() || v.back() != tf) v.push_back(tf);
  };
  for (double t = 0.0; t < max_time && !follower.done(); t += dt) {
    const GnssImuMeasurement m = sensor.measure(plant.pose(), dt);
    const FollowerCommand cmd = follower.update(m.pose, dt);
    plant.command(cmd.curvature, cmd.speed);
    plant.step(dt);
    ++r.steps;
    note(r.commanded_states, follower.turnState());
    note(r.vehicle_states, follower.vehicleTurnState());
    if (std::abs(plant.speed()) > 0.05) {
      const Segment& seg = route.segments[follower.vehicleSegmentIndex()];
      const double e = trueLateralError(seg, follower.vehicleLegFirst(), follower.vehicleLegLast(), plant.pose());
      if (follower.vehicleTurnState() == kWorking) r.straight.add(e);
      else if (follower.vehicleDirection() == Direction::Forward) r.turn_forward.add(e);
      else r.turn_reverse.add(e);
    }
    r.time = t + dt;
  }
  r.done = follower.done();
  r.final_pose = plant.pose();
  return r;
}

}  // namespace tractor_coop::test
