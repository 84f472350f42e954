#pragma once

// Internal to the planning sources: RAII over GEOS's reentrant C API (geos_c.h), so every geometry
// is freed and every call carries its own context (planning may run on several threads).

#define GEOS_USE_ONLY_R_API
#include <geos_c.h>

#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

namespace tractor_coop {
namespace planning_detail {

/// A closed ring of vertices (first != last; the closing vertex is implied).
using Ring = std::vector<Eigen::Vector2d>;

/// One GEOS context; geometries made through it are owned by GeosContext::Geom.
class GeosContext {
 public:
  struct Deleter {
    GEOSContextHandle_t ctx;
    void operator()(GEOSGeometry* g) const {
      if (g) GEOSGeom_destroy_r(ctx, g);
    }
  };
  using Geom = std::unique_ptr<GEOSGeometry, Deleter>;

  GeosContext();
  ~GeosContext();
  GeosContext(const GeosContext&) = delete;
  GeosContext& operator=(const GeosContext&) = delete;

  GEOSContextHandle_t handle() const { return ctx_; }
  /// Takes ownership of `g`; throws std::runtime_error (with GEOS's last message) when null.
  Geom own(GEOSGeometry* g) const;
  /// Last error GEOS reported through this context.
  const std::string& lastError() const { return last_error_; }

  Geom polygon(const Ring& outer, const std::vector<Ring>& holes) const;
  Geom rectangle(double xmin, double ymin, double xmax, double ymax) const;
  Geom lineString(const std::vector<Eigen::Vector2d>& pts) const;
  /// A GeometryCollection/MultiPolygon of clones of `parts` (parts stay owned by the caller).
  Geom collection(int type, const std::vector<const GEOSGeometry*>& parts) const;

  double area(const GEOSGeometry* g) const;
  /// The polygons of a Polygon / MultiPolygon / collection (empty ones skipped), not owned.
  std::vector<const GEOSGeometry*> polygons(const GEOSGeometry* g) const;
  /// The line strings of a (Multi)LineString / collection, not owned.
  std::vector<const GEOSGeometry*> lines(const GEOSGeometry* g) const;
  /// Vertices of a ring or line string (closing vertex of a ring dropped).
  std::vector<Eigen::Vector2d> points(const GEOSGeometry* ringOrLine) const;
  /// Exterior ring and holes of a polygon.
  Ring exterior(const GEOSGeometry* polygon) const;
  std::vector<Ring> holes(const GEOSGeometry* polygon) const;

 private:
  // The parts of type `single` of `g`, descending into `multi` and geometry collections.
  std::vector<const GEOSGeometry*> parts(const GEOSGeometry* g, int single, int multi) const;
  static void onMessage(const char* message, void* self);
  GEOSContextHandle_t ctx_;
  std::string last_error_;
};

}  // namespace planning_detail
}  // namespace tractor_coop
