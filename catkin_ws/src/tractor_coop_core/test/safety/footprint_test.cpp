#include <gtest/gtest.h>

#include "SafetyTestUtil.hpp"
#include "tractor_coop_core/safety/TractorFootprint.hpp"

using namespace tractor_coop;
using safety_test::errorOf;

TEST(TractorFootprint, ValidateNamesTheFieldAndValue) {
  EXPECT_EQ(errorOf([] { TractorFootprint{-1.0, 3.0, 2.7}.validate("rt1"); }), "rt1.l_width = -1: must be > 0");
  EXPECT_EQ(errorOf([] { TractorFootprint{0.0, 3.0, 2.7}.validate("rt1"); }), "rt1.l_width = 0: must be > 0");
  EXPECT_EQ(errorOf([] { TractorFootprint{2.3, -0.5, 2.7}.validate("rt2"); }), "rt2.l_front = -0.5: must be >= 0");
  EXPECT_EQ(errorOf([] { TractorFootprint{2.3, 3.0, NAN}.validate("rt2"); }), "rt2.l_rear = nan: must be a finite number");
  EXPECT_EQ(errorOf([] { TractorFootprint{INFINITY, 3.0, 2.7}.validate("x"); }), "x.l_width = inf: must be a finite number");
  EXPECT_EQ(errorOf([] { TractorFootprint{2.3, 0.0, 0.0}.validate("x"); }),
            "x.l_front + x.l_rear = 0: must be > 0 (zone has no length)");
  EXPECT_EQ(errorOf([] { TractorFootprint{-1.0, 3.0, 2.7}.validate(""); }), "l_width = -1: must be > 0");
}

TEST(TractorFootprint, IsValidMatchesValidate) {
  const TractorFootprint cases[] = {{2.3, 3.0, 2.7}, {2.3, 0.0, 2.7}, {2.3, 3.0, 0.0}, {-1, 3, 2}, {2, -1, 2},
                                    {2, 3, -1},      {NAN, 3, 2},     {2, INFINITY, 2}, {2, 0, 0},  {2, 3, NAN}};
  for (const auto& fp : cases) {
    const bool throws = errorOf([&] { fp.validate("fp"); }) != "<no error>";
    EXPECT_EQ(fp.isValid(), !throws) << fp.l_width << " " << fp.l_front << " " << fp.l_rear;
  }
  EXPECT_TRUE(safety_test::rt1().isValid());
  EXPECT_TRUE(safety_test::rt2().isValid());
}

TEST(TractorFootprint, FromYamlReadsAndNamesFullPath) {
  const YamlReader root(YAML::Load("rt1: {footprint: {l_width: 2.3, l_front: 3.0, l_rear: 2.7}}\n"
                                   "rt2: {footprint: {l_width: -2.3, l_front: 3.3, l_rear: 2.4}}\n"
                                   "rt3: {footprint: {l_width: 2.3, l_front: 3.3}}"),
                        "tractors");
  const TractorFootprint fp = TractorFootprint::fromYaml(root.child("rt1").child("footprint"));
  EXPECT_DOUBLE_EQ(fp.l_width, 2.3);
  EXPECT_DOUBLE_EQ(fp.l_front, 3.0);
  EXPECT_DOUBLE_EQ(fp.l_rear, 2.7);
  EXPECT_EQ(errorOf([&] { TractorFootprint::fromYaml(root.child("rt2").child("footprint")); }),
            "tractors.rt2.footprint.l_width = -2.3: must be in [0.5, 10]");
  EXPECT_EQ(errorOf([&] { TractorFootprint::fromYaml(root.child("rt3").child("footprint")); }),
            "tractors.rt3.footprint.l_rear = <missing>: is required");
}

TEST(TractorFootprint, ShippedTractorConfigsLoadWithThePapersValues) {
  const std::string dir = std::string(TRACTOR_COOP_REPO_DIR) + "/config/tractors/";
  const TractorFootprint expected[2] = {safety_test::rt1(), safety_test::rt2()};
  const char* files[2] = {"rt1.yaml", "rt2.yaml"};
  for (int i = 0; i < 2; ++i) {
    const YamlReader doc = YamlReader::fromFile(dir + files[i]);
    const TractorFootprint fp = TractorFootprint::fromYaml(doc.child("footprint"));
    EXPECT_DOUBLE_EQ(fp.l_width, expected[i].l_width) << files[i];
    EXPECT_DOUBLE_EQ(fp.l_front, expected[i].l_front) << files[i];
    EXPECT_DOUBLE_EQ(fp.l_rear, expected[i].l_rear) << files[i];
  }
}
