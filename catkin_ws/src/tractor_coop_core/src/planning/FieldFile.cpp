#include "tractor_coop_core/planning/FieldFile.hpp"

#include <GeographicLib/LocalCartesian.hpp>
#include <gdal_priv.h>
#include <ogr_geometry.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "GeosContext.hpp"
#include "NumberText.hpp"
#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/common/YamlRead.hpp"

namespace tractor_coop {
using planning_detail::GeosContext;
using planning_detail::numText;
using planning_detail::Ring;
namespace {

std::string lowerSuffix(const std::string& path) {
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || path.find('/', dot) != std::string::npos) return "";
  std::string s = path.substr(dot + 1);
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// The only GDAL drivers a suffix may open: a field file never reaches any other parser.
std::vector<const char*> driversFor(const std::string& suffix) {
  if (suffix == "geojson" || suffix == "json") return {"GeoJSON", nullptr};
  if (suffix == "kml") return {"KML", nullptr};  // expat reader; LIBKML could follow network links
  if (suffix == "gml" || suffix == "xml") return {"GML", nullptr};
  return {nullptr};
}

[[noreturn]] void fail(const std::string& file, const std::string& problem) { throw InvalidInput(file + ": " + problem); }

std::string pointText(double x, double y) {
  return "(" + numText(std::round(x * 1000) / 1000) + ", " + numText(std::round(y * 1000) / 1000) + ")";
}

// Collects CPL errors raised while GDAL reads, so the refusal can say what GDAL objected to.
struct CplCapture {
  std::string last;
  CplCapture() { CPLPushErrorHandlerEx(&CplCapture::handler, this); }
  ~CplCapture() { CPLPopErrorHandler(); }
  static void CPL_STDCALL handler(CPLErr e, CPLErrorNum, const char* msg) {
    auto* self = static_cast<CplCapture*>(CPLGetErrorHandlerUserData());
    if (self && msg && e >= CE_Warning) self->last = msg;
  }
};

struct RawPolygon {
  std::vector<std::vector<Eigen::Vector2d>> rings;  // closed as read (first == last expected)
  const OGRSpatialReference* srs = nullptr;
};

void collectPolygons(const std::string& file, const OGRGeometry* g, std::vector<std::unique_ptr<OGRGeometry>>& out) {
  if (!g || g->IsEmpty()) return;
  const OGRwkbGeometryType t = wkbFlatten(g->getGeometryType());
  if (t == wkbPolygon) {
    out.emplace_back(g->clone());
  } else if (t == wkbMultiPolygon || t == wkbGeometryCollection) {
    const auto* c = g->toGeometryCollection();
    for (int i = 0; i < c->getNumGeometries(); ++i) collectPolygons(file, c->getGeometryRef(i), out);
  } else {
    fail(file, std::string("holds a ") + OGRGeometryTypeToName(t) + ", not a Polygon (a field is one polygon with holes)");
  }
}

// The first srsName a GML file declares ("" when none): GDAL drops a CRS it cannot resolve, and
// the coordinates must then be refused, not taken for local metres.
std::string declaredGmlCrs(const std::string& file) {
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  const auto at = text.find("srsName=");
  if (at == std::string::npos || at + 9 >= text.size()) return "";
  const char quote = text[at + 8];
  const auto end = text.find(quote, at + 9);
  return end == std::string::npos ? text.substr(at + 9, 40) : text.substr(at + 9, end - at - 9);
}

std::vector<std::unique_ptr<OGRGeometry>> readGeometries(const std::string& file, const std::string& suffix) {
  std::vector<std::unique_ptr<OGRGeometry>> polys;
  if (suffix == "wkt") {
    std::ifstream in(file);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    if (!in && !in.eof()) fail(file, "cannot be read");
    if (text.find_first_not_of(" \t\r\n") == std::string::npos) fail(file, "is empty (no geometry)");
    OGRGeometry* g = nullptr;
    const char* p = text.c_str();
    if (OGRGeometryFactory::createFromWkt(&p, nullptr, &g) != OGRERR_NONE || !g) fail(file, "is not valid WKT");
    std::unique_ptr<OGRGeometry> owned(g);
    if (std::string(p).find_first_not_of(" \t\r\n") != std::string::npos) fail(file, "has text after the WKT geometry");
    collectPolygons(file, owned.get(), polys);
    return polys;
  }
  GDALAllRegister();
  const std::vector<const char*> drivers = driversFor(suffix);
  // GML: never write a .gfs schema next to someone else's file, never fetch remote schemas.
  const char* openOptions[] = {"WRITE_GFS=NO", "DOWNLOAD_SCHEMA=NO", nullptr};
  CplCapture capture;
  std::unique_ptr<GDALDataset> ds(static_cast<GDALDataset*>(GDALOpenEx(
      file.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, drivers.data(), suffix == "gml" || suffix == "xml" ? openOptions : nullptr,
      nullptr)));
  if (!ds) fail(file, "cannot be read as " + std::string(drivers.front()) + (capture.last.empty() ? "" : ": " + capture.last));
  for (OGRLayer* layer : ds->GetLayers()) {
    layer->ResetReading();
    for (auto& feature : *layer) {
      const OGRGeometry* g = feature->GetGeometryRef();
      if (!g) continue;
      const std::size_t before = polys.size();
      collectPolygons(file, g, polys);
      for (std::size_t i = before; i < polys.size(); ++i) {
        if (!polys[i]->getSpatialReference() && layer->GetSpatialRef()) polys[i]->assignSpatialReference(layer->GetSpatialRef());
      }
    }
  }
  // GDAL goes on after problems it only warns about (a CRS PROJ does not know is replaced by the
  // format's default, WGS84 for GeoJSON): a field file must read without any.
  if (!capture.last.empty()) {
    std::string lower = capture.last;
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (lower.find("non closed ring") != std::string::npos) fail(file, "a ring is not closed (its first and last vertices differ)");
    if (lower.find("crs") != std::string::npos) {
      const std::string declared = suffix == "gml" || suffix == "xml" ? declaredGmlCrs(file) : "";
      fail(file, "unknown CRS" + (declared.empty() ? "" : " '" + declared + "'") + ": GDAL reports '" + capture.last + "'");
    }
    fail(file, "GDAL reports '" + capture.last + "'");
  }
  return polys;
}

std::vector<Eigen::Vector2d> ringPoints(const OGRLinearRing* r) {
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < r->getNumPoints(); ++i) pts.emplace_back(r->getX(i), r->getY(i));
  return pts;
}

std::string ringName(std::size_t i) { return i == 0 ? "the boundary ring" : "hole " + std::to_string(i); }

// Drops the closing vertex and consecutive repeats; refuses open or degenerate rings.
Ring cleanRing(const std::string& file, std::size_t index, const std::vector<Eigen::Vector2d>& closed) {
  const std::string name = ringName(index);
  if (closed.size() < 2 || closed.front() != closed.back()) {
    fail(file, name + " is not closed (its first and last vertices differ)");
  }
  Ring ring;
  for (std::size_t i = 0; i + 1 < closed.size(); ++i) {
    if (!closed[i].allFinite()) fail(file, name + " has a non-finite coordinate");
    if (ring.empty() || ring.back() != closed[i]) ring.push_back(closed[i]);
  }
  while (ring.size() > 1 && ring.back() == ring.front()) ring.pop_back();
  if (ring.size() < 3) {
    fail(file, name + " is degenerate: " + std::to_string(ring.size()) + " distinct vertices, a ring needs 3");
  }
  return ring;
}

double ringArea(const Ring& r) {
  double a = 0.0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const auto& p = r[i];
    const auto& q = r[(i + 1) % r.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * a;
}

}  // namespace

bool isFieldFileName(const std::string& path) {
  const std::string s = lowerSuffix(path);
  return s == "wkt" || driversFor(s).front() != nullptr;
}

void validateFieldBoundary(const FieldBoundary& field) {
  const std::string& file = field.source;
  // Smallest ring area that is a ring and not a sliver of rounding (1 cm^2).
  constexpr double kMinRingArea = 1e-4;
  for (std::size_t i = 0; i <= field.holes.size(); ++i) {
    const Ring& r = i == 0 ? field.outer : field.holes[i - 1];
    if (r.size() < 3) fail(file, ringName(i) + " is degenerate: fewer than 3 vertices");
    const double a = std::abs(ringArea(r));
    if (!(a > kMinRingArea)) fail(file, ringName(i) + " is degenerate: it encloses " + numText(a) + " m^2");
  }
  GeosContext geos;
  const auto shell = geos.polygon(field.outer, {});
  char* reason = nullptr;
  GEOSGeometry* location = nullptr;
  auto checkValid = [&](const GEOSGeometry* g, const std::string& what) {
    const char valid = GEOSisValidDetail_r(geos.handle(), g, 0, &reason, &location);
    if (valid == 1) return;
    std::string why = reason ? reason : geos.lastError();
    std::string where;
    if (location) {
      double x = 0, y = 0;
      GEOSGeomGetX_r(geos.handle(), location, &x);
      GEOSGeomGetY_r(geos.handle(), location, &y);
      where = " at " + pointText(x, y);
      GEOSGeom_destroy_r(geos.handle(), location);
    }
    if (reason) GEOSFree_r(geos.handle(), reason);
    std::transform(why.begin(), why.end(), why.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    fail(file, what + " is invalid: " + why + where);
  };
  checkValid(shell.get(), ringName(0));
  for (std::size_t i = 0; i < field.holes.size(); ++i) {
    const auto hole = geos.polygon(field.holes[i], {});
    checkValid(hole.get(), ringName(i + 1));
    if (GEOSContains_r(geos.handle(), shell.get(), hole.get()) != 1) {
      fail(file, ringName(i + 1) + " lies outside the boundary (or crosses it)");
    }
  }
  const auto whole = geos.polygon(field.outer, field.holes);
  checkValid(whole.get(), "the field");
}

FieldBoundary readFieldFile(const std::string& path, const FieldFileOptions& options) {
  const std::string suffix = lowerSuffix(path);
  if (!isFieldFileName(path)) {
    fail(path, "unknown field file suffix '." + suffix + "' (read: .geojson .json .kml .gml .xml .wkt)");
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) fail(path, "is not a readable file");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) fail(path, "cannot be read: " + ec.message());
  if (size > options.max_bytes) {
    fail(path, "is " + std::to_string(size) + " bytes, more than the " + std::to_string(options.max_bytes) +
                   " bytes a field file may have");
  }
  const auto polys = readGeometries(path, suffix);
  if (polys.empty()) fail(path, "is empty: it holds no polygon");
  if (polys.size() > 1) {
    fail(path, "holds " + std::to_string(polys.size()) + " polygons; a field file holds one (split it per field)");
  }
  const OGRPolygon* poly = polys.front()->toPolygon();
  std::vector<std::vector<Eigen::Vector2d>> raw;
  raw.push_back(ringPoints(poly->getExteriorRing()));
  for (int i = 0; i < poly->getNumInteriorRings(); ++i) raw.push_back(ringPoints(poly->getInteriorRing(i)));

  FieldBoundary field;
  field.source = path;
  const OGRSpatialReference* srs = poly->getSpatialReference();
  if (srs && !srs->IsLocal()) {
    OGRSpatialReference wgs84;
    wgs84.importFromEPSG(4326);
    wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    CplCapture capture;
    std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(srs, &wgs84));
    const char* name = srs->GetName();
    if (!ct) fail(path, std::string("unknown CRS '") + (name ? name : "?") + "': no transformation to WGS84");
    for (auto& ring : raw) {
      for (auto& p : ring) {
        double x = p.x(), y = p.y();
        if (!ct->Transform(1, &x, &y) || !std::isfinite(x) || !std::isfinite(y) || std::abs(y) > 90.0 ||
            std::abs(x) > 180.0) {
          fail(path, "vertex " + pointText(p.x(), p.y()) + " is outside the range of its CRS");
        }
        p = {x, y};  // lon, lat
      }
    }
    field.geographic = true;
  } else if (!srs && (suffix == "gml" || suffix == "xml") && !declaredGmlCrs(path).empty()) {
    fail(path, "unknown CRS '" + declaredGmlCrs(path) + "': GDAL cannot resolve it");
  } else if (srs) {
    const double metres = srs->GetLinearUnits();
    if (std::abs(metres - 1.0) > 1e-9) fail(path, "local CRS in units of " + numText(metres) + " m; use metres");
  }
  for (std::size_t i = 0; i < raw.size(); ++i) {
    Ring r = cleanRing(path, i, raw[i]);
    (i == 0 ? field.outer : field.holes.emplace_back()) = std::move(r);
  }
  if (field.geographic) {
    const GeoDatum datum = options.datum.value_or(GeoDatum{field.outer.front().y(), field.outer.front().x(), 0.0});
    field.datum_latitude_deg = datum.latitude_deg;
    field.datum_longitude_deg = datum.longitude_deg;
    const GeographicLib::LocalCartesian local(datum.latitude_deg, datum.longitude_deg, datum.altitude);
    auto project = [&](Ring& ring) {
      for (auto& p : ring) {
        double x = 0, y = 0, z = 0;
        local.Forward(p.y(), p.x(), datum.altitude, x, y, z);
        if (std::hypot(x, y) > options.max_datum_distance) {
          fail(path, "vertex (lon " + numText(p.x()) + ", lat " + numText(p.y()) + ") lies " +
                         numText(std::round(std::hypot(x, y))) + " m from the datum, more than " +
                         numText(options.max_datum_distance) + " m");
        }
        p = {x, y};
      }
    };
    project(field.outer);
    for (auto& h : field.holes) project(h);
  }
  validateFieldBoundary(field);
  return field;
}

GeoDatum geoDatumFromYamlFile(const std::string& file) {
  const YamlReader root = YamlReader::fromFile(file);
  const YamlReader d = root.child("gnss_input").child("datum");
  GeoDatum g;
  g.latitude_deg = requireInRange(d.name("latitude_deg"), d.getDouble("latitude_deg"), -90.0, 90.0);
  g.longitude_deg = requireInRange(d.name("longitude_deg"), d.getDouble("longitude_deg"), -180.0, 180.0);
  g.altitude = requireInRange(d.name("altitude"), d.getDouble("altitude"), -1000.0, 10000.0);
  return g;
}

}  // namespace tractor_coop
