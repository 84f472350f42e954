#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace tractor_coop {

/// A field boundary read from a file: one polygon with holes (obstacles), in local metres
/// (x east, y north when the file was geographic), validated with GEOS.
struct FieldBoundary {
  std::string source;                               ///< the file it came from
  std::vector<Eigen::Vector2d> outer;               ///< boundary ring, no closing vertex
  std::vector<std::vector<Eigen::Vector2d>> holes;  ///< obstacle rings, no closing vertex
  bool geographic = false;                          ///< true: converted from lon/lat at `datum_*`
  double datum_latitude_deg = 0.0;
  double datum_longitude_deg = 0.0;
};

/// Where lon/lat coordinates are projected to local metres (GeographicLib::LocalCartesian, ENU).
struct GeoDatum {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double altitude = 0.0;
};

/// Limits for reading field files; field files come from outside and are checked before GDAL
/// parses them.
struct FieldFileOptions {
  std::optional<GeoDatum> datum;                  ///< unset: the boundary's first vertex
  std::uintmax_t max_bytes = 16u * 1024u * 1024u;  ///< larger files are refused unread
  double max_datum_distance = 20000.0;  ///< m; farther vertices are refused (tangent-plane error)
};

/// True for the suffixes readFieldFile reads: .geojson .json .kml .gml .xml .wkt.
bool isFieldFileName(const std::string& path);

/// Reads one polygon with holes from GeoJSON, KML, GML (GDAL/OGR, only the driver the suffix
/// names) or WKT. Geographic coordinates (any CRS PROJ resolves) are converted to WGS84 and then
/// to local metres at the datum; a file without a CRS (WKT, GML without srsName) is in local
/// metres already. InvalidInput "<file>: <problem>" for a file that is too large, unreadable,
/// empty, not one polygon, in an unknown CRS, or whose rings are degenerate, self-intersecting
/// or have a hole outside the boundary.
FieldBoundary readFieldFile(const std::string& path, const FieldFileOptions& options = {});

/// Checks rings given in local metres as readFieldFile does (degenerate rings, self-intersection,
/// holes outside the boundary), naming `source` in the InvalidInput.
void validateFieldBoundary(const FieldBoundary& field);

/// Reads `gnss_input.datum` (latitude_deg, longitude_deg, altitude) from a datum YAML file
/// (config/field/datum.yaml).
GeoDatum geoDatumFromYamlFile(const std::string& file);

}  // namespace tractor_coop
