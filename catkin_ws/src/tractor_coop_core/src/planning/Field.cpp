#include "tractor_coop_core/planning/Field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include "tractor_coop_core/common/Validate.hpp"
#include "NumberText.hpp"

namespace tractor_coop {
using planning_detail::numText;
namespace {

constexpr double kEps = 1e-9;

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

std::string pointText(const Eigen::Vector2d& p) { return "(" + numText(p.x()) + ", " + numText(p.y()) + ")"; }

// Sign of the turn a -> b -> c with a tolerance relative to the edge lengths.
int orientation(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const double v = cross(b - a, c - a);
  const double scale = std::max(1.0, (b - a).norm() * (c - a).norm());
  if (std::abs(v) <= kEps * scale) return 0;
  return v > 0 ? 1 : -1;
}

bool onSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
  return p.x() >= std::min(a.x(), b.x()) - kEps && p.x() <= std::max(a.x(), b.x()) + kEps &&
         p.y() >= std::min(a.y(), b.y()) - kEps && p.y() <= std::max(a.y(), b.y()) + kEps;
}

bool segmentsIntersect(const Eigen::Vector2d& p1, const Eigen::Vector2d& p2, const Eigen::Vector2d& q1,
                       const Eigen::Vector2d& q2) {
  const int o1 = orientation(p1, p2, q1), o2 = orientation(p1, p2, q2);
  const int o3 = orientation(q1, q2, p1), o4 = orientation(q1, q2, p2);
  if (o1 != o2 && o3 != o4 && o1 != 0 && o2 != 0 && o3 != 0 && o4 != 0) return true;
  if (o1 == 0 && onSegment(p1, p2, q1)) return true;
  if (o2 == 0 && onSegment(p1, p2, q2)) return true;
  if (o3 == 0 && onSegment(q1, q2, p1)) return true;
  if (o4 == 0 && onSegment(q1, q2, p2)) return true;
  return false;
}

// Row frame: u along the rows, v across (left of the row direction).
struct RowFrame {
  Eigen::Vector2d along, across;
  explicit RowFrame(double direction)
      : along(std::cos(direction), std::sin(direction)), across(-std::sin(direction), std::cos(direction)) {}
  Eigen::Vector2d toRow(const Eigen::Vector2d& p) const { return {p.dot(along), p.dot(across)}; }
  Eigen::Vector2d toMap(double u, double v) const { return u * along + v * across; }
};

// The u interval where the row line v = c crosses the convex polygon `poly` (row-frame points).
std::optional<std::pair<double, double>> chord(const std::vector<Eigen::Vector2d>& poly, double c) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[(i + 1) % n];
    const double vmin = std::min(a.y(), b.y()), vmax = std::max(a.y(), b.y());
    if (c < vmin - kEps || c > vmax + kEps) continue;
    if (vmax - vmin <= kEps) {
      lo = std::min({lo, a.x(), b.x()});
      hi = std::max({hi, a.x(), b.x()});
    } else {
      const double t = std::clamp((c - a.y()) / (b.y() - a.y()), 0.0, 1.0);
      const double u = a.x() + t * (b.x() - a.x());
      lo = std::min(lo, u);
      hi = std::max(hi, u);
    }
  }
  if (lo > hi) return std::nullopt;
  return std::make_pair(lo, hi);
}

void validatePolygon(const std::vector<Eigen::Vector2d>& v) {
  const std::size_t n = v.size();
  if (n < 3) failInput("field.vertices", std::to_string(n) + " vertices", "a polygon needs at least 3");
  for (std::size_t i = 0; i < n; ++i) {
    requireFinite("field.vertices[" + std::to_string(i) + "].x", v[i].x());
    requireFinite("field.vertices[" + std::to_string(i) + "].y", v[i].y());
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    if ((v[i] - v[j]).norm() <= kEps) {
      failInput("field.vertices[" + std::to_string(j) + "]", pointText(v[j]),
                "repeats vertex " + std::to_string(i));
    }
  }
  // Self-intersection first: a bow-tie is also non-convex, but this is the more useful message.
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const bool adjacent = (j == i + 1) || (i == 0 && j == n - 1);
      if (adjacent) continue;
      if (segmentsIntersect(v[i], v[(i + 1) % n], v[j], v[(j + 1) % n])) {
        failInput("field.vertices", std::to_string(n) + " vertices",
                  "self-intersecting: edge " + std::to_string(i) + "-" + std::to_string((i + 1) % n) +
                      " crosses edge " + std::to_string(j) + "-" + std::to_string((j + 1) % n));
      }
    }
  }
  double area2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) area2 += cross(v[i], v[(i + 1) % n]);
  if (std::abs(area2) <= kEps) failInput("field.vertices", std::to_string(n) + " vertices", "has zero area");
  const int winding = area2 > 0 ? 1 : -1;
  for (std::size_t i = 0; i < n; ++i) {
    const int o = orientation(v[(i + n - 1) % n], v[i], v[(i + 1) % n]);
    if (o != 0 && o != winding) {
      failInput("field.vertices[" + std::to_string(i) + "]", pointText(v[i]),
                "makes the polygon non-convex (the boundary turns the other way there)");
    }
  }
}

}  // namespace

Eigen::Vector2d Field::rowAxis() const { return RowFrame(spec_.row_direction).along; }

Field Field::rectangle(double row_length, int swaths, double swath_width, double headland_depth) {
  FieldSpec spec;
  spec.shape = FieldSpec::Shape::Rectangle;
  spec.row_length = row_length;
  spec.swath_count = swaths;
  spec.width = 0.0;
  spec.swath_width = swath_width;
  spec.headland_depth = headland_depth;
  return fromSpec(spec);
}

Field Field::fromSpec(const FieldSpec& spec) {
  Field f;
  f.spec_ = spec;
  requirePositive("field.swath_width", spec.swath_width);
  requireNonNegative("field.headland_depth", spec.headland_depth);
  std::vector<Eigen::Vector2d> poly;
  if (spec.shape == FieldSpec::Shape::Rectangle) {
    requirePositive("field.row_length", spec.row_length);
    double width = spec.width;
    if (width > 0.0) {
      requireFinite("field.width", width);
      if (width < spec.swath_width) {
        failInput("field.width", numText(width),
                  "is narrower than one swath (field.swath_width = " + numText(spec.swath_width) + ")");
      }
    } else {
      if (spec.swath_count < 1) failInput("field.swaths", std::to_string(spec.swath_count), "must be >= 1");
      width = spec.swath_count * spec.swath_width;
    }
    const double len = spec.row_length + 2.0 * spec.headland_depth;
    poly = {{0.0, 0.0}, {len, 0.0}, {len, width}, {0.0, width}};
    f.spec_.row_direction = 0.0;
    f.spec_.vertices.clear();
  } else {
    requireFinite("field.row_direction", spec.row_direction);
    validatePolygon(spec.vertices);
    poly = spec.vertices;
    double area2 = 0.0;
    for (std::size_t i = 0; i < poly.size(); ++i) area2 += cross(poly[i], poly[(i + 1) % poly.size()]);
    if (area2 < 0) std::reverse(poly.begin(), poly.end());
  }
  f.boundary_ = poly;

  const RowFrame frame(f.spec_.row_direction);
  std::vector<Eigen::Vector2d> rowPoly;
  for (const auto& p : poly) rowPoly.push_back(frame.toRow(p));
  double vmin = std::numeric_limits<double>::infinity(), vmax = -vmin;
  for (const auto& p : rowPoly) {
    vmin = std::min(vmin, p.y());
    vmax = std::max(vmax, p.y());
  }
  const double w = spec.swath_width;
  const int strips = static_cast<int>(std::floor((vmax - vmin) / w + 1e-9));
  if (strips < 1) {
    failInput("field.swath_width", numText(w),
              "is wider than the field across the rows (" + numText(vmax - vmin) + " m)");
  }
  const double h = spec.headland_depth;
  double longest_strip = 0.0;
  for (int i = 0; i < strips; ++i) {
    const double v1 = vmin + i * w;
    const double v2 = std::min(v1 + w, vmax);
    const auto c1 = chord(rowPoly, v1);
    const auto c2 = chord(rowPoly, v2);
    if (!c1 || !c2) continue;
    // For a convex field the whole strip's width fits wherever both its edge lines are inside.
    const double lo = std::max(c1->first, c2->first);
    const double hi = std::min(c1->second, c2->second);
    longest_strip = std::max(longest_strip, hi - lo);
    if (hi - lo - 2.0 * h <= 1e-6) continue;
    const double vc = v1 + 0.5 * w;
    Swath s;
    s.index = static_cast<int>(f.swaths_.size());
    s.start = frame.toMap(lo + h, vc);
    s.end = frame.toMap(hi - h, vc);
    f.swaths_.push_back(s);
  }
  if (f.swaths_.empty()) {
    failInput("field.headland_depth", numText(h),
              "leaves no row: the longest strip along the rows is " + numText(longest_strip) +
                  " m, shorter than two headlands");
  }
  f.unworked_width_ = (vmax - vmin) - static_cast<double>(f.swaths_.size()) * w;
  return f;
}

bool Field::contains(const Eigen::Vector2d& p) const {
  const std::size_t n = boundary_.size();
  if (n < 3) return false;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = boundary_[i];
    const Eigen::Vector2d& b = boundary_[(i + 1) % n];
    if (cross(b - a, p - a) < -kEps * std::max(1.0, (b - a).norm())) return false;
  }
  return true;
}

Field::Overshoot Field::overshoot(const Eigen::Vector2d& p) const {
  const RowFrame frame(spec_.row_direction);
  std::vector<Eigen::Vector2d> rowPoly;
  double vmin = std::numeric_limits<double>::infinity(), vmax = -vmin;
  for (const auto& q : boundary_) {
    rowPoly.push_back(frame.toRow(q));
    vmin = std::min(vmin, rowPoly.back().y());
    vmax = std::max(vmax, rowPoly.back().y());
  }
  Overshoot o;
  if (rowPoly.empty()) {
    o.along_rows = o.across_rows = std::numeric_limits<double>::infinity();
    return o;
  }
  const Eigen::Vector2d r = frame.toRow(p);
  o.across_rows = std::max(vmin - r.y(), r.y() - vmax);
  const auto c = chord(rowPoly, std::clamp(r.y(), vmin, vmax));
  o.along_rows = c ? std::max(c->first - r.x(), r.x() - c->second) : std::numeric_limits<double>::infinity();
  return o;
}

std::string fieldKeysText(const FieldSpec& spec) {
  std::string shape;
  if (spec.shape == FieldSpec::Shape::Rectangle) {
    shape = "field.row_length = " + numText(spec.row_length) + " m, " +
            (spec.width > 0.0 ? "field.width = " + numText(spec.width) + " m"
                              : "field.swaths = " + std::to_string(spec.swath_count));
  } else {
    shape = "field.vertices (" + std::to_string(spec.vertices.size()) + "), field.row_direction = " +
            numText(spec.row_direction) + " rad";
  }
  return shape + ", field.swath_width = " + numText(spec.swath_width) + " m, field.headland_depth = " +
         numText(spec.headland_depth) + " m";
}

FieldSpec fieldSpecFromYaml(const YamlReader& field) {
  FieldSpec spec;
  const std::string type = field.getString("type");
  if (type == "rectangle") {
    field.rejectUnknownKeys({"type", "row_length", "swaths", "width", "swath_width", "headland_depth"});
    spec.shape = FieldSpec::Shape::Rectangle;
    spec.row_length = field.getDoubleIn("row_length", FieldSpec::kMinRowLength, FieldSpec::kMaxRowLength);
    const bool hasCount = field.has("swaths"), hasWidth = field.has("width");
    if (hasCount == hasWidth) {
      failInput(field.name("swaths"), hasCount ? "<given with width>" : "<missing>",
                "give exactly one of swaths (a count) and width (m)");
    }
    if (hasCount) {
      spec.swath_count = field.getIntIn("swaths", 1, FieldSpec::kMaxSwaths);
      spec.width = 0.0;
    } else {
      spec.width = field.getDoubleIn("width", FieldSpec::kMinSwathWidth, FieldSpec::kMaxWidth);
    }
  } else if (type == "polygon") {
    field.rejectUnknownKeys({"type", "vertices", "row_direction", "swath_width", "headland_depth"});
    spec.shape = FieldSpec::Shape::Polygon;
    spec.row_direction = field.getDoubleIn("row_direction", -2.0 * M_PI, 2.0 * M_PI, 0.0);
    if (!field.has("vertices") || !field.node()["vertices"].IsSequence()) {
      failInput(field.name("vertices"), "<missing or not a list>", "must be a list of {x, y}");
    }
    const YAML::Node list = field.node()["vertices"];
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string name = field.name("vertices") + "[" + std::to_string(i) + "]";
      if (!list[i].IsMap()) failInput(name, "<not a map>", "must be {x: <m>, y: <m>}");
      const YamlReader v(list[i], name);
      v.rejectUnknownKeys({"x", "y"});
      spec.vertices.emplace_back(v.getDoubleIn("x", -FieldSpec::kMaxCoordinate, FieldSpec::kMaxCoordinate),
                                 v.getDoubleIn("y", -FieldSpec::kMaxCoordinate, FieldSpec::kMaxCoordinate));
    }
  } else {
    failInput(field.name("type"), type, "must be rectangle or polygon");
  }
  // Required (no silent default): the implement width and the headland decide every pass and turn.
  spec.swath_width = field.getDoubleIn("swath_width", FieldSpec::kMinSwathWidth, FieldSpec::kMaxSwathWidth);
  spec.headland_depth = field.getDoubleIn("headland_depth", 0.0, FieldSpec::kMaxHeadlandDepth);
  return spec;
}

Field Field::fromYaml(const YamlReader& field) { return fromSpec(fieldSpecFromYaml(field)); }

YAML::Node fieldSpecToYaml(const FieldSpec& spec) {
  YAML::Node n;
  if (spec.shape == FieldSpec::Shape::Rectangle) {
    n["type"] = "rectangle";
    n["row_length"] = numText(spec.row_length);
    if (spec.width > 0.0) {
      n["width"] = numText(spec.width);
    } else {
      n["swaths"] = spec.swath_count;
    }
  } else {
    n["type"] = "polygon";
    n["row_direction"] = numText(spec.row_direction);
    YAML::Node list(YAML::NodeType::Sequence);
    for (const auto& v : spec.vertices) {
      YAML::Node p;
      p["x"] = numText(v.x());
      p["y"] = numText(v.y());
      p.SetStyle(YAML::EmitterStyle::Flow);
      list.push_back(p);
    }
    n["vertices"] = list;
  }
  n["swath_width"] = numText(spec.swath_width);
  n["headland_depth"] = numText(spec.headland_depth);
  return n;
}

}  // namespace tractor_coop
