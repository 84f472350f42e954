// Emergency stop without ROS: the latch logic, then the navigator, the stub ECU and its plant on a
// loopback bus (real codec): e-stop mid-pass -> Stop All Implement Operations on the bus -> the ECU
// brakes at max_decel bypassing the dead time; nothing moves until the explicit resume; a stop
// frame from another node on the bus (a physical e-stop ECU) stops and holds the tractor too.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <memory>

#include "tractor_coop_can/EcuStub.hpp"
#include "tractor_coop_can/LoopbackCanBus.hpp"
#include "tractor_coop_core/planning/CoveragePlanner.hpp"
#include "tractor_coop_core/sim/Scenario.hpp"
#include "tractor_coop_core/vehicle/GnssImu.hpp"
#include "tractor_coop_nav/EmergencyStopLatch.hpp"
#include "tractor_coop_nav/Navigator.hpp"

using namespace tractor_coop;
namespace can = tractor_coop::can;
using tractor_coop_nav::EmergencyStopLatch;

TEST(EmergencyStopLatch, EngagesAndOnlyAnExplicitResumeReleases) {
  EmergencyStopLatch l;
  EXPECT_FALSE(l.engaged());
  std::string why;
  EXPECT_FALSE(l.resume("operator", &why));  // nothing to resume: not counted
  EXPECT_EQ(why, "not engaged");
  EXPECT_EQ(l.resumes(), 0u);
  l.engage("operator", "person in the field", 12.5);
  l.engage("base_station", "second press", 13.0);  // repeated: first source and time kept
  EXPECT_TRUE(l.engaged());
  EXPECT_EQ(l.source(), "operator");
  EXPECT_DOUBLE_EQ(l.engagedAt(), 12.5);
  EXPECT_EQ(l.engagements(), 1u);
  EXPECT_EQ(l.holdText(), "emergency stop (operator: person in the field)");
  EXPECT_TRUE(l.resume("operator"));
  EXPECT_FALSE(l.engaged());
  EXPECT_EQ(l.resumes(), 1u);
  EXPECT_EQ(l.source(), "");
}

TEST(EmergencyStopLatch, BusStopSwitchEngagesAndBlocksResumeUntilReleased) {
  EmergencyStopLatch l;
  l.busStopSwitch(0x2A, true, 1.0);
  EXPECT_TRUE(l.engaged());
  EXPECT_EQ(l.source(), "CAN 0x2A");
  EXPECT_EQ(l.busStopSources(), "0x2A");
  std::string why;
  EXPECT_FALSE(l.resume("operator", &why));  // the button is still pressed
  EXPECT_NE(why.find("0x2A"), std::string::npos) << why;
  EXPECT_TRUE(l.engaged());
  l.busStopSwitch(0x2A, false, 2.0);  // button released: still latched (releasing is no resume)
  EXPECT_TRUE(l.engaged());
  EXPECT_EQ(l.busStopSources(), "");
  EXPECT_TRUE(l.resume("operator"));
  EXPECT_FALSE(l.engaged());
}

namespace {

/// Navigator + stub ECU + plant on one loopback bus, 100 Hz ECU, 10 Hz navigator and GNSS.
class EstopLoop : public ::testing::Test {
 protected:
  void SetUp() override {
    cfg_ = loadTractorConfig("rt1", "rt1", std::string(TRACTOR_COOP_REPO_DIR) + "/config/tractors/rt1.yaml");
    PlanOptions plan_opt;
    plan_opt.require_turns_inside = false;  // as test_short_single: the 2-swath field's turn leaves both sides
    plan_ = planSingle(Field::rectangle(40.0, 2, 2.2, 7.0), plan_opt);
    lo_.directory = "/tmp/tractor_coop_can_estop_" + std::to_string(::getpid());
    static int n = 0;
    const std::string bus = "estop_" + std::to_string(++n);
    nav_bus_ = std::make_unique<can::LoopbackCanDriver>(bus, lo_);
    ecu_bus_ = std::make_unique<can::LoopbackCanDriver>(bus, lo_);
    can::LoopbackOptions send_only = lo_;
    send_only.listen = false;  // the stop switch's ECU only sends
    button_bus_ = std::make_unique<can::LoopbackCanDriver>(bus, send_only);
    nav_bus_->open();
    ecu_bus_->open();
    button_bus_->open();
    plant_ = std::make_unique<VehiclePlant>(cfg_.vehicle, plan_.start_poses.at(0));
    ecu_ = std::make_unique<can::EcuStub>(*ecu_bus_, *plant_, can::EcuStubOptions{});
    sensor_ = std::make_unique<GnssImuSensor>(cfg_.gnss, 7);
    tractor_coop_nav::NavigatorOptions no;
    no.tractor_id = "rt1";
    nav_ = std::make_unique<tractor_coop_nav::Navigator>(no, plan_.routes.at(0), cfg_.vehicle, cfg_.tracker, *nav_bus_);
  }
  void TearDown() override {
    nav_bus_->shutdown();
    ecu_bus_->shutdown();
    button_bus_->shutdown();
    std::system(("rm -rf '" + lo_.directory + "'").c_str());
  }
  /// Runs until `until` holds (checked every 10 ms) or `max_s` passed; returns the time taken.
  template <class Pred>
  double runUntil(Pred until, double max_s) {
    const double start = t_;
    while (t_ - start < max_s) {
      step();
      if (until()) break;
    }
    return t_ - start;
  }
  void step() {
    ++k_;
    t_ = k_ * 0.01;
    ecu_->step(0.01);
    if (k_ % 10 == 0) {
      nav_->onPose(sensor_->measure(plant_->pose()).pose, t_);
      nav_->tick(t_);
    }
  }
  void pressButton(bool stop, std::uint8_t count) {
    can::StopAllImplementOperations m;
    m.state = stop ? can::ImplementOperations::kStop : can::ImplementOperations::kPermit;
    m.transition_count = count;
    button_bus_->send(can::encodeFrame(m, can::Addressing{0x2A, can::kGlobalAddress, {}}));
  }

  TractorConfig cfg_;
  Plan plan_;
  can::LoopbackOptions lo_;
  std::unique_ptr<can::LoopbackCanDriver> nav_bus_, ecu_bus_, button_bus_;
  std::unique_ptr<VehiclePlant> plant_;
  std::unique_ptr<can::EcuStub> ecu_;
  std::unique_ptr<GnssImuSensor> sensor_;
  std::unique_ptr<tractor_coop_nav::Navigator> nav_;
  long k_ = 0;
  double t_ = 0.0;
};

}  // namespace

TEST_F(EstopLoop, StopsAtMaxDecelHoldsAndResumesOnlyExplicitly) {
  // Drive onto the first pass at work speed.
  runUntil([&] { return plant_->speed() > 0.83; }, 60.0);
  ASSERT_GT(plant_->speed(), 0.83);  // work speed 3 km/h = 0.833 m/s
  const double v0 = plant_->speed();
  const double odo0 = plant_->odometer();
  nav_->emergencyStop("operator", "test", t_);
  // The ECU latches within one navigator cycle (the stop frame goes out on the next tick).
  const double latch = runUntil([&] { return ecu_->emergencyStopped(); }, 1.0);
  EXPECT_LE(latch, 0.1 + 1e-9);
  EXPECT_EQ(ecu_->holdReason(), "emergency stop");
  EXPECT_EQ(ecu_->emergencyStopSource(), can::kNavigatorAddress);
  const double braking = runUntil([&] { return plant_->speed() == 0.0; }, 10.0);
  const double bound = v0 / cfg_.vehicle.max_decel + 0.02;  // v / max_decel, no dead time, + 2 ECU cycles
  std::printf("e-stop at %.3f m/s: ECU latched after %.2f s, standstill %.2f s later (bound %.2f s), %.2f m\n", v0,
              latch, braking, bound, plant_->odometer() - odo0);
  EXPECT_LE(braking, bound);
  EXPECT_TRUE(nav_->state().stopped);
  EXPECT_EQ(nav_->state().status.rfind("emergency stop", 0), 0u) << nav_->state().status;
  // 30 s of silence: nothing moves (no resume by absence).
  const double odo_stop = plant_->odometer();
  runUntil([] { return false; }, 30.0);
  EXPECT_DOUBLE_EQ(plant_->odometer(), odo_stop);
  EXPECT_TRUE(ecu_->emergencyStopped());
  // The explicit resume: the job continues where it was and finishes.
  ASSERT_TRUE(nav_->resumeEmergencyStop("operator"));
  const double restart = runUntil([&] { return plant_->speed() > 0.1; }, 10.0);
  EXPECT_LT(restart, 5.0);  // dead time 1.8 s + acceleration
  EXPECT_FALSE(ecu_->emergencyStopped());
  runUntil([&] { return nav_->state().route_done; }, 600.0);
  EXPECT_TRUE(nav_->state().route_done);
}

TEST_F(EstopLoop, AStopFrameFromAnotherNodeStopsAndHoldsUntilReleasedAndResumed) {
  runUntil([&] { return plant_->speed() > 0.8; }, 60.0);
  pressButton(true, 1);
  const double braking = runUntil([&] { return plant_->speed() == 0.0; }, 10.0);
  EXPECT_LE(braking, 0.833 / cfg_.vehicle.max_decel + 0.12);  // the ECU itself reacts in its next cycle
  EXPECT_TRUE(ecu_->emergencyStopped());
  EXPECT_EQ(ecu_->emergencyStopSource(), 0x2A);
  runUntil([] { return false; }, 0.3);  // the navigator's next tick reads the frame
  EXPECT_TRUE(nav_->emergencyStopLatch().engaged());
  EXPECT_EQ(nav_->emergencyStopLatch().source(), "CAN 0x2A");
  EXPECT_FALSE(nav_->resumeEmergencyStop("operator"));  // button still pressed: refused
  pressButton(false, 1);                                   // released: still held
  runUntil([] { return false; }, 5.0);
  EXPECT_EQ(plant_->speed(), 0.0);
  EXPECT_TRUE(ecu_->emergencyStopped());
  ASSERT_TRUE(nav_->resumeEmergencyStop("operator"));
  runUntil([&] { return plant_->speed() > 0.1; }, 10.0);
  EXPECT_GT(plant_->speed(), 0.1);
}

TEST_F(EstopLoop, AMissedStopFrameIsCaughtByTheTransitionCount) {
  runUntil([&] { return plant_->speed() > 0.8; }, 60.0);
  pressButton(false, 0);  // the button's ECU is known to the tractor ECU with count 0
  runUntil([] { return false; }, 0.05);
  EXPECT_FALSE(ecu_->emergencyStopped());
  pressButton(false, 1);  // count moved without a stop frame seen: one was lost
  runUntil([] { return false; }, 0.05);
  EXPECT_TRUE(ecu_->emergencyStopped());
}
