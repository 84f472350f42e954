#pragma once

#include <Eigen/Core>

#include <optional>
#include <vector>

#include "tractor_coop_core/planning/CoveragePlanner.hpp"
#include "tractor_coop_core/planning/FieldFile.hpp"

namespace tractor_coop {

/// A user's A-B line: swaths run parallel to it, on lines offset from it by whole swath widths.
struct AbLine {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  ///< a point of the line, map frame, m
  double bearing = 0.0;                             ///< rad from map +x (as FieldSpec::row_direction)
};

/// Settings for planning a real (non-convex, holed) field.
struct FieldAreaOptions {
  double swath_width = 2.2;  ///< m, implement width (with overlap)
  PlanOptions planner;       ///< the tractor's turns; they set the headland width
  std::optional<AbLine> ab_line;  ///< unset: each cell's swath angle is optimised (fewest swaths)
  double min_swath_length = 1.0;  ///< m; shorter pieces of a swath line are left unworked

  /// InvalidInput naming the option for a bad value.
  void validate() const;
};

/// A polygon with holes in the map frame (rings without closing vertex).
struct AreaPolygon {
  std::vector<Eigen::Vector2d> outer;
  std::vector<std::vector<Eigen::Vector2d>> holes;
};

/// One boustrophedon cell: every line along the decomposition direction meets it in one segment.
struct FieldCell {
  AreaPolygon polygon;
  double swath_angle = 0.0;  ///< rad from map +x, the direction of this cell's swaths
  int first_swath = 0;       ///< index into FieldAreaPlan::swaths
  int swath_count = 0;
};

/// One worked swath of a cell, centre line start -> end (consecutive swaths of a cell alternate).
struct FieldSwath {
  int index = 0;
  int cell = 0;
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  Eigen::Vector2d end = Eigen::Vector2d::Zero();
  double length() const { return (end - start).norm(); }
};

/// Areas in m^2 from the union of swath rectangles (centre line x swath width) against the
/// workable (headland-inner) region.
struct CoverageReport {
  double field_area = 0.0;     ///< inside the boundary, outside the holes
  double workable_area = 0.0;  ///< inside the headland ring and the obstacle headlands
  double worked_area = 0.0;    ///< workable area under at least one swath
  double missed_area = 0.0;    ///< workable - worked
  double overlap_area = 0.0;   ///< sum of swath areas - area of their union (driven twice)
  double spill_area = 0.0;     ///< swath area outside the workable region (in the headland)
  double coverage() const { return workable_area > 0 ? worked_area / workable_area : 0.0; }
};

/// The headland, cells and swaths of a real field.
struct FieldAreaPlan {
  FieldBoundary boundary;
  double headland_width = 0.0;       ///< m, inward from the boundary and outward around each hole
  double decomposition_angle = 0.0;  ///< rad from map +x, the sweep line's direction
  std::vector<AreaPolygon> workable;  ///< headland-inner region (one or more parts)
  std::vector<FieldCell> cells;
  std::vector<FieldSwath> swaths;
  CoverageReport coverage;
};

/// Headland width the turns of `planner` need for swaths `swath_width` apart: the
/// required_headland_depth the coverage planner reports for them on a rectangle.
double requiredHeadlandWidth(double swath_width, const PlanOptions& planner);

/// Offsets the boundary inward and the holes outward by requiredHeadlandWidth, decomposes the
/// rest into boustrophedon cells, lays swaths in each and measures the coverage. InvalidInput
/// naming the file when nothing workable is left.
FieldAreaPlan planFieldArea(const FieldBoundary& field, const FieldAreaOptions& options);

}  // namespace tractor_coop
