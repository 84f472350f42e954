#pragma once

#include <string>
#include <vector>

#include "tractor_coop_core/common/Pose2.hpp"
#include "tractor_coop_core/planning/Trajectory.hpp"

namespace tractor_coop {

/// UTurn9: the paper's 9-state turn (reverses C->D when the pass spacing w < 2r, and always
/// backs up F->E). Forward: the shortest forward-only (Dubins, via OMPL) curve, never reversing;
/// for w >= 2r it is arc-straight-arc, below 2r a bulb that needs a deeper headland.
enum class TurnType { UTurn9, Forward };

/// "u_turn" / "forward".
std::string turnTypeName(TurnType type);
/// Parses turnTypeName's output; InvalidInput naming `param` otherwise.
TurnType turnTypeFromName(const std::string& param, const std::string& name);

/// Geometry and speed of headland turns. The straight legs give the tracker room to settle and
/// the implement room to lift/lower; the paper does not give their lengths, these are ours.
struct TurnOptions {
  double min_turn_radius = 4.0;      ///< r, m (paper: 4 m)
  double turn_speed = 1.66 / 3.6;    ///< m/s; 1.66 km/h makes the paper's adjacent turn ~52 s
  double lead_in = 2.0;              ///< A->B straight out of the row, m (T_F = 1)
  double settle = 2.0;               ///< end of the last arc -> F, forward, m (T_F = 6); <= lead_in
  double back_up = 2.0;              ///< F->E reverse, m (T_F = 7)
  double point_spacing = 0.1;        ///< max distance between turn points, m

  /// InvalidInput naming "planner.<key>" for a bad value.
  void validate() const;
};

/// One headland turn: points from the exit of one pass (A) to the start of the next (G).
struct TurnTrajectory {
  TurnType type = TurnType::UTurn9;
  std::vector<TrajectoryPoint> points;  ///< T_F 1..9, direction, curvature, s, speed = turn speed
  double spacing = 0.0;        ///< signed lateral pass spacing w (> 0: next pass on the left), m
  double reverse_length = 0.0;  ///< m driven backwards
  double depth = 0.0;          ///< furthest reach beyond the exit point, along the exit heading, m

  double length() const { return points.empty() ? 0.0 : points.back().s; }
  /// Time at the (constant) turn speed, s.
  double duration(double turn_speed) const { return length() / turn_speed; }
};

/// The paper's 9-state U-turn from `exit` (end of the worked pass, heading out of the field) to
/// `entry` (start of the next pass, heading back in, antiparallel to `exit`).
TurnTrajectory planUTurn9(const Pose2& exit, const Pose2& entry, const TurnOptions& options);

/// Forward-only turn: lead-in, OMPL's shortest Dubins curve at the minimum radius, straight in.
TurnTrajectory planForwardTurn(const Pose2& exit, const Pose2& entry, const TurnOptions& options);

/// Dispatches on `type`.
TurnTrajectory planTurn(TurnType type, const Pose2& exit, const Pose2& entry, const TurnOptions& options);

/// The default choice: forward when the spacing allows it (|w| >= 2r), else the reversing UTurn9.
TurnType autoTurnType(double spacing, const TurnOptions& options);

}  // namespace tractor_coop
