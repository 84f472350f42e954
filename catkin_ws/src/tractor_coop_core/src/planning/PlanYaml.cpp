#include "tractor_coop_core/planning/PlanYaml.hpp"

#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <limits>

#include "tractor_coop_core/common/Validate.hpp"
#include "NumberText.hpp"

namespace tractor_coop {
using planning_detail::numText;
namespace {

constexpr int kFormatVersion = 1;

std::string num(double v) {
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  return numText(v);
}

// A double-quoted YAML string (quotes and backslashes escaped).
std::string quoted(const std::string& text) {
  std::string q = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

std::vector<std::string> poseNode(const Pose2& p) { return {num(p.x), num(p.y), num(p.yaw)}; }

// A YAML sequence element as a reader named "<parent>[i]".
YamlReader item(const YamlReader& parent, const std::string& key, std::size_t i) {
  return YamlReader(parent.node()[key][i], parent.name(key) + "[" + std::to_string(i) + "]");
}

std::size_t listSize(const YamlReader& r, const std::string& key) {
  if (!r.has(key)) failInput(r.name(key), "<missing>", "is required");
  const YAML::Node n = r.node()[key];
  if (!n.IsSequence()) failInput(r.name(key), "<not a list>", "must be a list");
  return n.size();
}

// Plan columns hold thousands of values: iterate the sequence (linear) instead of indexing it,
// which yaml-cpp makes quadratic through YamlReader::getDoubles.
template <typename T>
std::vector<T> column(const YamlReader& r, const std::string& key, const char* what) {
  listSize(r, key);
  const YAML::Node& parent = r.node();
  const YAML::Node n = parent[key];
  std::vector<T> out;
  out.reserve(n.size());
  std::size_t i = 0;
  for (YAML::const_iterator it = n.begin(); it != n.end(); ++it, ++i) {
    try {
      out.push_back(it->as<T>());
    } catch (const YAML::Exception&) {
      failInput(r.name(key) + "[" + std::to_string(i) + "]", it->IsScalar() ? it->Scalar() : "<not a scalar>", what);
    }
    if constexpr (std::is_floating_point_v<T>) requireFinite(r.name(key) + "[" + std::to_string(i) + "]", out.back());
  }
  return out;
}

std::vector<int> intList(const YamlReader& r, const std::string& key) { return column<int>(r, key, "must be an integer"); }

std::vector<double> doubleList(const YamlReader& r, const std::string& key) {
  return column<double>(r, key, "must be a number");
}

// Like getDouble, but +-inf is allowed (a turn that leaves the field sideways needs an infinite headland).
double getExtended(const YamlReader& r, const std::string& key) {
  const YAML::Node n = r.node()[key];
  if (n.IsScalar() && (n.Scalar() == ".inf" || n.Scalar() == "-.inf")) {
    return n.Scalar()[0] == '-' ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
  }
  return r.getDouble(key);
}

}  // namespace

std::string planToYaml(const Plan& plan) {
  // Written by hand: yaml-cpp's emitter costs ~25 us per scalar, over a second for a paper-field
  // plan. The small config maps still go through the emitter.
  std::string o;
  o.reserve(1 << 20);
  const auto block = [&](const std::string& key, const YAML::Node& node) {
    YAML::Emitter e;
    e << node;
    o += key + ":\n";
    std::string line;
    for (const char c : std::string(e.c_str()) + "\n") {
      if (c != '\n') {
        line += c;
      } else if (!line.empty()) {
        o += "  " + line + "\n";
        line.clear();
      }
    }
  };
  const auto flow = [&](const auto& values, const auto& text) {
    o += '[';
    bool first = true;
    for (const auto& v : values) {
      if (!first) o += ", ";
      first = false;
      o += text(v);
    }
    o += "]\n";
  };
  const auto intOf = [](int v) { return std::to_string(v); };
  o += "plan_format: " + std::to_string(kFormatVersion) + "\n";
  block("field", fieldSpecToYaml(plan.field.spec()));
  block("planner", plan.options.toYaml());
  o += std::string("formation: ") + (plan.formation ? "true" : "false") + "\n";
  o += "order:\n  passes: ";
  flow(plan.order.passes, intOf);
  o += "  skip: " + std::to_string(plan.order.skip) + "\n";
  o += "  narrow_jumps: ";
  flow(plan.order.narrow_jumps, [](const NarrowJump& j) {
    return "{position: " + std::to_string(j.position) + ", from: " + std::to_string(j.from) +
           ", to: " + std::to_string(j.to) + "}";
  });
  o += "required_headland_depth: " + num(plan.required_headland_depth) + "\n";
  o += "side_overshoot: " + num(plan.side_overshoot) + "\n";
  o += "routes:\n";
  for (std::size_t r = 0; r < plan.routes.size(); ++r) {
    const TractorRoute& route = plan.routes[r];
    o += "  - tractor_id: " + quoted(route.tractor_id) + "\n";
    o += "    start_pose: ";
    flow(poseNode(r < plan.start_poses.size() ? plan.start_poses[r] : Pose2{}), [](const std::string& t) { return t; });
    o += "    segments:\n";
    for (const Segment& s : route.segments) {
      o += std::string("      - kind: ") + (s.kind == Segment::Kind::Pass ? "pass" : "turn") + "\n";
      o += "        swath: " + std::to_string(s.swath) + "\n";
      o += "        next_swath: " + std::to_string(s.next_swath) + "\n";
      const auto column = [&](const char* key, const auto& field) {
        o += std::string("        ") + key + ": ";
        flow(s.points, field);
      };
      column("x", [](const TrajectoryPoint& p) { return num(p.x); });
      column("y", [](const TrajectoryPoint& p) { return num(p.y); });
      column("yaw", [](const TrajectoryPoint& p) { return num(p.yaw); });
      column("curvature", [](const TrajectoryPoint& p) { return num(p.curvature); });
      column("s", [](const TrajectoryPoint& p) { return num(p.s); });
      column("turn_state", [](const TrajectoryPoint& p) { return std::to_string(p.turn_state); });
      column("direction", [](const TrajectoryPoint& p) { return std::to_string(static_cast<int>(p.direction)); });
      column("speed", [](const TrajectoryPoint& p) { return num(p.speed); });
    }
  }
  o += plan.turns.empty() ? "turns: []\n" : "turns:\n";
  for (const TurnSummary& t : plan.turns) {
    o += "  - {tractor_id: " + quoted(t.tractor_id) + ", from_swath: " + std::to_string(t.from_swath) +
         ", to_swath: " + std::to_string(t.to_swath) + ", type: " + turnTypeName(t.type) +
         ", spacing: " + num(t.spacing) + ", length: " + num(t.length) + ", duration: " + num(t.duration) +
         ", reverse_length: " + num(t.reverse_length) + ", max_curvature: " + num(t.max_curvature) +
         ", required_headland_depth: " + num(t.required_headland_depth) +
         ", side_overshoot: " + num(t.side_overshoot) + "}\n";
  }
  return o;
}

Plan planFromYaml(const std::string& text) {
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    failInput("plan", "<text>", std::string("is not valid YAML: ") + e.what());
  }
  const YamlReader root(doc, "");
  root.rejectUnknownKeys({"plan_format", "field", "planner", "formation", "order", "required_headland_depth", "side_overshoot", "routes",
                          "turns"});
  const int version = root.getInt("plan_format");
  if (version != kFormatVersion) failInput("plan_format", std::to_string(version), "must be " + std::to_string(kFormatVersion));
  Plan p;
  p.field = Field::fromYaml(root.child("field"));
  p.options = PlanOptions::fromYaml(root.child("planner"));
  p.formation = root.getBool("formation", false);
  const YamlReader order = root.child("order");
  p.order.passes = intList(order, "passes");
  p.order.skip = order.getInt("skip");
  for (std::size_t i = 0; i < listSize(order, "narrow_jumps"); ++i) {
    const YamlReader j = item(order, "narrow_jumps", i);
    NarrowJump nj;
    nj.position = j.getInt("position");
    nj.from = j.getInt("from");
    nj.to = j.getInt("to");
    p.order.narrow_jumps.push_back(nj);
  }
  p.required_headland_depth = getExtended(root, "required_headland_depth");
  p.side_overshoot = getExtended(root, "side_overshoot");

  for (std::size_t r = 0; r < listSize(root, "routes"); ++r) {
    const YamlReader rn = item(root, "routes", r);
    TractorRoute route;
    route.tractor_id = rn.getString("tractor_id");
    const std::vector<double> sp = rn.getDoubles("start_pose");
    if (sp.size() != 3) failInput(rn.name("start_pose"), std::to_string(sp.size()) + " values", "must be [x, y, yaw]");
    p.start_poses.push_back({sp[0], sp[1], sp[2]});
    for (std::size_t s = 0; s < listSize(rn, "segments"); ++s) {
      const YamlReader sn = item(rn, "segments", s);
      Segment seg;
      seg.kind = sn.getEnum<Segment::Kind>("kind", {{"pass", Segment::Kind::Pass}, {"turn", Segment::Kind::Turn}});
      seg.swath = sn.getInt("swath");
      seg.next_swath = sn.getInt("next_swath");
      const auto x = doubleList(sn, "x"), y = doubleList(sn, "y"), yaw = doubleList(sn, "yaw"),
                 k = doubleList(sn, "curvature"), sv = doubleList(sn, "s"), v = doubleList(sn, "speed");
      const auto tf = intList(sn, "turn_state"), dir = intList(sn, "direction");
      for (const auto& [key, size] : std::vector<std::pair<std::string, std::size_t>>{
               {"y", y.size()}, {"yaw", yaw.size()}, {"curvature", k.size()}, {"s", sv.size()},
               {"turn_state", tf.size()}, {"direction", dir.size()}, {"speed", v.size()}}) {
        if (size != x.size()) {
          failInput(sn.name(key), std::to_string(size) + " values", "must have as many as x (" + std::to_string(x.size()) + ")");
        }
      }
      for (std::size_t i = 0; i < x.size(); ++i) {
        const std::string at = "[" + std::to_string(i) + "]";
        if (tf[i] < 0 || tf[i] > 9) failInput(sn.name("turn_state") + at, std::to_string(tf[i]), "must be in [0, 9]");
        if (dir[i] != 1 && dir[i] != -1) failInput(sn.name("direction") + at, std::to_string(dir[i]), "must be 1 or -1");
        TrajectoryPoint pt;
        pt.x = x[i];
        pt.y = y[i];
        pt.yaw = yaw[i];
        pt.curvature = k[i];
        pt.s = sv[i];
        pt.turn_state = tf[i];
        pt.direction = dir[i] == 1 ? Direction::Forward : Direction::Reverse;
        pt.speed = requireNonNegative(sn.name("speed") + at, v[i]);
        seg.points.push_back(pt);
      }
      route.segments.push_back(std::move(seg));
    }
    p.routes.push_back(std::move(route));
  }

  for (std::size_t i = 0; i < listSize(root, "turns"); ++i) {
    const YamlReader tn = item(root, "turns", i);
    TurnSummary t;
    t.tractor_id = tn.getString("tractor_id");
    t.from_swath = tn.getInt("from_swath");
    t.to_swath = tn.getInt("to_swath");
    t.type = turnTypeFromName(tn.name("type"), tn.getString("type"));
    t.spacing = tn.getDouble("spacing");
    t.length = tn.getDouble("length");
    t.duration = tn.getDouble("duration");
    t.reverse_length = tn.getDouble("reverse_length");
    t.max_curvature = tn.getDouble("max_curvature");
    t.required_headland_depth = getExtended(tn, "required_headland_depth");
    t.side_overshoot = getExtended(tn, "side_overshoot");
    p.turns.push_back(t);
  }
  return p;
}

Plan planFromYamlFile(const std::string& file) {
  std::ifstream in(file);
  if (!in) failInput("plan file", file, "cannot be opened");
  std::stringstream text;
  text << in.rdbuf();
  return planFromYaml(text.str());
}

}  // namespace tractor_coop
