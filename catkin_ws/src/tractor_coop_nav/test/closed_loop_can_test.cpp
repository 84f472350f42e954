// The navigator drives a pass, a reversing U-turn and the next pass through the real CAN codec
// and a loopback bus to the stub ECU and its plant, in one process, with no ROS.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <vector>

#include "tractor_coop_can/EcuStub.hpp"
#include "tractor_coop_can/LoopbackCanBus.hpp"
#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/planning/CoveragePlanner.hpp"
#include "tractor_coop_core/sim/Scenario.hpp"
#include "tractor_coop_core/vehicle/GnssImu.hpp"
#include "tractor_coop_nav/Navigator.hpp"

using namespace tractor_coop;
namespace can = tractor_coop::can;

namespace {

struct DriveResult {
  std::vector<TurnState> states;  // T_F as commanded, consecutive duplicates removed
  double rms_pass = 0.0;
  double mean_abs_pass = 0.0;
  bool done = false;
  double time = 0.0;
  std::map<std::uint32_t, std::uint64_t> sent, received;
  std::uint64_t ecu_rejected = 0;
  tractor_coop_nav::SpeedSource speed_source = tractor_coop_nav::SpeedSource::kNone;
  std::uint64_t speed_source_switches = 0;
};

DriveResult drive(const std::string& bus_name) {
  const TractorConfig cfg = loadTractorConfig("rt1", "rt1", std::string(TRACTOR_COOP_REPO_DIR) + "/config/tractors/rt1.yaml");
  PlanOptions plan_opt;
  plan_opt.require_turns_inside = false;  // as test_short_single: the 2-swath field's turn leaves both sides
  const Plan plan = planSingle(Field::rectangle(40.0, 2, 2.2, 7.0), plan_opt);
  const TractorRoute& route = plan.routes.at(0);

  can::LoopbackOptions lo;
  lo.directory = "/tmp/tractor_coop_can_test_" + std::to_string(::getpid());
  can::LoopbackCanDriver nav_bus(bus_name, lo), ecu_bus(bus_name, lo);
  nav_bus.open();
  ecu_bus.open();

  VehiclePlant plant(cfg.vehicle, plan.start_poses.at(0));
  can::EcuStub ecu(ecu_bus, plant, can::EcuStubOptions{});
  GnssImuSensor sensor(cfg.gnss, 42);
  tractor_coop_nav::NavigatorOptions no;
  no.tractor_id = "rt1";
  tractor_coop_nav::Navigator nav(no, route, cfg.vehicle, cfg.tracker, nav_bus);

  DriveResult run;
  const double dt = 0.01;
  const int nav_every = 10;  // 10 Hz navigator and GNSS, 100 Hz ECU
  double sq = 0.0, abs_sum = 0.0;
  long n = 0;
  for (long k = 1; k < 200000 && !nav.state().route_done; ++k) {
    const double t = k * dt;
    ecu.step(dt);
    if (k % nav_every == 0) {
      nav.onPose(sensor.measure(plant.pose()).pose, t);
      nav.tick(t);
      const TurnState tf = nav.follower().turnState();
      if (run.states.empty() || run.states.back() != tf) run.states.push_back(tf);
      // True lateral error on the straight passes (after a 5 m run-in), from the plant itself.
      const std::size_t seg = nav.follower().vehicleSegmentIndex();
      if (route.segments[seg].kind == Segment::Kind::Pass && nav.follower().vehicleTurnState() == kWorking) {
        const auto& pts = route.segments[seg].points;
        const Eigen::Vector2d a{pts.front().x, pts.front().y}, b{pts.back().x, pts.back().y};
        const Eigen::Vector2d u = (b - a).normalized();
        const Eigen::Vector2d p = plant.pose().position() - a;
        const double along = p.dot(u);
        if (along > 5.0 && along < (b - a).norm()) {
          const double e = u.x() * p.y() - u.y() * p.x();
          sq += e * e;
          abs_sum += std::fabs(e);
          ++n;
        }
      }
    }
    run.time = t;
  }
  run.done = nav.state().route_done;
  run.rms_pass = n ? std::sqrt(sq / n) : 1e9;
  run.mean_abs_pass = n ? abs_sum / n : 1e9;
  run.sent = nav.sentPerPgn();
  run.received = nav.receivedPerPgn();
  run.ecu_rejected = ecu.counters().totalRejected();
  run.speed_source = nav.speedSource().current();
  run.speed_source_switches = nav.speedSource().switches();
  nav_bus.shutdown();
  ecu_bus.shutdown();
  return run;
}

}  // namespace

TEST(NavigatorOverCan, DrivesPassUTurnPassThroughTheBus) {
  const DriveResult run = drive("nav_closed_loop");
  ASSERT_TRUE(run.done) << "route not finished after " << run.time << " s";
  // Working, the reversing 9-state turn as planned for w = 2.2 m < 2r (3 = reverse C->D), working.
  const std::vector<TurnState> expected{0, 1, 2, 3, 5, 6, 7, 8, 9, 0};
  EXPECT_EQ(run.states, expected);
  EXPECT_LE(run.rms_pass, 0.05) << "lateral RMS on the passes";
  EXPECT_LE(run.mean_abs_pass, 0.03);
  // Every navigator cycle sent both commands; the ECU answered every 100 ms with both reports.
  const auto ticks = static_cast<std::uint64_t>(run.time / 0.1);
  EXPECT_GE(run.sent.at(can::GuidanceSystemCommand::kPgn), ticks - 1);
  EXPECT_GE(run.sent.at(can::MachineSelectedSpeedCommand::kPgn), ticks - 1);
  EXPECT_GE(run.received.at(can::GuidanceMachineInfo::kPgn), ticks - 2);
  EXPECT_GE(run.received.at(can::WheelBasedSpeedDistance::kPgn), ticks - 2);
  EXPECT_EQ(run.ecu_rejected, 0u);
  // The speed came from the ECU's Machine Selected Speed all along (one switch: none -> it).
  EXPECT_EQ(run.speed_source, tractor_coop_nav::SpeedSource::kMachineSelected);
  EXPECT_EQ(run.speed_source_switches, 1u);
  EXPECT_GE(run.received.at(can::MachineSelectedSpeed::kPgn), ticks - 2);
  std::printf("closed loop over CAN: %.1f s, lateral RMS %.4f m, mean |e| %.4f m, %llu guidance frames\n", run.time,
              run.rms_pass, run.mean_abs_pass,
              static_cast<unsigned long long>(run.sent.at(can::GuidanceSystemCommand::kPgn)));
}

TEST(NavigatorOptions, RejectsBadValuesNamingTheParameter) {
  tractor_coop_nav::NavigatorOptions o;
  EXPECT_THROW(o.validate(), InvalidInput);  // no tractor id
  o.tractor_id = "rt1";
  o.validate();
  o.pose_timeout = -1.0;
  try {
    o.validate();
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), "~pose_timeout = -1: must be > 0");
  }
}
