// The shipped URDFs (urdf/rt1.urdf, urdf/rt2.urdf): check_urdf accepts them, regenerating them from
// config/tractors/*.yaml gives the same text, and the parsed models have the config's dimensions.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <urdf/model.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <fstream>
#include <string>

namespace {

const std::string kRepo = TRACTOR_COOP_REPO_DIR;
const std::string kMakeUrdf = TRACTOR_COOP_MAKE_URDF;  // this package's scripts/make_urdf.py

int run(const std::string& cmd) {
  const int status = std::system((cmd + " > /dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

struct Box3 {
  double lo[3] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                  std::numeric_limits<double>::infinity()};
  double hi[3] = {-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                  -std::numeric_limits<double>::infinity()};
  void add(const double c[3], const double half[3]) {
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], c[i] - half[i]);
      hi[i] = std::max(hi[i], c[i] + half[i]);
    }
  }
  double size(int i) const { return hi[i] - lo[i]; }
};

// Position of a link's frame in base_link: the generator uses fixed joints without rotation.
void linkOrigin(const urdf::Model& model, const urdf::LinkConstSharedPtr& link, double out[3]) {
  out[0] = out[1] = out[2] = 0.0;
  for (auto l = link; l && l->parent_joint; l = model.getLink(l->parent_joint->parent_link_name)) {
    const auto& p = l->parent_joint->parent_to_joint_origin_transform;
    double r, pi, y;
    p.rotation.getRPY(r, pi, y);
    EXPECT_NEAR(std::abs(r) + std::abs(pi) + std::abs(y), 0.0, 1e-12) << l->parent_joint->name;
    out[0] += p.position.x;
    out[1] += p.position.y;
    out[2] += p.position.z;
  }
}

// Axis-aligned bounds in base_link of the visuals of links accepted by `want`.
template <typename Pred>
Box3 bounds(const urdf::Model& model, Pred want) {
  Box3 b;
  std::vector<urdf::LinkSharedPtr> links;
  model.getLinks(links);
  for (const auto& link : links) {
    if (!want(link->name)) continue;
    double o[3];
    linkOrigin(model, link, o);
    for (const auto& v : link->visual_array) {
      const auto& t = v->origin;
      double c[3] = {o[0] + t.position.x, o[1] + t.position.y, o[2] + t.position.z};
      double roll, pitch, yaw;
      t.rotation.getRPY(roll, pitch, yaw);
      double half[3] = {0, 0, 0};
      if (v->geometry->type == urdf::Geometry::BOX) {
        EXPECT_NEAR(std::abs(roll) + std::abs(pitch) + std::abs(yaw), 0.0, 1e-12) << link->name;
        const auto& s = std::static_pointer_cast<urdf::Box>(v->geometry)->dim;
        half[0] = s.x / 2;
        half[1] = s.y / 2;
        half[2] = s.z / 2;
      } else if (v->geometry->type == urdf::Geometry::CYLINDER) {
        const auto cyl = std::static_pointer_cast<urdf::Cylinder>(v->geometry);
        const bool axis_y = std::abs(roll - M_PI / 2) < 1e-3;  // wheels: axle along y
        EXPECT_TRUE(axis_y || std::abs(roll) < 1e-12) << link->name;
        half[0] = cyl->radius;
        half[1] = axis_y ? cyl->length / 2 : cyl->radius;
        half[2] = axis_y ? cyl->radius : cyl->length / 2;
      } else {
        ADD_FAILURE() << link->name << ": unexpected geometry type";
      }
      b.add(c, half);
    }
  }
  return b;
}

class UrdfTest : public ::testing::TestWithParam<std::string> {
 protected:
  std::string id() const { return GetParam(); }
  std::string urdfFile() const { return kRepo + "/urdf/" + id() + ".urdf"; }
  std::string configName() const { return "config/tractors/" + id() + ".yaml"; }
  YAML::Node config() const { return YAML::LoadFile(kRepo + "/" + configName()); }
};

TEST_P(UrdfTest, CheckUrdfAcceptsIt) { EXPECT_EQ(run("check_urdf " + urdfFile()), 0) << urdfFile(); }

TEST_P(UrdfTest, RegeneratingFromTheConfigGivesTheShippedFile) {
  const std::string cmd = "cd -P " + kRepo + " && /usr/bin/python3 " + kMakeUrdf + " " + configName() +
                          " --source-name " + configName() + " --check urdf/" + id() + ".urdf";
  EXPECT_EQ(run(cmd), 0) << cmd;
}

TEST_P(UrdfTest, GeneratorRejectsAConfigWithoutFootprint) {
  const std::string bad = ::testing::TempDir() + "/no_footprint_" + id() + ".yaml";
  YAML::Node c = config();
  c.remove("footprint");
  std::ofstream(bad) << c;
  EXPECT_EQ(run("/usr/bin/python3 " + kMakeUrdf + " " + bad), 2);
}

TEST_P(UrdfTest, DimensionsAndFramesComeFromTheConfig) {
  urdf::Model model;
  ASSERT_TRUE(model.initFile(urdfFile()));
  const YAML::Node c = config();
  const double length = c["body"]["length"].as<double>(), width = c["body"]["width"].as<double>(),
               height = c["body"]["height"].as<double>(), mass = c["body"]["mass"].as<double>();
  const double l_width = c["footprint"]["l_width"].as<double>(), l_front = c["footprint"]["l_front"].as<double>(),
               l_rear = c["footprint"]["l_rear"].as<double>();
  EXPECT_EQ(model.getName(), id());
  EXPECT_EQ(model.getRoot()->name, id() + "/base_link");

  // Every frame carries the tractor's prefix, so two tractors never share a frame name.
  std::vector<urdf::LinkSharedPtr> links;
  model.getLinks(links);
  int wheels = 0;
  for (const auto& l : links) {
    EXPECT_EQ(l->name.rfind(id() + "/", 0), 0u) << l->name;
    if (l->name.find("wheel") != std::string::npos || l->name.find("track") != std::string::npos) ++wheels;
  }
  EXPECT_TRUE(model.getLink(id() + "/implement"));
  EXPECT_TRUE(model.getLink(id() + "/gnss"));
  EXPECT_EQ(wheels, 4);
  const bool crawler = c["type"].as<std::string>() == "half_crawler";
  EXPECT_EQ(bool(model.getLink(id() + "/track_left")), crawler);
  EXPECT_EQ(bool(model.getLink(id() + "/wheel_rear_left")), !crawler);

  // The paper's figures (Section 2) are what the config holds.
  const double paper[2][4] = {{3.9, 1.75, 2.62, 2840.0}, {4.26, 1.81, 2.68, 3820.0}};
  const auto& fig = paper[id() == "rt1" ? 0 : 1];
  EXPECT_DOUBLE_EQ(length, fig[0]);
  EXPECT_DOUBLE_EQ(width, fig[1]);
  EXPECT_DOUBLE_EQ(height, fig[2]);
  EXPECT_DOUBLE_EQ(mass, fig[3]);
  EXPECT_DOUBLE_EQ(l_width, 2.3);  // the rotary tiller

  // The tractor itself: body length x width x height, its front at the safety zone's front.
  const auto body = bounds(model, [&](const std::string& n) { return n != id() + "/implement" && n != id() + "/gnss"; });
  EXPECT_NEAR(body.size(0), length, 1e-6);
  EXPECT_NEAR(body.size(1), width, 1e-6);
  EXPECT_NEAR(body.hi[0], l_front, 1e-6);
  EXPECT_NEAR(body.lo[2], 0.0, 1e-6);
  // Tractor plus implement and antenna: the safety zone's length and width, the body height.
  const auto all = bounds(model, [](const std::string&) { return true; });
  EXPECT_NEAR(all.lo[0], -l_rear, 1e-6);
  EXPECT_NEAR(all.hi[0], l_front, 1e-6);
  EXPECT_NEAR(all.size(1), l_width, 1e-6);
  EXPECT_NEAR(all.hi[2], height, 1e-6);
  const auto implement = bounds(model, [&](const std::string& n) { return n == id() + "/implement"; });
  EXPECT_NEAR(implement.size(1), l_width, 1e-6);

  // The antenna frame is the config's offset; the mass sits on the chassis.
  double g[3];
  linkOrigin(model, model.getLink(id() + "/gnss"), g);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(g[i], c["gnss"]["antenna_offset"][i].as<double>(), 1e-6);
  const auto chassis = model.getLink(id() + "/chassis");
  ASSERT_TRUE(chassis && chassis->inertial);
  EXPECT_NEAR(chassis->inertial->mass, mass, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Tractors, UrdfTest, ::testing::Values("rt1", "rt2"));

}  // namespace
