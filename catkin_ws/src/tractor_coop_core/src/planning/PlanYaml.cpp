#include "tractor_coop_core/planning/PlanYaml.hpp"

#include <cmath>
#include <limits>

#include "tractor_coop_core/common/Validate.hpp"
#include "NumberText.hpp"

namespace tractor_coop {
using planning_detail::numText;
namespace {

constexpr int kFormatVersion = 1;

YAML::Node num(double v) {
  if (std::isinf(v)) return YAML::Node(v > 0 ? ".inf" : "-.inf");
  return YAML::Node(numText(v));
}

YAML::Node flowList() {
  YAML::Node n(YAML::NodeType::Sequence);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

YAML::Node poseNode(const Pose2& p) {
  YAML::Node n = flowList();
  n.push_back(num(p.x));
  n.push_back(num(p.y));
  n.push_back(num(p.yaw));
  return n;
}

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

std::vector<int> intList(const YamlReader& r, const std::string& key) {
  std::vector<int> out;
  for (std::size_t i = 0; i < listSize(r, key); ++i) {
    const YAML::Node n = r.node()[key][i];
    try {
      out.push_back(n.as<int>());
    } catch (const YAML::Exception&) {
      failInput(r.name(key) + "[" + std::to_string(i) + "]", n.IsScalar() ? n.Scalar() : "<not a scalar>",
                "must be an integer");
    }
  }
  return out;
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
  YAML::Node root;
  root["plan_format"] = kFormatVersion;
  root["field"] = fieldSpecToYaml(plan.field.spec());
  root["planner"] = plan.options.toYaml();
  root["formation"] = plan.formation;
  YAML::Node order;
  YAML::Node passes = flowList();
  for (int v : plan.order.passes) passes.push_back(v);
  order["passes"] = passes;
  order["skip"] = plan.order.skip;
  YAML::Node narrow(YAML::NodeType::Sequence);
  for (const auto& j : plan.order.narrow_jumps) {
    YAML::Node n;
    n["position"] = j.position;
    n["from"] = j.from;
    n["to"] = j.to;
    n.SetStyle(YAML::EmitterStyle::Flow);
    narrow.push_back(n);
  }
  order["narrow_jumps"] = narrow;
  root["order"] = order;
  root["required_headland_depth"] = num(plan.required_headland_depth);
  root["side_overshoot"] = num(plan.side_overshoot);

  YAML::Node routes(YAML::NodeType::Sequence);
  for (std::size_t r = 0; r < plan.routes.size(); ++r) {
    const TractorRoute& route = plan.routes[r];
    YAML::Node rn;
    rn["tractor_id"] = route.tractor_id;
    rn["start_pose"] = poseNode(r < plan.start_poses.size() ? plan.start_poses[r] : Pose2{});
    YAML::Node segs(YAML::NodeType::Sequence);
    for (const Segment& s : route.segments) {
      YAML::Node sn;
      sn["kind"] = s.kind == Segment::Kind::Pass ? "pass" : "turn";
      sn["swath"] = s.swath;
      sn["next_swath"] = s.next_swath;
      YAML::Node x = flowList(), y = flowList(), yaw = flowList(), k = flowList(), sv = flowList(), tf = flowList(),
                 dir = flowList(), v = flowList();
      for (const TrajectoryPoint& p : s.points) {
        x.push_back(num(p.x));
        y.push_back(num(p.y));
        yaw.push_back(num(p.yaw));
        k.push_back(num(p.curvature));
        sv.push_back(num(p.s));
        tf.push_back(p.turn_state);
        dir.push_back(static_cast<int>(p.direction));
        v.push_back(num(p.speed));
      }
      sn["x"] = x;
      sn["y"] = y;
      sn["yaw"] = yaw;
      sn["curvature"] = k;
      sn["s"] = sv;
      sn["turn_state"] = tf;
      sn["direction"] = dir;
      sn["speed"] = v;
      segs.push_back(sn);
    }
    rn["segments"] = segs;
    routes.push_back(rn);
  }
  root["routes"] = routes;

  YAML::Node turns(YAML::NodeType::Sequence);
  for (const TurnSummary& t : plan.turns) {
    YAML::Node n;
    n["tractor_id"] = t.tractor_id;
    n["from_swath"] = t.from_swath;
    n["to_swath"] = t.to_swath;
    n["type"] = turnTypeName(t.type);
    n["spacing"] = num(t.spacing);
    n["length"] = num(t.length);
    n["duration"] = num(t.duration);
    n["reverse_length"] = num(t.reverse_length);
    n["max_curvature"] = num(t.max_curvature);
    n["required_headland_depth"] = num(t.required_headland_depth);
    n["side_overshoot"] = num(t.side_overshoot);
    n.SetStyle(YAML::EmitterStyle::Flow);
    turns.push_back(n);
  }
  root["turns"] = turns;

  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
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
      const std::string kind = sn.getString("kind");
      if (kind == "pass") {
        seg.kind = Segment::Kind::Pass;
      } else if (kind == "turn") {
        seg.kind = Segment::Kind::Turn;
      } else {
        failInput(sn.name("kind"), kind, "must be pass or turn");
      }
      seg.swath = sn.getInt("swath");
      seg.next_swath = sn.getInt("next_swath");
      const auto x = sn.getDoubles("x"), y = sn.getDoubles("y"), yaw = sn.getDoubles("yaw"),
                 k = sn.getDoubles("curvature"), sv = sn.getDoubles("s"), v = sn.getDoubles("speed");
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
  const YamlReader r = YamlReader::fromFile(file);
  YAML::Emitter e;
  e << r.node();
  return planFromYaml(e.c_str());
}

}  // namespace tractor_coop
