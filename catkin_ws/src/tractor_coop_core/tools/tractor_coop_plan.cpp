// tractor_coop_plan: plans a field from a config (field + planner maps), prints the plan and its
// turns, and draws it to a PNG (swaths, order numbers, routes, reversing legs dashed) so a person
// can check it by eye. Optionally writes the plan YAML that nodes load.
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "tractor_coop_core/common/CommandLine.hpp"
#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/common/YamlRead.hpp"
#include "tractor_coop_core/planning/CoveragePlanner.hpp"
#include "tractor_coop_core/planning/FieldReport.hpp"
#include "tractor_coop_core/planning/PlanYaml.hpp"

using namespace tractor_coop;

namespace {

const char* kUsage =
    "usage: tractor_coop_plan CONFIG.yaml [--single] [--order adjacent|skip] [--skip K]\n"
    "                         [--turn-type auto|u_turn|forward] [--png FILE] [--yaml FILE]\n"
    "  Plans the field of CONFIG (maps `field` and `planner`) for the two-tractor formation\n"
    "  (or one tractor with --single), prints the order and every turn type's length and\n"
    "  duration, and writes a PNG of the plan (default plan.png).\n";

struct Args {
  std::string config;
  bool single = false;
  std::string order, turn_type, png = "plan.png", yaml;
  int skip = -1;
};

Args parseArgs(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    const auto value = [&](const std::string& name) -> std::string {
      if (i + 1 >= argc) failInput(name, "<missing>", "needs a value");
      return argv[++i];
    };
    if (s == "--single") {
      a.single = true;
    } else if (s == "--order") {
      a.order = value(s);
    } else if (s == "--skip") {
      a.skip = static_cast<int>(parseUnsignedArg("--skip", value(s), PlanOptions::kMaxSkip));
    } else if (s == "--turn-type") {
      a.turn_type = value(s);
    } else if (s == "--png") {
      a.png = value(s);
    } else if (s == "--yaml") {
      a.yaml = value(s);
    } else if (s == "-h" || s == "--help") {
      std::cout << kUsage;
      std::exit(0);
    } else if (!s.empty() && s[0] == '-') {
      failInput("option", s, "is unknown");
    } else if (a.config.empty()) {
      a.config = s;
    } else {
      failInput("argument", s, "is extra (one config file)");
    }
  }
  if (a.config.empty()) failInput("CONFIG.yaml", "<missing>", "is required");
  return a;
}

std::string fmt(double v, int decimals = 2) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

// ---- drawing ---------------------------------------------------------------------------------

struct View {
  double scale = 10.0, xmin = 0.0, ymax = 0.0, left = 40.0, top = 70.0;
  double px(double x) const { return left + (x - xmin) * scale; }
  double py(double y) const { return top + (ymax - y) * scale; }
};

void setRgb(cairo_t* cr, unsigned rgb, double alpha = 1.0) {
  cairo_set_source_rgba(cr, ((rgb >> 16) & 0xff) / 255.0, ((rgb >> 8) & 0xff) / 255.0, (rgb & 0xff) / 255.0, alpha);
}

void text(cairo_t* cr, double x, double y, const std::string& s, double size, bool centred = false, bool bold = false) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_move_to(cr, centred ? x - e.width / 2 - e.x_bearing : x, centred ? y - e.height / 2 - e.y_bearing : y);
  cairo_show_text(cr, s.c_str());
}

void drawPlan(const Plan& plan, const std::string& title, const std::vector<std::string>& notes, const std::string& file) {
  const Field& f = plan.field;
  double xmin = 1e18, xmax = -1e18, ymin = 1e18, ymax = -1e18;
  const auto grow = [&](double x, double y) {
    xmin = std::min(xmin, x);
    xmax = std::max(xmax, x);
    ymin = std::min(ymin, y);
    ymax = std::max(ymax, y);
  };
  for (const auto& v : f.boundary()) grow(v.x(), v.y());
  for (const auto& p : plan.start_poses) grow(p.x, p.y);
  for (const auto& r : plan.routes) {
    for (const auto& s : r.segments) {
      for (const auto& p : s.points) grow(p.x, p.y);
    }
  }
  xmin -= 2.0;
  xmax += 2.0;
  ymin -= 2.0;
  ymax += 2.0;
  View v;
  v.scale = std::min(1500.0 / (xmax - xmin), 900.0 / (ymax - ymin));
  v.xmin = xmin;
  v.ymax = ymax;
  const int width = static_cast<int>(v.left * 2 + (xmax - xmin) * v.scale);
  const int legendHeight = 30 + 18 * static_cast<int>(notes.size());
  const int height = static_cast<int>(v.top + (ymax - ymin) * v.scale + legendHeight + 20);
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, std::max(width, 900), height);
  cairo_t* cr = cairo_create(surface);
  setRgb(cr, 0xffffff);
  cairo_paint(cr);

  // Field and headland: the whole field pale, the worked strips drawn over it.
  cairo_new_path(cr);
  for (const auto& p : f.boundary()) cairo_line_to(cr, v.px(p.x()), v.py(p.y()));
  cairo_close_path(cr);
  setRgb(cr, 0xf3ead2);
  cairo_fill_preserve(cr);
  setRgb(cr, 0x5a4a2a);
  cairo_set_line_width(cr, 2.0);
  cairo_stroke(cr);

  const Eigen::Vector2d axis = f.rowAxis();
  const Eigen::Vector2d across(-axis.y(), axis.x());
  const double hw = 0.5 * f.spec().swath_width;
  std::map<int, std::string> owner;
  for (const auto& r : plan.routes) {
    for (const auto& s : r.segments) {
      if (s.kind == Segment::Kind::Pass) owner[s.swath] = r.tractor_id;
    }
  }
  for (const auto& s : f.swaths()) {
    const Eigen::Vector2d c[4] = {s.start - hw * across, s.end - hw * across, s.end + hw * across, s.start + hw * across};
    cairo_new_path(cr);
    for (const auto& p : c) cairo_line_to(cr, v.px(p.x()), v.py(p.y()));
    cairo_close_path(cr);
    const std::string& id = owner[s.index];
    setRgb(cr, id == "rt2" ? 0xd6e4f5 : (plan.formation ? 0xf6d8d5 : 0xdde8d0));
    cairo_fill_preserve(cr);
    setRgb(cr, 0xa09070);
    cairo_set_line_width(cr, 0.6);
    cairo_stroke(cr);
    // Swath index (1-based) just inside the row start.
    const Eigen::Vector2d lp = s.start + 1.2 * axis;
    setRgb(cr, 0x7a6a4a);
    text(cr, v.px(lp.x()), v.py(lp.y()), std::to_string(s.index + 1), std::max(7.0, std::min(11.0, 0.8 * hw * 2 * v.scale)), true);
  }

  // Routes: passes thin, turns thicker; reversing legs dashed.
  const std::map<std::string, unsigned> colour{{"rt1", 0xc0392b}, {"rt2", 0x1f5fbf}};
  for (const auto& r : plan.routes) {
    const unsigned col = colour.count(r.tractor_id) ? colour.at(r.tractor_id) : 0x333333;
    for (const auto& s : r.segments) {
      // One stroke per run of constant direction, so the dash pattern runs along the whole leg.
      std::size_t begin = 0;
      while (begin + 1 < s.points.size()) {
        const Direction dir = s.points[begin + 1].direction;
        std::size_t end = begin + 1;
        while (end + 1 < s.points.size() && s.points[end + 1].direction == dir) ++end;
        const bool reverse = dir == Direction::Reverse;
        setRgb(cr, col, s.kind == Segment::Kind::Pass ? 0.55 : 0.95);
        cairo_set_line_width(cr, s.kind == Segment::Kind::Pass ? 1.2 : (reverse ? 2.6 : 1.8));
        const double dash[2] = {5.0, 3.0};
        cairo_set_dash(cr, dash, reverse ? 2 : 0, 0.0);
        cairo_new_path(cr);
        for (std::size_t i = begin; i <= end; ++i) cairo_line_to(cr, v.px(s.points[i].x), v.py(s.points[i].y));
        cairo_stroke(cr);
        begin = end;
      }
    }
    cairo_set_dash(cr, nullptr, 0, 0.0);
  }

  // Order numbers: the n-th pass worked, at the middle of its strip (both swaths in a formation),
  // with an arrow for the driving direction.
  const TractorRoute& lead = plan.routes.front();
  int n = 0;
  for (std::size_t si = 0; si < lead.segments.size(); ++si) {
    const Segment& s = lead.segments[si];
    if (s.kind != Segment::Kind::Pass) continue;
    ++n;
    Eigen::Vector2d a(s.points.front().x, s.points.front().y), b(s.points.back().x, s.points.back().y);
    if (plan.formation) {
      a -= hw * across;
      b -= hw * across;
    }
    const Eigen::Vector2d mid = 0.5 * (a + b);
    const Eigen::Vector2d dir = (b - a).normalized();
    const double r = std::max(8.0, std::min(14.0, (plan.formation ? 2 : 1) * hw * v.scale));
    setRgb(cr, 0xffffff);
    cairo_arc(cr, v.px(mid.x()), v.py(mid.y()), r, 0, 2 * M_PI);
    cairo_fill_preserve(cr);
    setRgb(cr, 0x222222);
    cairo_set_line_width(cr, 1.2);
    cairo_stroke(cr);
    text(cr, v.px(mid.x()), v.py(mid.y()), std::to_string(n), r * 1.1, true, true);
    const Eigen::Vector2d tip = mid + (r / v.scale + 6.0) * dir;
    const Eigen::Vector2d tail = mid + (r / v.scale + 1.0) * dir;
    cairo_move_to(cr, v.px(tail.x()), v.py(tail.y()));
    cairo_line_to(cr, v.px(tip.x()), v.py(tip.y()));
    cairo_stroke(cr);
    const double ang = std::atan2(-dir.y(), dir.x());
    cairo_move_to(cr, v.px(tip.x()), v.py(tip.y()));
    cairo_line_to(cr, v.px(tip.x()) - 7 * std::cos(ang - 0.45), v.py(tip.y()) - 7 * std::sin(ang - 0.45));
    cairo_line_to(cr, v.px(tip.x()) - 7 * std::cos(ang + 0.45), v.py(tip.y()) - 7 * std::sin(ang + 0.45));
    cairo_close_path(cr);
    cairo_fill(cr);
  }

  // Start poses.
  for (std::size_t i = 0; i < plan.start_poses.size() && i < plan.routes.size(); ++i) {
    const Pose2& p = plan.start_poses[i];
    const unsigned col = colour.count(plan.routes[i].tractor_id) ? colour.at(plan.routes[i].tractor_id) : 0x333333;
    setRgb(cr, col);
    const double x = v.px(p.x), y = v.py(p.y), a = -p.yaw;
    cairo_move_to(cr, x + 9 * std::cos(a), y + 9 * std::sin(a));
    cairo_line_to(cr, x + 6 * std::cos(a + 2.4), y + 6 * std::sin(a + 2.4));
    cairo_line_to(cr, x + 6 * std::cos(a - 2.4), y + 6 * std::sin(a - 2.4));
    cairo_close_path(cr);
    cairo_fill(cr);
    text(cr, x - 8, y - 9, plan.routes[i].tractor_id + " start", 11);
  }

  setRgb(cr, 0x111111);
  text(cr, v.left, 26, title, 17, false, true);
  text(cr, v.left, 50,
       "map frame: x right, y up; circles: order of passes, arrows: driving direction; numbers at row starts: swaths; "
       "dashed: reversing; scale " + fmt(v.scale, 1) + " px/m",
       12);
  double y = v.top + (ymax - ymin) * v.scale + 28;
  for (const auto& line : notes) {
    text(cr, v.left, y, line, 12);
    y += 18;
  }
  cairo_destroy(cr);
  const cairo_status_t st = cairo_surface_write_to_png(surface, file.c_str());
  cairo_surface_destroy(surface);
  if (st != CAIRO_STATUS_SUCCESS) failInput("--png", file, std::string("cannot be written: ") + cairo_status_to_string(st));
}

}  // namespace

int main(int argc, char** argv) {
  // A GeoJSON/KML/GML/WKT field file: the real-field planner (headland, cells, swaths, coverage).
  if (argc > 1 && isFieldFileName(argv[1])) return runFieldPlan({argv + 1, argv + argc}, std::cout, std::cerr);
  try {
    const Args args = parseArgs(argc, argv);
    // The whole load and plan reads the config: an error names the file.
    const auto [field, options, plan] = readConfigFile(args.config, [&] {
      const YamlReader cfg = YamlReader::fromFile(args.config);
      cfg.rejectUnknownKeys({"field", "planner"});
      Field f = Field::fromYaml(cfg.child("field"));
      YAML::Node plannerNode = cfg.has("planner") ? YAML::Clone(cfg.node()["planner"]) : YAML::Node(YAML::NodeType::Map);
      if (!args.order.empty()) plannerNode["order"] = args.order;
      if (args.skip >= 0) plannerNode["skip"] = args.skip;
      if (!args.turn_type.empty()) plannerNode["turn_type"] = args.turn_type;
      PlanOptions o = PlanOptions::fromYaml(YamlReader(plannerNode, "planner"));
      Plan p = args.single ? planSingle(f, o) : planFormation(f, o);
      return std::make_tuple(std::move(f), std::move(o), std::move(p));
    });

    const FieldSpec& fs = field.spec();
    std::cout << "field: " << (fs.shape == FieldSpec::Shape::Rectangle ? "rectangle" : "polygon") << ", "
              << field.swaths().size() << " swaths of " << fs.swath_width << " m, headland " << fs.headland_depth
              << " m, unworked width " << fmt(field.unworkedWidth()) << " m\n";
    const std::string orderText =
        options.order == PlanOptions::Order::Adjacent ? "adjacent" : "skip-" + std::to_string(options.skip);
    std::cout << (plan.formation ? "formation" : "single tractor") << " plan, " << orderText << " order ("
              << (plan.formation ? "formation passes" : "swaths") << ", 1-based):";
    for (int p : oneBased(plan.order.passes)) std::cout << ' ' << p;
    std::cout << "\n";
    for (const auto& j : plan.order.narrow_jumps) {
      std::cout << "  narrow jump: " << j.from + 1 << " -> " << j.to + 1 << " (" << j.width() << " passes, skip "
                << options.skip << " needs " << options.skip + 1 << ")\n";
    }
    double totalTime = 0.0;
    for (std::size_t r = 0; r < plan.routes.size(); ++r) {
      const TractorRoute& route = plan.routes[r];
      double work = 0.0, turn = 0.0;
      int passes = 0;
      for (const auto& s : route.segments) {
        if (s.kind == Segment::Kind::Pass) {
          work += s.length();
          ++passes;
        } else {
          turn += s.length();
        }
      }
      const double t = work / options.workSpeed() + turn / options.turnSpeed();
      totalTime = std::max(totalTime, t);
      std::cout << route.tractor_id << ": " << passes << " passes, swaths (1-based):";
      for (const auto& s : route.segments) {
        if (s.kind == Segment::Kind::Pass) std::cout << ' ' << s.swath + 1;
      }
      std::cout << "\n  worked " << fmt(work, 1) << " m, turning " << fmt(turn, 1) << " m; driving time "
                << fmt(t / 60.0, 1) << " min at " << options.work_speed_kmh << " / " << options.turn_speed_kmh
                << " km/h (no waiting); starts at (" << fmt(plan.start_poses[r].x) << ", " << fmt(plan.start_poses[r].y)
                << ")\n";
    }
    // One line per kind of turn: type and |w|.
    std::map<std::tuple<std::string, long>, std::vector<const TurnSummary*>> kinds;
    for (const auto& t : plan.turns) kinds[{turnTypeName(t.type), std::lround(std::abs(t.spacing) * 1000)}].push_back(&t);
    std::vector<std::string> notes;
    std::cout << "turns (type, spacing w: count, length, duration at " << options.turn_speed_kmh
              << " km/h, reversing, headland needed):\n";
    for (const auto& [key, list] : kinds) {
      // Lengths vary where row ends are staggered (polygons): give the range.
      double depth = 0.0, lmin = 1e18, lmax = 0.0, dmin = 1e18, dmax = 0.0, rev = 0.0;
      for (const auto* x : list) {
        depth = std::max(depth, x->required_headland_depth);
        lmin = std::min(lmin, x->length);
        lmax = std::max(lmax, x->length);
        dmin = std::min(dmin, x->duration);
        dmax = std::max(dmax, x->duration);
        rev = std::max(rev, x->reverse_length);
      }
      const auto range = [](double a, double b, int d) { return b - a < 0.005 ? fmt(a, d) : fmt(a, d) + "-" + fmt(b, d); };
      const std::string line = "  " + std::get<0>(key) + ", w = " + fmt(std::abs(list.front()->spacing), 1) + " m: " +
                               std::to_string(list.size()) + " x, " + range(lmin, lmax, 2) + " m, " +
                               range(dmin, dmax, 1) + " s, reversing " + fmt(rev, 1) + " m, headland needed " +
                               fmt(depth) + " m";
      std::cout << line << "\n";
      notes.push_back(line.substr(2));
    }
    std::cout << "headland: needs " << fmt(plan.required_headland_depth) << " m, has " << fs.headland_depth
              << " m; turns reach " << fmt(std::max(0.0, plan.side_overshoot)) << " m beyond the field's sides\n";
    std::cout << "driving time of the slower tractor without waiting: " << fmt(totalTime / 60.0, 1) << " min\n";

    const std::string title = args.config.substr(args.config.find_last_of('/') + 1) + ": " +
                              (plan.formation ? "two-tractor formation (rt1 red, rt2 blue)" : "single tractor") + ", " +
                              orderText + " order";
    notes.push_back("headland needed " + fmt(plan.required_headland_depth) + " m of " + fmt(fs.headland_depth) +
                    " m; turn speed " + fmt(options.turn_speed_kmh) + " km/h, work speed " + fmt(options.work_speed_kmh) +
                    " km/h, r = " + fmt(options.min_turn_radius, 1) + " m");
    drawPlan(plan, title, notes, args.png);
    std::cout << "wrote " << args.png << "\n";
    if (!args.yaml.empty()) {
      std::ofstream out(args.yaml);
      out << planToYaml(plan);
      if (!out) failInput("--yaml", args.yaml, "cannot be written");
      std::cout << "wrote " << args.yaml << "\n";
    }
    return 0;
  } catch (const InvalidInput& e) {
    std::cerr << "tractor_coop_plan: " << e.what() << "\n" << kUsage;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "tractor_coop_plan: error: " << e.what() << "\n";
    return 2;
  }
}
