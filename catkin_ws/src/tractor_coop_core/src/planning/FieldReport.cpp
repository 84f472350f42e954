#include "tractor_coop_core/planning/FieldReport.hpp"

#include <cmath>
#include <ctime>
#include <iomanip>
#include <sstream>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {
namespace {

constexpr const char* kFieldUsage =
    "usage: tractor_coop_plan FIELD.(geojson|json|kml|gml|xml|wkt) [--swath-width M] [--datum DATUM.yaml]\n"
    "                         [--ab-line X,Y,BEARING_DEG]\n";

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

double parseNumber(const std::string& name, const std::string& text) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    failInput(name, text, "is not a number");
  }
  if (used != text.size()) failInput(name, text, "is not a number");
  return requireFinite(name, v);
}

}  // namespace

void printFieldAreaPlan(const FieldAreaPlan& plan, std::ostream& out) {
  const CoverageReport& c = plan.coverage;
  out << "field: " << plan.boundary.source << ", " << plan.boundary.outer.size() << " boundary vertices, "
      << plan.boundary.holes.size() << " holes, " << fixed(c.field_area / 1e4, 3) << " ha";
  if (plan.boundary.geographic) {
    out << " (lon/lat, datum lat " << fixed(plan.boundary.datum_latitude_deg, 7) << ", lon "
        << fixed(plan.boundary.datum_longitude_deg, 7) << ")";
  }
  out << "\nheadland: " << fixed(plan.headland_width, 2) << " m inward from the boundary and around each hole; workable "
      << fixed(c.workable_area / 1e4, 3) << " ha in " << plan.workable.size() << " part(s)\n";
  out << "cells: " << plan.cells.size() << " (boustrophedon, sweep at " << fixed(plan.decomposition_angle * 180 / M_PI, 1)
      << " deg)\n";
  for (std::size_t i = 0; i < plan.cells.size(); ++i) {
    const FieldCell& cell = plan.cells[i];
    double len = 0.0;
    for (int k = 0; k < cell.swath_count; ++k) len += plan.swaths[cell.first_swath + k].length();
    out << "  cell " << i + 1 << ": " << cell.swath_count << " swaths at " << fixed(cell.swath_angle * 180 / M_PI, 1)
        << " deg, " << fixed(len, 1) << " m worked\n";
  }
  double total = 0.0;
  for (const auto& s : plan.swaths) total += s.length();
  out << "swaths: " << plan.swaths.size() << ", " << fixed(total, 1) << " m worked\n";
  out << "coverage: worked " << fixed(c.worked_area, 1) << " m^2 of " << fixed(c.workable_area, 1) << " m^2 workable ("
      << fixed(100.0 * c.coverage(), 2) << " %), missed " << fixed(c.missed_area, 1) << " m^2, overlap "
      << fixed(c.overlap_area, 1) << " m^2, in the headland " << fixed(c.spill_area, 1) << " m^2\n";
}

int runFieldPlan(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  try {
    if (args.empty()) failInput("FIELD", "<missing>", "a field file is needed");
    FieldFileOptions fileOptions;
    FieldAreaOptions options;
    for (std::size_t i = 1; i < args.size(); ++i) {
      const std::string& a = args[i];
      auto value = [&]() -> const std::string& {
        if (i + 1 >= args.size()) failInput(a, "<missing>", "needs a value");
        return args[++i];
      };
      if (a == "--swath-width") {
        options.swath_width = parseNumber(a, value());
      } else if (a == "--datum") {
        fileOptions.datum = geoDatumFromYamlFile(value());
      } else if (a == "--ab-line") {
        const std::string v = value();
        std::vector<std::string> parts;
        std::stringstream ss(v);
        for (std::string p; std::getline(ss, p, ',');) parts.push_back(p);
        if (parts.size() != 3) failInput(a, v, "needs X,Y,BEARING_DEG");
        AbLine ab;
        ab.point = {parseNumber(a + " x", parts[0]), parseNumber(a + " y", parts[1])};
        ab.bearing = requireInRange(a + " bearing", parseNumber(a + " bearing", parts[2]), -360.0, 360.0) * M_PI / 180.0;
        options.ab_line = ab;
      } else {
        failInput("argument", a, "is unknown");
      }
    }
    options.validate();  // a bad option is refused before the file is read
    const std::clock_t t0 = std::clock();
    const FieldBoundary field = readFieldFile(args[0], fileOptions);
    const FieldAreaPlan plan = planFieldArea(field, options);
    const double cpu = static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC;
    printFieldAreaPlan(plan, out);
    out << "planning time: " << fixed(cpu * 1000.0, 1) << " ms CPU (read, validate, headland, cells, swaths, coverage)\n";
    return 0;
  } catch (const InvalidInput& e) {
    err << "tractor_coop_plan: " << e.what() << "\n" << kFieldUsage;
    return 2;
  }
}

}  // namespace tractor_coop
