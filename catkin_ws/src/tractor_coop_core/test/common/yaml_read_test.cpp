#include <gtest/gtest.h>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/common/YamlRead.hpp"
#include "tractor_coop_core/testing/ErrorOf.hpp"

using namespace tractor_coop;
using tractor_coop::test_support::errorOf;

TEST(YamlReader, NamesFullPathOnMissingAndBadValues) {
  const YamlReader root(YAML::Load("rt1: {footprint: {l_width: .nan, l_front: abc}}"), "tractors");
  const YamlReader fp = root.child("rt1").child("footprint");
  EXPECT_EQ(errorOf([&] { fp.getDouble("l_width"); }), "tractors.rt1.footprint.l_width = nan: must be a finite number");
  EXPECT_EQ(errorOf([&] { fp.getDouble("l_front"); }), "tractors.rt1.footprint.l_front = abc: must be a number");
  EXPECT_EQ(errorOf([&] { fp.getDouble("l_rear"); }), "tractors.rt1.footprint.l_rear = <missing>: is required");
  EXPECT_DOUBLE_EQ(fp.getDouble("l_rear", 2.7), 2.7);
}

TEST(YamlReader, RejectsUnknownKeys) {
  const YamlReader r(YAML::Load("a: 1\nb_typo: 2"), "x");
  EXPECT_EQ(errorOf([&] { r.rejectUnknownKeys({"a", "b"}); }), "x.b_typo = <unknown key>: is not a known parameter (typo?)");
}

TEST(YamlReader, ReadsListsAndInts) {
  const YamlReader r(YAML::Load("v: [1, 2.5]\nn: 3\nbad: [1, x]"), "");
  EXPECT_EQ(r.getDoubles("v"), (std::vector<double>{1.0, 2.5}));
  EXPECT_EQ(r.getInt("n"), 3);
  EXPECT_EQ(errorOf([&] { r.getDoubles("bad"); }), "bad[1] = x: must be a number");
  EXPECT_EQ(errorOf([&] { YamlReader::fromFile("/nonexistent.yaml"); }), "config file = /nonexistent.yaml: cannot be opened");
}
