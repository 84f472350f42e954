#include "tractor_coop_core/planning/FieldArea.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "GeosContext.hpp"
#include "NumberText.hpp"
#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {
using planning_detail::GeosContext;
using planning_detail::numText;
using planning_detail::Ring;
namespace {

using Geom = GeosContext::Geom;
constexpr double kEps = 1e-7;  // m: coordinates closer than this are the same
// Unions are snap-rounded to this grid (m): the floating-point cascaded union of many abutting
// swath rectangles lost area on real fields, the snap-rounding overlay does not.
constexpr double kUnionGrid = 1e-6;

Eigen::Vector2d rotate(const Eigen::Vector2d& p, double c, double s) { return {c * p.x() - s * p.y(), s * p.x() + c * p.y()}; }

Ring rotated(const Ring& r, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Ring out;
  out.reserve(r.size());
  for (const auto& p : r) out.push_back(rotate(p, c, s));
  return out;
}

AreaPolygon toArea(const GeosContext& geos, const GEOSGeometry* poly) { return {geos.exterior(poly), geos.holes(poly)}; }

AreaPolygon rotated(const AreaPolygon& a, double angle) {
  AreaPolygon out{rotated(a.outer, angle), {}};
  for (const auto& h : a.holes) out.holes.push_back(rotated(h, angle));
  return out;
}

Geom multiPolygon(const GeosContext& geos, const std::vector<AreaPolygon>& parts) {
  std::vector<Geom> owned;
  std::vector<const GEOSGeometry*> raw;
  for (const auto& p : parts) {
    owned.push_back(geos.polygon(p.outer, p.holes));
    raw.push_back(owned.back().get());
  }
  return geos.collection(GEOS_MULTIPOLYGON, raw);
}

std::vector<AreaPolygon> areasOf(const GeosContext& geos, const GEOSGeometry* g) {
  std::vector<AreaPolygon> out;
  for (const GEOSGeometry* p : geos.polygons(g)) out.push_back(toArea(geos, p));
  return out;
}

// Width across direction `angle` of a point set (its extent perpendicular to the direction).
double widthAcross(const std::vector<Eigen::Vector2d>& pts, double angle) {
  const Eigen::Vector2d n(-std::sin(angle), std::cos(angle));
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& p : pts) {
    lo = std::min(lo, n.dot(p));
    hi = std::max(hi, n.dot(p));
  }
  return hi - lo;
}

// The swath direction with the fewest swaths: the direction of the convex hull edge across which
// the region is narrowest (the minimum width of a convex polygon is attained along one of its
// edges). Ties keep `preferred` (the decomposition angle), so neighbouring cells agree.
double fewestSwathsAngle(const GeosContext& geos, const GEOSGeometry* g, double swath_width, double preferred) {
  Geom hull = geos.own(GEOSConvexHull_r(geos.handle(), g));
  const auto polys = geos.polygons(hull.get());
  if (polys.empty()) return preferred;
  const Ring h = geos.exterior(polys.front());
  auto swaths = [&](double a) { return std::ceil(widthAcross(h, a) / swath_width - 1e-9); };
  double best = preferred;
  double bestCount = swaths(preferred);
  double bestWidth = widthAcross(h, preferred);
  for (std::size_t i = 0; i < h.size(); ++i) {
    const Eigen::Vector2d e = h[(i + 1) % h.size()] - h[i];
    if (e.norm() < kEps) continue;
    double a = std::atan2(e.y(), e.x());
    if (a < 0) a += M_PI;  // a direction, not a heading
    if (a >= M_PI) a -= M_PI;
    const double count = swaths(a);
    const double width = widthAcross(h, a);
    if (count < bestCount || (count == bestCount && width < bestWidth - 1e-6 && bestCount != swaths(preferred))) {
      best = a;
      bestCount = count;
      bestWidth = width;
    }
  }
  return best;
}

struct Interval {
  double lo = 0.0, hi = 0.0;
  bool overlaps(const Interval& o) const { return std::min(hi, o.hi) - std::max(lo, o.lo) > 1e-6; }
};

// Where a slab piece meets the horizontal line y (its vertices on that line).
Interval intervalAt(const Ring& ring, double y) {
  Interval iv{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const auto& p : ring) {
    if (std::abs(p.y() - y) < 1e-6) {
      iv.lo = std::min(iv.lo, p.x());
      iv.hi = std::max(iv.hi, p.x());
    }
  }
  return iv;
}

struct Piece {
  Geom geom;
  Interval bottom, top;
  int cell = -1;
};

// Boustrophedon decomposition of `region` (already rotated so the sweep line is horizontal): cut
// into slabs at every vertex's y; a slab's pieces have no vertex inside, so each horizontal line
// meets each piece in one segment. A piece continues the cell below when it touches exactly one
// piece there and that piece touches only it; otherwise (a split or merge event) a new cell starts.
std::vector<Geom> boustrophedonCells(const GeosContext& geos, const GEOSGeometry* region) {
  std::vector<double> ys;
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin;
  for (const auto& a : areasOf(geos, region)) {
    auto add = [&](const Ring& r) {
      for (const auto& p : r) {
        ys.push_back(p.y());
        xmin = std::min(xmin, p.x());
        xmax = std::max(xmax, p.x());
      }
    };
    add(a.outer);
    for (const auto& h : a.holes) add(h);
  }
  std::sort(ys.begin(), ys.end());
  std::vector<double> cuts;
  for (double y : ys) {
    if (cuts.empty() || y - cuts.back() > 1e-5) cuts.push_back(y);
  }
  const GEOSPreparedGeometry* prepared = GEOSPrepare_r(geos.handle(), region);
  std::vector<std::vector<Geom>> cellPieces;
  std::vector<Piece> below;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double y0 = cuts[i], y1 = cuts[i + 1];
    Geom slab = geos.rectangle(xmin - 1.0, y0, xmax + 1.0, y1);
    if (GEOSPreparedIntersects_r(geos.handle(), prepared, slab.get()) != 1) {
      below.clear();
      continue;
    }
    Geom cut = geos.own(GEOSIntersection_r(geos.handle(), region, slab.get()));
    std::vector<Piece> here;
    for (const GEOSGeometry* p : geos.polygons(cut.get())) {
      if (geos.area(p) < 1e-9) continue;
      Piece piece;
      piece.geom = geos.own(GEOSGeom_clone_r(geos.handle(), p));
      const Ring r = geos.exterior(p);
      piece.bottom = intervalAt(r, y0);
      piece.top = intervalAt(r, y1);
      here.push_back(std::move(piece));
    }
    for (auto& piece : here) {
      int touching = -1, count = 0;
      for (std::size_t b = 0; b < below.size(); ++b) {
        if (below[b].top.overlaps(piece.bottom)) {
          touching = static_cast<int>(b);
          ++count;
        }
      }
      bool continues = count == 1;
      if (continues) {
        int back = 0;
        for (const auto& other : here) back += below[touching].top.overlaps(other.bottom) ? 1 : 0;
        continues = back == 1;
      }
      if (continues) {
        piece.cell = below[touching].cell;
      } else {
        piece.cell = static_cast<int>(cellPieces.size());
        cellPieces.emplace_back();
      }
      cellPieces[piece.cell].push_back(geos.own(GEOSGeom_clone_r(geos.handle(), piece.geom.get())));
    }
    below = std::move(here);
  }
  GEOSPreparedGeom_destroy_r(geos.handle(), prepared);
  std::vector<Geom> cells;
  for (const auto& pieces : cellPieces) {
    std::vector<const GEOSGeometry*> raw;
    for (const auto& p : pieces) raw.push_back(p.get());
    Geom coll = geos.collection(GEOS_GEOMETRYCOLLECTION, raw);
    cells.push_back(geos.own(GEOSUnaryUnionPrec_r(geos.handle(), coll.get(), kUnionGrid)));
  }
  return cells;
}

}  // namespace

void FieldAreaOptions::validate() const {
  requireInRange("swath_width", swath_width, 0.1, 60.0);
  requireInRange("min_swath_length", min_swath_length, 0.0, 1000.0);
  planner.validate();
  if (ab_line) {
    requireFinite("ab_line.x", ab_line->point.x());
    requireFinite("ab_line.y", ab_line->point.y());
    requireFinite("ab_line.bearing", ab_line->bearing);
  }
}

double requiredHeadlandWidth(double swath_width, const PlanOptions& planner) {
  PlanOptions o = planner;
  o.require_turns_inside = false;
  // Enough swaths for every kind of turn the order makes (skip-k jumps k + 1 passes).
  const int swaths = 2 * (std::max(1, o.skip) + 2);
  const Plan plan = planSingle(Field::rectangle(50.0, swaths, swath_width, 10.0), o);
  return plan.required_headland_depth;
}

FieldAreaPlan planFieldArea(const FieldBoundary& field, const FieldAreaOptions& options) {
  options.validate();
  const double w = options.swath_width;
  FieldAreaPlan plan;
  plan.boundary = field;
  plan.headland_width = requiredHeadlandWidth(w, options.planner);

  GeosContext geos;
  const Geom whole = geos.polygon(field.outer, field.holes);
  plan.coverage.field_area = geos.area(whole.get());
  // One negative buffer moves the boundary in and every hole out by the headland width. Mitre
  // joins keep corners square; at a corner they only widen the headland, never narrow it.
  Geom inner = geos.own(GEOSBufferWithStyle_r(geos.handle(), whole.get(), -plan.headland_width, 8, GEOSBUF_CAP_FLAT,
                                              GEOSBUF_JOIN_MITRE, 2.0));
  for (const auto& a : areasOf(geos, inner.get())) {
    const Geom g = geos.polygon(a.outer, a.holes);
    if (geos.area(g.get()) >= w * w) plan.workable.push_back(a);  // slivers narrower than a swath: unworkable
  }
  if (plan.workable.empty()) {
    throw InvalidInput(field.source + ": no workable area is left inside the " + numText(plan.headland_width) +
                       " m headland the turns need");
  }
  const Geom workable = multiPolygon(geos, plan.workable);
  plan.coverage.workable_area = geos.area(workable.get());

  plan.decomposition_angle = options.ab_line ? options.ab_line->bearing : fewestSwathsAngle(geos, workable.get(), w, 0.0);
  const double a0 = plan.decomposition_angle;
  std::vector<AreaPolygon> rotatedParts;
  for (const auto& a : plan.workable) rotatedParts.push_back(rotated(a, -a0));
  const Geom region = multiPolygon(geos, rotatedParts);

  std::vector<Geom> rects;
  for (const Geom& cellRot : boustrophedonCells(geos, region.get())) {
    for (const GEOSGeometry* part : geos.polygons(cellRot.get())) {
      FieldCell cell;
      cell.polygon = rotated(toArea(geos, part), a0);
      const Geom cellGeom = geos.polygon(cell.polygon.outer, cell.polygon.holes);
      cell.swath_angle = options.ab_line ? options.ab_line->bearing : fewestSwathsAngle(geos, cellGeom.get(), w, a0);
      cell.first_swath = static_cast<int>(plan.swaths.size());
      // The cell in its swath frame: swaths along +x, stacked in y.
      const AreaPolygon local = rotated(cell.polygon, -cell.swath_angle);
      const Geom localGeom = geos.polygon(local.outer, local.holes);
      double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, vmin = xmin, vmax = -xmin;
      for (const auto& p : local.outer) {
        xmin = std::min(xmin, p.x());
        xmax = std::max(xmax, p.x());
        vmin = std::min(vmin, p.y());
        vmax = std::max(vmax, p.y());
      }
      std::vector<double> centres;
      if (options.ab_line) {
        const double c = std::cos(-cell.swath_angle), s = std::sin(-cell.swath_angle);
        const double vab = rotate(options.ab_line->point, c, s).y();
        const long kmin = static_cast<long>(std::floor((vmin - vab) / w + 0.5));
        const long kmax = static_cast<long>(std::ceil((vmax - vab) / w - 0.5));
        for (long k = kmin; k <= kmax; ++k) centres.push_back(vab + static_cast<double>(k) * w);
      } else {
        const int n = std::max(1, static_cast<int>(std::ceil((vmax - vmin) / w - 1e-9)));
        for (int k = 0; k < n; ++k) centres.push_back(vmin + w / 2 + k * w);
        // The last swath lies on the cell's far side, overlapping its neighbour, not beyond the cell.
        if (n == 1) centres.back() = 0.5 * (vmin + vmax);
        else centres.back() = std::min(centres.back(), vmax - w / 2);
      }
      const double c = std::cos(cell.swath_angle), s = std::sin(cell.swath_angle);
      int strip = 0;
      for (double v : centres) {
        const Geom line = geos.lineString({{xmin - 1.0, v}, {xmax + 1.0, v}});
        const Geom clipped = geos.own(GEOSIntersection_r(geos.handle(), localGeom.get(), line.get()));
        std::vector<std::pair<double, double>> segs;
        for (const GEOSGeometry* l : geos.lines(clipped.get())) {
          const auto pts = geos.points(l);
          if (pts.size() < 2) continue;
          const double x0 = std::min(pts.front().x(), pts.back().x()), x1 = std::max(pts.front().x(), pts.back().x());
          if (x1 - x0 >= std::max(options.min_swath_length, kEps)) segs.emplace_back(x0, x1);
        }
        if (segs.empty()) continue;
        std::sort(segs.begin(), segs.end());
        const bool forward = strip % 2 == 0;
        if (!forward) std::reverse(segs.begin(), segs.end());
        for (const auto& [x0, x1] : segs) {
          FieldSwath sw;
          sw.index = static_cast<int>(plan.swaths.size());
          sw.cell = static_cast<int>(plan.cells.size());
          sw.start = rotate(forward ? Eigen::Vector2d(x0, v) : Eigen::Vector2d(x1, v), c, s);
          sw.end = rotate(forward ? Eigen::Vector2d(x1, v) : Eigen::Vector2d(x0, v), c, s);
          plan.swaths.push_back(sw);
          const Ring corners{{x0, v - w / 2}, {x1, v - w / 2}, {x1, v + w / 2}, {x0, v + w / 2}};
          rects.push_back(geos.polygon(rotated(corners, cell.swath_angle), {}));
        }
        ++strip;
      }
      cell.swath_count = static_cast<int>(plan.swaths.size()) - cell.first_swath;
      plan.cells.push_back(std::move(cell));
    }
  }

  CoverageReport& cov = plan.coverage;
  if (!rects.empty()) {
    std::vector<const GEOSGeometry*> raw;
    double sum = 0.0;
    for (const auto& r : rects) {
      raw.push_back(r.get());
      sum += geos.area(r.get());
    }
    const Geom all = geos.collection(GEOS_GEOMETRYCOLLECTION, raw);
    const Geom unioned = geos.own(GEOSUnaryUnionPrec_r(geos.handle(), all.get(), kUnionGrid));
    const Geom worked = geos.own(GEOSIntersection_r(geos.handle(), unioned.get(), workable.get()));
    const double unionArea = geos.area(unioned.get());
    cov.worked_area = geos.area(worked.get());
    cov.overlap_area = std::max(0.0, sum - unionArea);
    cov.spill_area = std::max(0.0, unionArea - cov.worked_area);
  }
  cov.missed_area = std::max(0.0, cov.workable_area - cov.worked_area);
  return plan;
}

}  // namespace tractor_coop
