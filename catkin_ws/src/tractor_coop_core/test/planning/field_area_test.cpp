#include <gtest/gtest.h>

#include <dirent.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "tractor_coop_core/planning/FieldArea.hpp"
#include "tractor_coop_core/planning/FieldFile.hpp"
#include "tractor_coop_core/planning/FieldReport.hpp"
#include "tractor_coop_core/testing/ErrorOf.hpp"

using namespace tractor_coop;
using test_support::errorOf;

namespace {

const std::string kRepo = TRACTOR_COOP_REPO_DIR;

std::vector<std::string> fieldFilesIn(const std::string& dir) {
  std::vector<std::string> files;
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d)) {
      if (isFieldFileName(e->d_name)) files.push_back(dir + "/" + e->d_name);
    }
    closedir(d);
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Every swath once: within a cell no two swaths share ground (adjacent strips only touch), and
// no swath appears twice anywhere.
void expectEverySwathOnce(const FieldAreaPlan& plan) {
  for (std::size_t i = 0; i < plan.swaths.size(); ++i) {
    EXPECT_EQ(plan.swaths[i].index, static_cast<int>(i));
    EXPECT_GT(plan.swaths[i].length(), 0.0);
  }
  int counted = 0;
  for (const FieldCell& c : plan.cells) {
    counted += c.swath_count;
    const Eigen::Vector2d n(-std::sin(c.swath_angle), std::cos(c.swath_angle));
    const Eigen::Vector2d u(std::cos(c.swath_angle), std::sin(c.swath_angle));
    for (int a = c.first_swath; a < c.first_swath + c.swath_count; ++a) {
      for (int b = a + 1; b < c.first_swath + c.swath_count; ++b) {
        const FieldSwath& sa = plan.swaths[a];
        const FieldSwath& sb = plan.swaths[b];
        const double across = std::abs(n.dot(sb.start - sa.start));
        const double a0 = std::min(u.dot(sa.start), u.dot(sa.end)), a1 = std::max(u.dot(sa.start), u.dot(sa.end));
        const double b0 = std::min(u.dot(sb.start), u.dot(sb.end)), b1 = std::max(u.dot(sb.start), u.dot(sb.end));
        const bool sameStrip = across < 1e-6;
        if (sameStrip) {
          EXPECT_LE(std::min(a1, b1) - std::max(a0, b0), 1e-6) << "swaths " << a << " and " << b;
        } else {
          EXPECT_GE(across, 1e-6);
        }
      }
    }
  }
  EXPECT_EQ(counted, static_cast<int>(plan.swaths.size()));
}

}  // namespace

TEST(FieldArea, EveryShippedRealFieldPlansWithFullCoverage) {
  std::vector<std::string> files = fieldFilesIn(kRepo + "/config/fields/real");
  const auto synthetic = fieldFilesIn(kRepo + "/config/fields/synthetic");
  ASSERT_GE(files.size(), 4u);
  ASSERT_GE(synthetic.size(), 3u);
  files.insert(files.end(), synthetic.begin(), synthetic.end());
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    FieldAreaOptions options;
    FieldAreaPlan plan;
    ASSERT_NO_THROW(plan = planFieldArea(readFieldFile(file), options));
    const CoverageReport& c = plan.coverage;
    EXPECT_GT(c.workable_area, 0.0);
    EXPECT_LT(c.workable_area, c.field_area);
    EXPECT_GE(c.coverage(), 0.98) << "worked " << c.worked_area << " of " << c.workable_area;
    EXPECT_NEAR(c.missed_area, c.workable_area - c.worked_area, 1e-6 * c.workable_area);
    EXPECT_FALSE(plan.cells.empty());
    EXPECT_FALSE(plan.swaths.empty());
    expectEverySwathOnce(plan);
  }
}

TEST(FieldArea, HeadlandIsWhatTheCoveragePlannersTurnsNeed) {
  PlanOptions o;
  const double h = requiredHeadlandWidth(2.2, o);
  // The paper's field: 7 m headlands leave 1 m to spare for the adjacent and skip turns (docs/planning.md).
  EXPECT_GT(h, 4.0);
  EXPECT_LE(h, 7.0);
  o.boundary_margin = 0.5;
  EXPECT_NEAR(requiredHeadlandWidth(2.2, o), h + 0.5, 1e-9);
}

TEST(FieldArea, PoleHoleGetsAHeadlandAndSplitsTheCells) {
  const FieldBoundary f = readFieldFile(kRepo + "/config/fields/synthetic/pole_field.gml");
  ASSERT_EQ(f.holes.size(), 1u);
  const FieldAreaPlan plan = planFieldArea(f, {});
  const double h = plan.headland_width;
  // 200 x 80 field minus the inner headland ring, minus the pole's (2 + 2h)^2 square.
  const double inner = (200 - 2 * h) * (80 - 2 * h) - (2 + 2 * h) * (2 + 2 * h);
  EXPECT_NEAR(plan.coverage.workable_area, inner, 1e-6 * inner);
  EXPECT_EQ(plan.cells.size(), 4u);  // below, left of, right of and above the pole
  for (const auto& s : plan.swaths) {
    for (const auto& p : {s.start, s.end}) {
      const bool nearPole = std::abs(p.x() - 100) < 1 + h - 1e-6 && std::abs(p.y() - 40) < 1 + h - 1e-6;
      EXPECT_FALSE(nearPole) << "swath " << s.index << " ends inside the pole's headland";
    }
  }
}

TEST(FieldArea, AbLineAnchorsTheSwaths) {
  const FieldBoundary f = readFieldFile(kRepo + "/config/fields/synthetic/l_shape.wkt");
  FieldAreaOptions o;
  AbLine ab;
  ab.point = {0.0, 0.7};
  ab.bearing = 0.0;
  o.ab_line = ab;
  const FieldAreaPlan plan = planFieldArea(f, o);
  for (const auto& s : plan.swaths) {
    const double k = (s.start.y() - 0.7) / o.swath_width;
    EXPECT_NEAR(k, std::round(k), 1e-9) << "swath " << s.index;
    EXPECT_NEAR(s.start.y(), s.end.y(), 1e-9);
  }
  EXPECT_GE(plan.coverage.coverage(), 0.97);
}

TEST(FieldArea, GeographicFieldIsProjectedAtTheDatum) {
  FieldFileOptions o;
  o.datum = GeoDatum{51.7859704975047, 4.261999903178513, 0.0};
  const FieldBoundary f = readFieldFile(kRepo + "/config/fields/real/f2c_envelope.gml", o);
  EXPECT_TRUE(f.geographic);
  EXPECT_NEAR(f.outer.front().norm(), 0.0, 1e-6);  // the datum is the first vertex
  FieldAreaPlan plan = planFieldArea(f, {});
  EXPECT_NEAR(plan.coverage.field_area / 1e4, 17.2581, 0.01);  // the area the source file states
}

TEST(FieldFile, BadFilesAreRefusedNamingFileAndProblem) {
  const std::string dir = kRepo + "/catkin_ws/src/tractor_coop_core/test/data/fields/bad/";
  struct Case {
    std::string file, error;
  };
  const std::vector<Case> cases = {
      {"self_intersecting.wkt", "the boundary ring is invalid: self-intersection at (37.5, 37.5)"},
      {"empty.geojson", "is empty: it holds no polygon"},
      {"hole_outside.wkt", "hole 1 lies outside the boundary (or crosses it)"},
      {"unknown_crs.gml",
       "unknown CRS 'EPSG:999999': GDAL reports 'PROJ: proj_create_from_database: crs not found'"},
      // GDAL would read these coordinates as WGS84 lon/lat after its warning: refused instead.
      {"unknown_crs.geojson", "unknown CRS: GDAL reports 'PROJ: proj_create: crs not found'"},
      {"degenerate_ring.wkt", "the boundary ring is degenerate: it encloses 0 m^2"},
      {"open_ring.geojson", "a ring is not closed (its first and last vertices differ)"},
      {"line.geojson", "holds a Line String, not a Polygon (a field is one polygon with holes)"},
      {"two_polygons.wkt", "holds 2 polygons; a field file holds one (split it per field)"},
  };
  for (const auto& c : cases) {
    EXPECT_EQ(errorOf([&] { readFieldFile(dir + c.file); }), dir + c.file + ": " + c.error);
  }
  EXPECT_EQ(fieldFilesIn(dir).size(), cases.size()) << "every bad file has its case";
  FieldFileOptions small;
  small.max_bytes = 100;
  const std::string real = kRepo + "/config/fields/real/f2c_test_parcel.geojson";
  EXPECT_NE(errorOf([&] { readFieldFile(real, small); }).find("bytes, more than the 100 bytes a field file may have"),
            std::string::npos);
  EXPECT_EQ(errorOf([&] { readFieldFile(dir + "none.shp"); }),
            dir + "none.shp: unknown field file suffix '.shp' (read: .geojson .json .kml .gml .xml .wkt)");
  FieldFileOptions far;
  far.datum = GeoDatum{43.07351, 141.33832, 42.5};  // config/field/datum.yaml, Sapporo: not this parcel's
  EXPECT_NE(errorOf([&] { readFieldFile(real, far); }).find("m from the datum, more than 20000 m"), std::string::npos);
}

TEST(FieldFile, DatumIsReadFromTheShippedDatumFile) {
  const GeoDatum d = geoDatumFromYamlFile(kRepo + "/config/field/datum.yaml");
  EXPECT_DOUBLE_EQ(d.latitude_deg, 43.07351);
  EXPECT_DOUBLE_EQ(d.longitude_deg, 141.33832);
  EXPECT_DOUBLE_EQ(d.altitude, 42.5);
}

TEST(FieldFile, KmlLonLatAtTheShippedDatum) {
  FieldFileOptions o;
  o.datum = geoDatumFromYamlFile(kRepo + "/config/field/datum.yaml");
  const FieldBoundary f = readFieldFile(kRepo + "/config/fields/synthetic/notch_pole_field.kml", o);
  ASSERT_EQ(f.holes.size(), 1u);
  EXPECT_NEAR(f.outer.front().norm(), 0.0, 0.01);  // drawn from the datum's corner
  // 150 m x 100 m less a 30 m x 30 m notch and a 3 m x 3 m pole (vertices rounded to 1e-8 deg).
  const FieldAreaPlan plan = planFieldArea(f, {});
  EXPECT_NEAR(plan.coverage.field_area, 150 * 100 - 30 * 30 - 9, 0.005 * 14091);
}

TEST(FieldReport, ToolPrintsCoverageOrRefusesWithExitTwo) {
  std::ostringstream out, err;
  EXPECT_EQ(runFieldPlan({kRepo + "/config/fields/synthetic/pond_field.wkt"}, out, err), 0);
  EXPECT_NE(out.str().find("coverage: worked "), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("planning time: "), std::string::npos);
  EXPECT_EQ(err.str(), "");
  std::ostringstream out2, err2;
  const std::string bad = kRepo + "/catkin_ws/src/tractor_coop_core/test/data/fields/bad/hole_outside.wkt";
  EXPECT_EQ(runFieldPlan({bad}, out2, err2), 2);
  EXPECT_EQ(out2.str(), "") << "nothing is planned";
  EXPECT_EQ(err2.str().rfind("tractor_coop_plan: " + bad + ": hole 1 lies outside the boundary", 0), 0u) << err2.str();
  std::ostringstream out3, err3;
  EXPECT_EQ(runFieldPlan({bad, "--swath-width", "-1"}, out3, err3), 2);
  EXPECT_NE(err3.str().find("swath_width = -1"), std::string::npos) << err3.str();
}
