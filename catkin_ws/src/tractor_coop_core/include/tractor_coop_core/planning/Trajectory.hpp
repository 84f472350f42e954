#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tractor_coop_core/common/Pose2.hpp"

namespace tractor_coop {

/// Driving direction of a trajectory point. Reverse points keep the vehicle's own heading in yaw
/// (the body faces away from the direction of travel).
enum class Direction : std::int8_t { Forward = 1, Reverse = -1 };

/// +1 forward, -1 reverse: the sign of the body-frame speed when driving in direction `d`.
inline double directionSign(Direction d) { return d == Direction::Forward ? 1.0 : -1.0; }

/// Turn state flag T_F of the paper. 0 means working on a pass (not turning); 1..9 are the
/// headland U-turn states of Fig. 4 (1: A->B straight, 2: max-steer arc to C, 3: reverse C->D,
/// 4: forward C->D, 5: arc onto the next pass, 6: straight to F, 7: reverse to E, 8: E->G
/// re-initialisation, 9: turn complete at G). Forward-only turns use 1, 2, 4, 5, 8, 9.
using TurnState = int;
constexpr TurnState kWorking = 0;

/// One sample of a planned path. curvature is signed in the body frame (REP 103: > 0 turns left
/// when driving forward), 1/m. s is the arc length from the start of its segment, m.
struct TrajectoryPoint {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
  double curvature = 0.0;
  double s = 0.0;
  TurnState turn_state = kWorking;
  Direction direction = Direction::Forward;
  double speed = 0.0;  ///< target speed magnitude, m/s (>= 0)

  Pose2 pose() const { return {x, y, yaw}; }
};

/// A piece of a tractor's route: a worked pass (straight swath) or a headland turn.
struct Segment {
  enum class Kind { Pass, Turn };
  Kind kind = Kind::Pass;
  int swath = -1;       ///< Pass: 0-based swath index in the field. Turn: swath it leaves.
  int next_swath = -1;  ///< Turn: swath it enters. Pass: -1.
  std::vector<TrajectoryPoint> points;

  double length() const { return points.empty() ? 0.0 : points.back().s; }
};

/// Everything one tractor drives, in order: pass, turn, pass, ..., pass.
struct TractorRoute {
  std::string tractor_id;  ///< "rt1", "rt2"
  std::vector<Segment> segments;
};

}  // namespace tractor_coop
