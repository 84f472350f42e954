#include "GeosContext.hpp"

#include <stdexcept>

namespace tractor_coop {
namespace planning_detail {

GeosContext::GeosContext() : ctx_(GEOS_init_r()) {
  if (!ctx_) throw std::runtime_error("GEOS context could not be created");
  GEOSContext_setErrorMessageHandler_r(ctx_, &GeosContext::onMessage, this);
}

GeosContext::~GeosContext() { GEOS_finish_r(ctx_); }

void GeosContext::onMessage(const char* message, void* self) {
  static_cast<GeosContext*>(self)->last_error_ = message ? message : "";
}

GeosContext::Geom GeosContext::own(GEOSGeometry* g) const {
  if (!g) throw std::runtime_error("GEOS operation failed: " + last_error_);
  return Geom(g, Deleter{ctx_});
}

namespace {
GEOSGeometry* makeRing(GEOSContextHandle_t ctx, const Ring& ring) {
  const unsigned n = static_cast<unsigned>(ring.size());
  GEOSCoordSequence* seq = GEOSCoordSeq_create_r(ctx, n + 1, 2);
  for (unsigned i = 0; i <= n; ++i) {
    const Eigen::Vector2d& p = ring[i % n];
    GEOSCoordSeq_setXY_r(ctx, seq, i, p.x(), p.y());
  }
  return GEOSGeom_createLinearRing_r(ctx, seq);
}
}  // namespace

GeosContext::Geom GeosContext::polygon(const Ring& outer, const std::vector<Ring>& holes) const {
  if (outer.size() < 3) throw std::runtime_error("a polygon ring needs 3 vertices");
  GEOSGeometry* shell = makeRing(ctx_, outer);
  std::vector<GEOSGeometry*> hs;
  for (const Ring& h : holes) hs.push_back(makeRing(ctx_, h));
  return own(GEOSGeom_createPolygon_r(ctx_, shell, hs.empty() ? nullptr : hs.data(), static_cast<unsigned>(hs.size())));
}

GeosContext::Geom GeosContext::rectangle(double xmin, double ymin, double xmax, double ymax) const {
  return own(GEOSGeom_createRectangle_r(ctx_, xmin, ymin, xmax, ymax));
}

GeosContext::Geom GeosContext::lineString(const std::vector<Eigen::Vector2d>& pts) const {
  GEOSCoordSequence* seq = GEOSCoordSeq_create_r(ctx_, static_cast<unsigned>(pts.size()), 2);
  for (unsigned i = 0; i < pts.size(); ++i) GEOSCoordSeq_setXY_r(ctx_, seq, i, pts[i].x(), pts[i].y());
  return own(GEOSGeom_createLineString_r(ctx_, seq));
}

GeosContext::Geom GeosContext::collection(int type, const std::vector<const GEOSGeometry*>& parts) const {
  std::vector<GEOSGeometry*> clones;
  clones.reserve(parts.size());
  for (const GEOSGeometry* p : parts) clones.push_back(GEOSGeom_clone_r(ctx_, p));
  return own(GEOSGeom_createCollection_r(ctx_, type, clones.empty() ? nullptr : clones.data(),
                                         static_cast<unsigned>(clones.size())));
}

double GeosContext::area(const GEOSGeometry* g) const {
  double a = 0.0;
  if (!GEOSArea_r(ctx_, g, &a)) throw std::runtime_error("GEOS area failed: " + last_error_);
  return a;
}

std::vector<const GEOSGeometry*> GeosContext::parts(const GEOSGeometry* g, int single, int multi) const {
  std::vector<const GEOSGeometry*> out;
  if (GEOSisEmpty_r(ctx_, g) == 1) return out;
  const int type = GEOSGeomTypeId_r(ctx_, g);
  if (type == single) {
    out.push_back(g);
  } else if (type == multi || type == GEOS_GEOMETRYCOLLECTION) {
    const int n = GEOSGetNumGeometries_r(ctx_, g);
    for (int i = 0; i < n; ++i) {
      for (const GEOSGeometry* p : parts(GEOSGetGeometryN_r(ctx_, g, i), single, multi)) out.push_back(p);
    }
  }
  return out;
}

std::vector<const GEOSGeometry*> GeosContext::polygons(const GEOSGeometry* g) const {
  return parts(g, GEOS_POLYGON, GEOS_MULTIPOLYGON);
}

std::vector<const GEOSGeometry*> GeosContext::lines(const GEOSGeometry* g) const {
  return parts(g, GEOS_LINESTRING, GEOS_MULTILINESTRING);
}

std::vector<Eigen::Vector2d> GeosContext::points(const GEOSGeometry* ringOrLine) const {
  const GEOSCoordSequence* seq = GEOSGeom_getCoordSeq_r(ctx_, ringOrLine);
  unsigned n = 0;
  GEOSCoordSeq_getSize_r(ctx_, seq, &n);
  std::vector<Eigen::Vector2d> pts(n);
  for (unsigned i = 0; i < n; ++i) GEOSCoordSeq_getXY_r(ctx_, seq, i, &pts[i].x(), &pts[i].y());
  if (GEOSGeomTypeId_r(ctx_, ringOrLine) == GEOS_LINEARRING && n > 1) pts.pop_back();
  return pts;
}

Ring GeosContext::exterior(const GEOSGeometry* polygon) const { return points(GEOSGetExteriorRing_r(ctx_, polygon)); }

std::vector<Ring> GeosContext::holes(const GEOSGeometry* polygon) const {
  std::vector<Ring> out;
  const int n = GEOSGetNumInteriorRings_r(ctx_, polygon);
  for (int i = 0; i < n; ++i) out.push_back(points(GEOSGetInteriorRingN_r(ctx_, polygon, i)));
  return out;
}

}  // namespace planning_detail
}  // namespace tractor_coop
