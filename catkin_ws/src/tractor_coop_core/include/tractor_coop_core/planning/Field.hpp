#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "tractor_coop_core/common/YamlRead.hpp"

namespace tractor_coop {

/// How a field was defined in config; kept so a plan can be written back exactly as given.
struct FieldSpec {
  enum class Shape { Rectangle, Polygon };
  Shape shape = Shape::Rectangle;
  // Rectangle: rows along map x, x in [0, row_length + 2 headland_depth], y in [0, width].
  double row_length = 100.0;  ///< worked row length between the two headlands, m
  int swath_count = 12;       ///< used when width <= 0
  double width = 0.0;         ///< field width across the rows, m; <= 0: swath_count * swath_width
  // Polygon: convex boundary in the map frame (either winding), rows along row_direction.
  std::vector<Eigen::Vector2d> vertices;
  double row_direction = 0.0;  ///< rad from map +x
  // Both shapes.
  double swath_width = 2.2;     ///< m, one implement width (with overlap)
  double headland_depth = 7.0;  ///< m, measured along the rows at each end of every row

  // The ranges the `field` reader checks (docs/planning.md, "Parameter ranges", says why each).
  static constexpr double kMinRowLength = 1.0;       ///< m
  static constexpr double kMaxRowLength = 5000.0;    ///< m, longer than any field's rows
  static constexpr int kMaxSwaths = 500;
  static constexpr double kMaxWidth = 5000.0;        ///< m, across the rows
  static constexpr double kMinSwathWidth = 1.0;      ///< m, the narrowest implement
  static constexpr double kMaxSwathWidth = 50.0;     ///< m, the widest sprayer boom
  static constexpr double kMaxHeadlandDepth = 100.0; ///< m
  static constexpr double kMaxCoordinate = 1e5;      ///< m, |x|, |y| of a vertex in the map frame
};

/// One worked swath: its centre line from `start` to `end` (start -> end points along the row
/// direction), 0-based `index` counted from the low-y (right-hand, looking along the rows) side.
struct Swath {
  int index = 0;
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  Eigen::Vector2d end = Eigen::Vector2d::Zero();
  double length() const { return (end - start).norm(); }  ///< worked length, m
};

/// A field: convex boundary, headlands at both row ends and the swaths between them. Built and
/// validated from a FieldSpec, so every Field that exists has at least one row.
class Field {
 public:
  /// An empty field (no swaths); only useful as a placeholder before assignment.
  Field() = default;

  /// Validates `spec` and computes the swaths; InvalidInput names the bad parameter ("field.<key>").
  static Field fromSpec(const FieldSpec& spec);
  /// Reads the `field` map of a config (type: rectangle | polygon) and builds it.
  static Field fromYaml(const YamlReader& field);
  /// The paper's style of field: `swaths` rows of `row_length`, headlands at both ends.
  static Field rectangle(double row_length, int swaths, double swath_width, double headland_depth);

  /// The definition the field was built from (row_direction 0 for rectangles).
  const FieldSpec& spec() const { return spec_; }
  /// Boundary vertices in the map frame, counter-clockwise.
  const std::vector<Eigen::Vector2d>& boundary() const { return boundary_; }
  /// Worked swaths, index 0 on the low-y (right-hand) side.
  const std::vector<Swath>& swaths() const { return swaths_; }
  /// Unit vector along the rows (swath start -> end).
  Eigen::Vector2d rowAxis() const;
  /// Width across the rows the swaths leave unworked (field width not a multiple of the swath
  /// width, or strips too short to hold a row once the headlands are taken off), m.
  double unworkedWidth() const { return unworked_width_; }

  /// True when `p` lies inside the boundary or on it.
  bool contains(const Eigen::Vector2d& p) const;
  /// How far `p` lies beyond the field, split by direction (both <= 0 when inside: minus the slack).
  struct Overshoot {
    double along_rows = 0.0;   ///< beyond the row-end boundary, measured along the rows: headland missing, m
    double across_rows = 0.0;  ///< beyond the outermost rows' side of the field, across the rows, m
  };
  /// along_rows is measured on the row line through `p`, or on the outermost row line when `p`
  /// lies beside the field (across_rows > 0).
  Overshoot overshoot(const Eigen::Vector2d& p) const;

 private:
  FieldSpec spec_;
  std::vector<Eigen::Vector2d> boundary_;
  std::vector<Swath> swaths_;
  double unworked_width_ = 0.0;
};

/// The keys and values that shape a field, for messages that refuse a derived figure ("field.row_length
/// = 40 m, field.swaths = 4, field.swath_width = 2.2 m, field.headland_depth = 7 m").
std::string fieldKeysText(const FieldSpec& spec);

/// Parses a FieldSpec from the `field` config map without building the field.
FieldSpec fieldSpecFromYaml(const YamlReader& field);
/// Writes a FieldSpec as the same `field` map fieldSpecFromYaml reads.
YAML::Node fieldSpecToYaml(const FieldSpec& spec);

}  // namespace tractor_coop
