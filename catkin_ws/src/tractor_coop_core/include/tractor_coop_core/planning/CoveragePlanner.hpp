#pragma once

#include <string>
#include <vector>

#include "tractor_coop_core/common/Pose2.hpp"
#include "tractor_coop_core/common/YamlRead.hpp"
#include "tractor_coop_core/planning/Field.hpp"
#include "tractor_coop_core/planning/PassOrder.hpp"
#include "tractor_coop_core/planning/Trajectory.hpp"
#include "tractor_coop_core/planning/TurnPlanner.hpp"

namespace tractor_coop {

/// Planner settings, read from the `planner` config map. Speeds stay in km/h as configured so a
/// plan written back to YAML reproduces them exactly.
struct PlanOptions {
  enum class Order { Adjacent, Skip };  ///< adjacentOrder or skipOrder(n, skip)
  enum class TurnChoice { Auto, UTurn9, Forward };  ///< Auto: autoTurnType per turn
  /// Which swath of a formation pass RT1 takes (docs/planning.md, "The side rule"). Fixed: the
  /// high-y one on every pass. Inner: the side towards the next pass (the last pass: towards the
  /// previous one where the jumps alternate), so in skip orders RT1 is on the inside of every turn,
  /// its turns one swath narrower than the jump and RT2's one swath wider; the adjacent order plans
  /// as with Fixed.
  enum class FormationSide { Fixed, Inner };
  Order order = Order::Adjacent;
  int skip = 1;                        ///< passes skipped per turn for Order::Skip (k of skip-k)
  TurnChoice turn_type = TurnChoice::Auto;  ///< Auto: Forward where |w| >= 2r, else UTurn9
  FormationSide formation_side = FormationSide::Fixed;  ///< RT1's swath of each formation pass
  double min_turn_radius = 4.0;        ///< m
  double work_speed_kmh = 3.0;         ///< on the passes (paper: 3.0 km/h rotary tillage)
  double turn_speed_kmh = 1.66;        ///< in the headland
  double lead_in = 2.0;                ///< see TurnOptions, m
  double settle = 2.0;                 ///< m
  double back_up = 2.0;                ///< m
  double longitudinal_spacing = 12.0;  ///< RT2 starts this far behind RT1 (paper Eq. 17: 12 m)
  double pass_point_spacing = 0.5;     ///< max distance between pass points, m
  double turn_point_spacing = 0.1;     ///< max distance between turn points, m
  double boundary_margin = 0.0;        ///< clearance the turn track must keep from the boundary, m
  /// How far a turn's track may leave the field beside its outermost swath, m. The 9-state turn
  /// with w < r backs up r - w beyond the pass it leaves: 1.8 m from the edge swath with 2.2 m
  /// passes (0.7 m outside the field; the tractor's own half width already overhangs the edge).
  double max_side_overshoot = 1.0;
  bool require_turns_inside = true;    ///< false: plan anyway and report the shortfall

  // The ranges validate() checks (docs/planning.md, "Parameter ranges", says why each).
  static constexpr int kMaxSkip = 50;                    ///< passes skipped per turn
  static constexpr double kMinTurnRadius = 1.0;          ///< m, tighter than any tractor steers
  static constexpr double kMaxTurnRadius = 50.0;         ///< m, a headland turn wider than any headland
  static constexpr double kMinSpeedKmh = 0.5;            ///< work and turn speed: 0.14 m/s, ~3x creep speed
  static constexpr double kMaxSpeedKmh = 40.0;           ///< above any tractor's field speed
  static constexpr double kMaxTurnLeg = 50.0;            ///< m, lead_in, settle, back_up
  static constexpr double kMaxLongitudinalSpacing = 500.0;  ///< m
  static constexpr double kMinPassPointSpacing = 0.05;   ///< m
  static constexpr double kMaxPassPointSpacing = 5.0;    ///< m
  static constexpr double kMinTurnPointSpacing = 0.01;   ///< m
  static constexpr double kMaxTurnPointSpacing = 0.5;    ///< m, chord error 8 mm on a 4 m arc
  static constexpr double kMaxBoundaryMargin = 10.0;     ///< m
  static constexpr double kMaxSideOvershootLimit = 20.0; ///< m, max_side_overshoot
  /// Poses one plan may hold (about 110 MB of TrajectoryPoint); a larger plan is refused before
  /// anything is allocated, with its estimated size.
  static constexpr double kMaxPlanPoses = 2e6;

  /// InvalidInput naming "<name>.<key>" for a value outside its range.
  void validate(const std::string& name = "planner") const;
  /// The turn geometry and speed these options describe.
  TurnOptions turnOptions() const;
  double workSpeed() const { return work_speed_kmh / 3.6; }  ///< m/s
  double turnSpeed() const { return turn_speed_kmh / 3.6; }  ///< m/s

  /// Reads the `planner` map (every key optional, unknown keys rejected) and validates it.
  static PlanOptions fromYaml(const YamlReader& planner);
  /// The `planner` map fromYaml reads (every key written).
  YAML::Node toYaml() const;
};

/// One planned headland turn, for reports and checks.
struct TurnSummary {
  std::string tractor_id;
  int from_swath = -1;
  int to_swath = -1;
  TurnType type = TurnType::UTurn9;
  double spacing = 0.0;          ///< signed lateral spacing w, m
  double length = 0.0;           ///< m
  double duration = 0.0;         ///< s at the turn speed
  double reverse_length = 0.0;   ///< m
  double max_curvature = 0.0;    ///< max |curvature| over its points, 1/m
  double required_headland_depth = 0.0;  ///< headland depth this turn needs (with the margin), m
  double side_overshoot = 0.0;   ///< how far it leaves the field beside the outer swaths (with the margin), m
};

/// A coverage plan: the field, the order of passes, and each tractor's route.
struct Plan {
  Field field;
  PlanOptions options;
  bool formation = false;  ///< true: two routes rt1, rt2; formation pass p = swaths 2p, 2p+1
  PassOrder order;         ///< formation passes (formation) or swaths (single)
  std::vector<TractorRoute> routes;
  std::vector<Pose2> start_poses;  ///< one per route: where each tractor starts
  std::vector<TurnSummary> turns;  ///< every turn of every route, in route order
  double required_headland_depth = 0.0;  ///< max over the turns, m
  double side_overshoot = 0.0;           ///< max over the turns, m

  /// The route of "rt1" or "rt2"; InvalidInput when the plan has none.
  const TractorRoute& route(const std::string& tractor_id) const;
};

/// Two-tractor leader-follower plan (paper Section 3): each formation pass works two adjacent
/// swaths, RT1 on one (options.formation_side: the high-y one, or the inside of the turns), RT2
/// beside it, starting options.longitudinal_spacing behind (docs/planning.md, "The side rule").
/// Needs an even number of swaths. Throws InvalidInput when a turn leaves the field and
/// require_turns_inside is set, naming the headland depth it needs.
Plan planFormation(const Field& field, const PlanOptions& options);

/// One tractor ("rt1") works every swath alone, in the configured order over swaths.
Plan planSingle(const Field& field, const PlanOptions& options);

/// Straight pass points from `from` to `to` (T_F = 0, forward, speed), spacing <= max_spacing.
std::vector<TrajectoryPoint> passPoints(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double speed,
                                        double max_spacing);

}  // namespace tractor_coop
