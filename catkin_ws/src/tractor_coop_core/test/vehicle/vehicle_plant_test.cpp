#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/vehicle/VehiclePlant.hpp"

using namespace tractor_coop;

namespace {
// Fast actuators and no dead time unless a test sets them, so each test isolates one effect.
VehicleParams quickParams() {
  VehicleParams p;
  p.dead_time = 0.0;
  p.max_steer_rate = 100.0;
  p.speed_time_constant = 0.01;
  p.max_accel = 100.0;
  p.max_decel = 100.0;
  return p;
}

void run(VehiclePlant& plant, double seconds, double dt) {
  const int n = static_cast<int>(std::lround(seconds / dt));
  for (int i = 0; i < n; ++i) plant.step(dt);
}
}  // namespace

TEST(VehiclePlant, DrivesStraightAtTheCommandedSpeedAndHeading) {
  VehiclePlant plant(quickParams(), {1.0, 2.0, M_PI / 4});
  plant.command(0.0, 1.0);
  run(plant, 1.0, 0.02);  // speed settles within a few hundredths of a second
  const Pose2 a = plant.pose();
  const double odo_a = plant.odometer();
  run(plant, 10.0, 0.02);
  const Pose2 b = plant.pose();
  EXPECT_NEAR(plant.speed(), 1.0, 1e-12);
  EXPECT_NEAR(b.x - a.x, 10.0 * std::cos(M_PI / 4), 1e-9);
  EXPECT_NEAR(b.y - a.y, 10.0 * std::sin(M_PI / 4), 1e-9);
  EXPECT_NEAR(b.yaw, M_PI / 4, 1e-12);
  EXPECT_NEAR(plant.odometer() - odo_a, 10.0, 1e-9);
}

TEST(VehiclePlant, ConstantCurvatureDrivesACircleOfThatRadius) {
  for (double kappa : {0.25, -0.2}) {
    VehiclePlant plant(quickParams(), {0.0, 0.0, 0.0});
    plant.command(kappa, 0.8);
    run(plant, 2.0, 0.02);  // steering and speed settled
    // Fit the centre from the current pose: it lies 1/kappa to the left of base_link.
    const Pose2 p0 = plant.pose();
    const Eigen::Vector2d centre = p0.toMap({0.0, 1.0 / kappa});
    double max_dev = 0.0;
    for (int i = 0; i < 2000; ++i) {
      plant.step(0.02);
      max_dev = std::max(max_dev, std::abs((plant.pose().position() - centre).norm() - std::abs(1.0 / kappa)));
    }
    EXPECT_LT(max_dev, 1e-9) << "kappa " << kappa;
    EXPECT_NEAR(plant.curvature(), kappa, 1e-12);
    // Heading turns at v * kappa (sign: + = counter-clockwise).
    const double yaw0 = plant.pose().yaw;
    plant.step(0.5);
    EXPECT_NEAR(wrapAngle(plant.pose().yaw - yaw0), 0.8 * kappa * 0.5, 1e-9);
  }
}

TEST(VehiclePlant, ReverseSpeedMovesBackwardKeepingTheBodyHeading) {
  VehiclePlant plant(quickParams(), {0.0, 0.0, 0.0});
  plant.command(0.1, -0.5);
  run(plant, 4.0, 0.02);
  EXPECT_LT(plant.pose().x, -1.5);
  EXPECT_LT(plant.speed(), 0.0);
  // Reversing with a left (positive) curvature turns the body clockwise.
  EXPECT_LT(plant.pose().yaw, 0.0);
  EXPECT_GT(plant.odometer(), 1.5);
}

TEST(VehiclePlant, DeadTimeDelaysTheResponseByExactlyTheConfiguredTime) {
  for (double dt : {0.02, 0.05, 0.03}) {  // 1.8 s is not a multiple of 0.03 s: the step is split
    VehicleParams p = quickParams();
    p.dead_time = 1.8;
    VehiclePlant plant(p, {0.0, 0.0, 0.0});
    plant.command(0.2, 1.0);
    double t_first_motion = -1.0;
    double t_first_steer = -1.0;
    while (plant.time() < 3.0) {
      plant.step(dt);
      if (t_first_motion < 0.0 && plant.speed() != 0.0) t_first_motion = plant.time();
      if (t_first_steer < 0.0 && plant.steerAngle() != 0.0) t_first_steer = plant.time();
    }
    // The first step that moves is the one containing t = 1.8 s (and nothing moved before 1.8 s).
    EXPECT_GT(t_first_motion, 1.8 - 1e-9) << "dt " << dt;
    EXPECT_LE(t_first_motion, 1.8 + dt + 1e-9) << "dt " << dt;
    EXPECT_DOUBLE_EQ(t_first_motion, t_first_steer);
  }
  // With a split step the response starts at 1.8 s exactly: compare with a plant started at 1.8 s.
  VehicleParams p = quickParams();
  p.dead_time = 1.8;
  VehiclePlant delayed(p, {0.0, 0.0, 0.0});
  delayed.command(0.0, 1.0);
  delayed.step(1.79);
  EXPECT_EQ(delayed.speed(), 0.0);
  delayed.step(0.01 + 0.5);
  VehiclePlant direct(quickParams(), {0.0, 0.0, 0.0});
  direct.command(0.0, 1.0);
  direct.step(0.5);
  EXPECT_NEAR(delayed.pose().x, direct.pose().x, 1e-9);
  EXPECT_NEAR(delayed.speed(), direct.speed(), 1e-9);
}

TEST(VehiclePlant, SteeringRateLimitBoundsTheWheelAngleChange) {
  VehicleParams p = quickParams();
  p.max_steer_rate = 0.4;  // rad/s
  VehiclePlant plant(p, {0.0, 0.0, 0.0});
  plant.command(0.25, 0.5);  // target angle atan(0.25 * 2.05) = 0.4736 rad
  const double target = std::atan(0.25 * p.wheelbase);
  plant.step(0.5);
  EXPECT_NEAR(plant.steerAngle(), 0.2, 1e-12);
  plant.step(0.5);
  EXPECT_NEAR(plant.steerAngle(), 0.4, 1e-12);
  plant.step(0.5);
  EXPECT_NEAR(plant.steerAngle(), target, 1e-12);
  EXPECT_NEAR(plant.curvature(), 0.25, 1e-12);
  // A command beyond the physical lock saturates at max_steer_angle.
  plant.command(-10.0, 0.5);
  run(plant, 5.0, 0.02);
  EXPECT_NEAR(plant.steerAngle(), -p.max_steer_angle, 1e-12);
  EXPECT_NEAR(plant.curvature(), -p.maxPlantCurvature(), 1e-12);
}

TEST(VehiclePlant, SpeedFollowsAFirstOrderLagWithItsTimeConstant) {
  VehicleParams p = quickParams();
  p.speed_time_constant = 0.8;
  p.max_accel = 10.0;  // not binding: the largest lag acceleration is 0.5 / 0.8
  VehiclePlant plant(p, {0.0, 0.0, 0.0});
  plant.command(0.0, 0.5);
  run(plant, 0.8, 0.02);
  EXPECT_NEAR(plant.speed(), 0.5 * (1.0 - std::exp(-1.0)), 1e-12);
  run(plant, 1.6, 0.02);
  EXPECT_NEAR(plant.speed(), 0.5 * (1.0 - std::exp(-3.0)), 1e-12);
}

TEST(VehiclePlant, AccelerationAndBrakingLimitsBoundTheLag) {
  VehicleParams p = quickParams();
  p.speed_time_constant = 0.5;
  p.max_accel = 0.3;
  p.max_decel = 0.4;
  VehiclePlant plant(p, {0.0, 0.0, 0.0});
  plant.command(0.0, 4.0);
  run(plant, 1.0, 0.02);
  EXPECT_NEAR(plant.speed(), 0.3, 1e-12);  // accel-limited ramp
  run(plant, 9.0, 0.02);
  const double v = plant.speed();
  plant.command(0.0, 0.0);
  run(plant, 1.0, 0.02);
  EXPECT_NEAR(plant.speed(), v - 0.4, 1e-12);  // decel-limited ramp
}

TEST(VehiclePlant, EmergencyStopBrakesAtMaxDecelBypassingDeadTime) {
  VehicleParams p = quickParams();
  p.dead_time = 1.8;
  p.max_decel = 0.4;
  VehiclePlant plant(p, {0.0, 0.0, 0.0});
  plant.command(0.0, 1.0);
  run(plant, 4.0, 0.02);
  ASSERT_NEAR(plant.speed(), 1.0, 1e-9);
  plant.emergencyStop();
  run(plant, 1.0, 0.02);
  EXPECT_NEAR(plant.speed(), 0.6, 1e-9);
  run(plant, 2.0, 0.02);
  EXPECT_EQ(plant.speed(), 0.0);
  plant.clearEmergencyStop();
  run(plant, 1.0, 0.02);
  EXPECT_GT(plant.speed(), 0.0);  // the held command applies again
}

TEST(VehiclePlant, SameInputsGiveBitIdenticalTrajectories) {
  VehicleParams p;  // defaults: dead time, rate limit and lag all active
  auto trajectory = [&p] {
    VehiclePlant plant(p, {3.0, -1.0, 0.3});
    std::vector<double> out;
    for (int i = 0; i < 3000; ++i) {
      plant.command(0.2 * std::sin(i * 0.01), 0.8 * std::cos(i * 0.003));
      plant.step(0.05);
      out.push_back(plant.pose().x);
      out.push_back(plant.pose().y);
      out.push_back(plant.pose().yaw);
    }
    return out;
  };
  const std::vector<double> a = trajectory();
  const std::vector<double> b = trajectory();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << "sample " << i;
}

TEST(VehiclePlant, RejectsBadInputs) {
  VehicleParams p;
  p.wheelbase = -1.0;
  EXPECT_THROW(VehiclePlant(p, {}), InvalidInput);
  VehiclePlant plant(VehicleParams{}, {});
  EXPECT_THROW(plant.command(std::nan(""), 1.0), InvalidInput);
  EXPECT_THROW(plant.step(-0.1), InvalidInput);
}

TEST(VehicleParams, StoppingDistanceIsWhatThePlantCoversToStandstill) {
  // Without dead time, from a steady speed (either sign) with the speed command set to zero.
  VehicleParams p;
  p.dead_time = 0.0;
  for (const double v : {0.2, -0.53, 0.83, 0.97}) {
    SCOPED_TRACE(v);
    VehiclePlant plant(p, Pose2{});
    plant.command(0.0, v);
    for (int i = 0; i < 400; ++i) plant.step(0.05);
    ASSERT_NEAR(plant.speed(), v, 1e-6);
    const double x0 = plant.pose().x;
    plant.command(0.0, 0.0);
    for (int i = 0; i < 400 && plant.speed() != 0.0; ++i) plant.step(0.01);
    // Continuous-time formula against the 0.01 s steps: within 2 cm, never short of the plant.
    const double rolled = std::abs(plant.pose().x - x0);
    EXPECT_NEAR(p.stoppingDistance(v), rolled, 0.02);
    EXPECT_GE(p.stoppingDistance(v), rolled - 1e-3);
  }
  EXPECT_EQ(p.stoppingDistance(0.0), 0.0);
}
