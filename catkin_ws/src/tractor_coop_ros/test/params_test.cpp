#include <gtest/gtest.h>
#include <ros/ros.h>

#include "tractor_coop_ros/Params.hpp"
#include "tractor_coop_core/testing/ErrorOf.hpp"

using tractor_coop::InvalidInput;
using namespace tractor_coop_ros;
using tractor_coop::test_support::errorOf;

TEST(Params, ReadsRequiredAndOptional) {
  ros::NodeHandle pnh("~");
  EXPECT_DOUBLE_EQ(requireParam<double>(pnh, "speed"), 3.5);
  EXPECT_EQ(requireParam<int>(pnh, "count"), 4);
  EXPECT_DOUBLE_EQ(requireParam<double>(pnh, "integer_as_double"), 2.0);
  EXPECT_EQ(requireParam<std::string>(pnh, "name"), "rt1");
  EXPECT_DOUBLE_EQ(optionalParam<double>(pnh, "absent", 1.25), 1.25);
}

TEST(Params, MissingAndWrongTypeNameTheParameter) {
  ros::NodeHandle pnh("~");
  const std::string ns = ros::this_node::getName();
  EXPECT_EQ(errorOf([&] { requireParam<double>(pnh, "absent"); }), ns + "/absent = <missing>: is required");
  const std::string wrong = errorOf([&] { requireParam<double>(pnh, "wrong"); });
  EXPECT_NE(wrong.find(ns + "/wrong = "), std::string::npos) << wrong;
  EXPECT_NE(wrong.find("must be a number"), std::string::npos) << wrong;
  EXPECT_NE(errorOf([&] { optionalParam<int>(pnh, "wrong", 3); }).find("must be an integer"), std::string::npos);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "params_test");
  return RUN_ALL_TESTS();
}
