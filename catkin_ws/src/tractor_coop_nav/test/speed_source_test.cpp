// The navigator's speed source without ROS: the priority of ISO 11783-7's three speed reports with
// fallback while one is silent (SpeedSourceSelector), then the navigator itself on a loopback bus
// fed by a hand-driven ECU member (machine selected speed stops, wheel-based speed takes over;
// an unregistered PGN is counted as unknown and changes nothing).
#include <gtest/gtest.h>
#include <unistd.h>

#include <memory>

#include "tractor_coop_can/CanFrame.hpp"
#include "tractor_coop_can/LoopbackCanBus.hpp"
#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/planning/CoveragePlanner.hpp"
#include "tractor_coop_core/sim/Scenario.hpp"
#include "tractor_coop_nav/Navigator.hpp"
#include "tractor_coop_nav/SpeedSourceSelector.hpp"

using namespace tractor_coop;
namespace can = tractor_coop::can;
using tractor_coop_nav::SpeedSource;
using tractor_coop_nav::SpeedSourceSelector;

namespace {
can::SpeedDistance report(double speed, can::MachineDirection direction = can::MachineDirection::kForward) {
  can::SpeedDistance r;
  r.speed = speed;
  r.direction = direction;
  return r;
}
}  // namespace

TEST(SpeedSourceSelector, PrefersMachineSelectedThenGroundBasedThenWheelBased) {
  SpeedSourceSelector s;
  s.update(0.0);
  EXPECT_EQ(s.current(), SpeedSource::kNone);
  EXPECT_DOUBLE_EQ(s.speed(), 0.0);
  // Offered in reverse order of preference within one cycle: the preference decides, not the order.
  EXPECT_TRUE(s.offer(SpeedSource::kWheelBased, report(1.03), 0.1));
  EXPECT_TRUE(s.offer(SpeedSource::kGroundBased, report(1.01), 0.1));
  EXPECT_TRUE(s.offer(SpeedSource::kMachineSelected, report(1.02), 0.1));
  s.update(0.1);
  EXPECT_EQ(s.current(), SpeedSource::kMachineSelected);
  EXPECT_DOUBLE_EQ(s.speed(), 1.02);
  EXPECT_STREQ(tractor_coop_nav::speedSourceName(s.current()), "machine_selected");
}

TEST(SpeedSourceSelector, FallsBackWhileASourceIsSilentAndReturnsWhenItReports) {
  SpeedSourceSelector s;  // timeout 0.3 s: three 100 ms periods
  double t = 0.0;
  auto cycle = [&](bool mss, bool ground, bool wheel) {
    t += 0.1;
    if (mss) s.offer(SpeedSource::kMachineSelected, report(2.0), t);
    if (ground) s.offer(SpeedSource::kGroundBased, report(1.9), t);
    if (wheel) s.offer(SpeedSource::kWheelBased, report(1.8, can::MachineDirection::kReverse), t);
    s.update(t);
  };
  for (int i = 0; i < 5; ++i) cycle(true, true, true);
  ASSERT_EQ(s.current(), SpeedSource::kMachineSelected);
  // Machine selected speed stops: still in use for its 0.3 s timeout (three silent cycles), then
  // the ground-based speed.
  for (int i = 0; i < 3; ++i) {
    cycle(false, true, true);
    EXPECT_EQ(s.current(), SpeedSource::kMachineSelected) << "silent cycle " << i + 1;
    EXPECT_DOUBLE_EQ(s.speed(), 2.0);
  }
  cycle(false, true, true);
  EXPECT_EQ(s.current(), SpeedSource::kGroundBased);
  EXPECT_DOUBLE_EQ(s.speed(), 1.9);
  EXPECT_NEAR(s.age(SpeedSource::kMachineSelected, t), 0.4, 1e-9);
  // The radar goes silent too: wheel-based, with its sign (reversing).
  for (int i = 0; i < 4; ++i) cycle(false, false, true);
  EXPECT_EQ(s.current(), SpeedSource::kWheelBased);
  EXPECT_DOUBLE_EQ(s.speed(), -1.8);
  // Everything silent: no source; the last speed is kept (not known to have stopped).
  for (int i = 0; i < 4; ++i) cycle(false, false, false);
  EXPECT_EQ(s.current(), SpeedSource::kNone);
  EXPECT_DOUBLE_EQ(s.speed(), -1.8);
  // The machine selected speed reports again: back to it in the same cycle.
  cycle(true, false, false);
  EXPECT_EQ(s.current(), SpeedSource::kMachineSelected);
  EXPECT_DOUBLE_EQ(s.speed(), 2.0);
  // none -> MSS, MSS -> ground, ground -> wheel, wheel -> none, none -> MSS.
  EXPECT_EQ(s.switches(), 5u);
  // What /diagnostics shows.
  const auto rows = s.diagnosticRows(t);
  ASSERT_EQ(rows.size(), 8u);
  EXPECT_EQ(rows[0], (std::pair<std::string, std::string>{"speed source", "machine_selected"}));
  EXPECT_EQ(rows[1], (std::pair<std::string, std::string>{"speed source switches", "5"}));
  EXPECT_EQ(rows[2], (std::pair<std::string, std::string>{"speed machine_selected age s", "0.000"}));
  EXPECT_EQ(rows[4].first, "speed ground_based age s");
  EXPECT_EQ(rows[7], (std::pair<std::string, std::string>{"speed wheel_based refused", "0"}));
}

TEST(SpeedSourceSelector, ASpeedWithoutADirectionIsRefusedAndKeepsNoSourcePresent) {
  SpeedSourceSelector s;
  s.offer(SpeedSource::kWheelBased, report(1.0), 0.1);
  s.update(0.1);
  // The machine selected speed says "direction error" / "not available": it cannot be signed.
  EXPECT_FALSE(s.offer(SpeedSource::kMachineSelected, report(5.0, can::MachineDirection::kError), 0.2));
  EXPECT_FALSE(s.offer(SpeedSource::kMachineSelected, report(5.0, can::MachineDirection::kNotAvailable), 0.2));
  s.offer(SpeedSource::kWheelBased, report(1.1), 0.2);
  s.update(0.2);
  EXPECT_EQ(s.current(), SpeedSource::kWheelBased);
  EXPECT_DOUBLE_EQ(s.speed(), 1.1);
  EXPECT_EQ(s.refused(SpeedSource::kMachineSelected), 2u);
  EXPECT_EQ(s.accepted(SpeedSource::kMachineSelected), 0u);
  EXPECT_LT(s.age(SpeedSource::kMachineSelected, 0.2), 0.0);
  EXPECT_EQ(s.accepted(SpeedSource::kWheelBased), 2u);
}

TEST(SpeedSourceSelector, RejectsABadTimeoutNamingIt) {
  tractor_coop_nav::SpeedSourceOptions o;
  o.timeout = 0.0;
  try {
    o.validate("~speed_source");
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("~speed_source.timeout"), std::string::npos) << e.what();
  }
  EXPECT_THROW(SpeedSourceSelector{o}, InvalidInput);
}

namespace {

/// A navigator on a loopback bus; the test is its ECU (sends the reports by hand).
class NavigatorSpeed : public ::testing::Test {
 protected:
  void SetUp() override {
    cfg_ = loadTractorConfig("rt1", "rt1", std::string(TRACTOR_COOP_REPO_DIR) + "/config/tractors/rt1.yaml");
    PlanOptions plan_opt;
    plan_opt.require_turns_inside = false;  // as test_short_single: the 2-swath field's turn leaves both sides
    plan_ = planSingle(Field::rectangle(40.0, 2, 2.2, 7.0), plan_opt);
    can::LoopbackOptions lo;
    lo.directory = "/tmp/tractor_coop_can_speed_" + std::to_string(::getpid());
    nav_bus_ = std::make_unique<can::LoopbackCanDriver>("speed", lo);
    ecu_bus_ = std::make_unique<can::LoopbackCanDriver>("speed", lo);
    nav_bus_->open();
    ecu_bus_->open();
    tractor_coop_nav::NavigatorOptions o;
    o.tractor_id = "rt1";
    nav_ = std::make_unique<tractor_coop_nav::Navigator>(o, plan_.routes.at(0), cfg_.vehicle, cfg_.tracker, *nav_bus_);
  }
  void TearDown() override {
    nav_.reset();
    nav_bus_->shutdown();
    ecu_bus_->shutdown();
  }
  void send(const can::IsoMessage& m) { ecu_bus_->send(can::encodeFrame(m, {can::kTractorEcuAddress, can::kGlobalAddress, {}})); }
  // One 100 ms cycle: the ECU's reports, then the navigator's tick (it reads them).
  void cycle(bool mss, bool wheel) {
    t_ += 0.1;
    can::MachineSelectedSpeed selected;
    selected.speed = 0.8;
    selected.source = can::SpeedSource::kWheelBased;
    can::WheelBasedSpeedDistance w;
    w.speed = 0.7;
    if (mss) send(selected);
    if (wheel) send(w);
    nav_->onPose(plan_.start_poses.at(0), t_);
    nav_->tick(t_);
  }
  TractorConfig cfg_;
  Plan plan_;
  std::unique_ptr<can::LoopbackCanDriver> nav_bus_, ecu_bus_;
  std::unique_ptr<tractor_coop_nav::Navigator> nav_;
  double t_ = 0.0;
};

}  // namespace

TEST_F(NavigatorSpeed, TakesTheMachineSelectedSpeedAndFallsBackToWheelBasedWhenItStops) {
  for (int i = 0; i < 5; ++i) cycle(true, true);
  EXPECT_EQ(nav_->speedSource().current(), SpeedSource::kMachineSelected);
  EXPECT_DOUBLE_EQ(nav_->state().speed, 0.8);
  for (int i = 0; i < 4; ++i) cycle(false, true);  // 0.4 s > the 0.3 s timeout
  EXPECT_EQ(nav_->speedSource().current(), SpeedSource::kWheelBased);
  EXPECT_DOUBLE_EQ(nav_->state().speed, 0.7);
  cycle(true, true);
  EXPECT_EQ(nav_->speedSource().current(), SpeedSource::kMachineSelected);
  EXPECT_EQ(nav_->receivedPerPgn().at(can::MachineSelectedSpeed::kPgn), 6u);
  EXPECT_EQ(nav_->decodeCounters().totalRejected(), 0u);
}

TEST_F(NavigatorSpeed, AnUnlistedPgnIsCountedAsUnknownAndChangesNothing) {
  cycle(true, true);
  ASSERT_DOUBLE_EQ(nav_->state().speed, 0.8);
  // From the ECU's address: PGN 0xFEF1 (cruise control / vehicle speed, bytes 1-2 = 5 km/h) and
  // the proprietary B PGN 0xFF22 next to our function status: neither is in the registry.
  ecu_bus_->send(can::makeExtendedFrame(0x18FEF1F0, {0xFF, 0x00, 0x05, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}));
  ecu_bus_->send(can::makeExtendedFrame(0x18FF22F0, {0x05, 0x7D, 0x03, 0x40, 0x38, 0xFF, 0xFF, 0xFF}));
  t_ += 0.1;
  nav_->tick(t_);
  EXPECT_EQ(nav_->decodeCounters().count(can::RejectReason::kUnknownPgn), 2u);
  EXPECT_EQ(nav_->decodeCounters().totalRejected(), 2u);
  EXPECT_EQ(nav_->receivedPerPgn().count(0xFEF1), 0u);
  EXPECT_EQ(nav_->receivedPerPgn().count(0xFF22), 0u);
  EXPECT_EQ(nav_->receivedPerPgn().count(can::TractorFunctionStatus::kPgn), 0u);
  EXPECT_DOUBLE_EQ(nav_->state().speed, 0.8);
}
