// The simulated ECU against a navigator member on a loopback bus, stepped on the plant clock.
#include <gtest/gtest.h>

#include <cstdlib>
#include <map>
#include <optional>

#include "tractor_coop_can/CanFrame.hpp"
#include "tractor_coop_can/EcuStub.hpp"
#include "tractor_coop_can/FrameDecoder.hpp"
#include "tractor_coop_can/LoopbackCanBus.hpp"
#include "tractor_coop_core/common/Validate.hpp"

using namespace tractor_coop;
using namespace tractor_coop::can;
using namespace std::chrono_literals;

namespace {

class EcuStubTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/tcoop_ecu_test_XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    LoopbackOptions o;
    o.directory = dir_;
    ecu_bus_ = std::make_unique<LoopbackCanDriver>("rt1_can", o);
    nav_bus_ = std::make_unique<LoopbackCanDriver>("rt1_can", o);
    ecu_bus_->open();
    nav_bus_->open();
    plant_ = std::make_unique<VehiclePlant>(VehicleParams{}, Pose2{0.0, 0.0, 0.0});
    ecu_ = std::make_unique<EcuStub>(*ecu_bus_, *plant_, EcuStubOptions{});
  }
  void TearDown() override {
    ecu_.reset();
    ecu_bus_.reset();
    nav_bus_.reset();
    const std::string cmd = "rm -rf '" + dir_ + "'";
    EXPECT_EQ(std::system(cmd.c_str()), 0);
  }
  void sendCommands(double curvature, double speed, MachineDirection dir = MachineDirection::kForward) {
    nav_bus_->send(encodeFrame(GuidanceSystemCommand{curvature, CurvatureCommandStatus::kIntendedToSteer},
                               {kNavigatorAddress, kTractorEcuAddress, {}}));
    nav_bus_->send(encodeFrame(MachineSelectedSpeedCommand{speed, 5.0, dir}, {kNavigatorAddress, kGlobalAddress, {}}));
  }
  // Runs the ECU for `seconds` in 10 ms cycles, the navigator commanding every 100 ms.
  void drive(double seconds, double curvature, double speed) {
    const int cycles = static_cast<int>(std::lround(seconds / 0.01));
    for (int i = 0; i < cycles; ++i) {
      if (i % 10 == 0) sendCommands(curvature, speed);
      ecu_->step(0.01);
    }
  }
  void idle(double seconds) {
    const int cycles = static_cast<int>(std::lround(seconds / 0.01));
    for (int i = 0; i < cycles; ++i) ecu_->step(0.01);
  }
  std::string dir_;
  std::unique_ptr<LoopbackCanDriver> ecu_bus_, nav_bus_;
  std::unique_ptr<VehiclePlant> plant_;
  std::unique_ptr<EcuStub> ecu_;
};

}  // namespace

TEST_F(EcuStubTest, HoldsTheTractorUntilCommandsArrive) {
  idle(1.0);
  EXPECT_TRUE(ecu_->commandsLost());
  EXPECT_TRUE(ecu_->holding());
  EXPECT_TRUE(plant_->emergencyStopped());
  EXPECT_DOUBLE_EQ(plant_->speed(), 0.0);
  EXPECT_EQ(ecu_->holdReason(), "commands lost");
  EXPECT_LT(ecu_->lastValidCommandTime(), 0.0);
}

TEST_F(EcuStubTest, AppliesValidCommandsToThePlant) {
  drive(8.0, 0.1, 1.0);  // longer than dead time (1.8 s) + speed lag
  EXPECT_FALSE(ecu_->commandsLost());
  EXPECT_FALSE(ecu_->holding());
  EXPECT_DOUBLE_EQ(ecu_->curvatureCommand(), 0.1);  // 0.1 1/m is exact on the 0.25 km^-1 grid
  EXPECT_DOUBLE_EQ(ecu_->speedCommand(), 1.0);
  EXPECT_DOUBLE_EQ(plant_->activeCurvatureCommand(), 0.1);
  EXPECT_NEAR(plant_->speed(), 1.0, 0.01);
  EXPECT_GT(plant_->pose().y, 0.0);  // + curvature = left turn (REP 103)
  EXPECT_EQ(ecu_->counters().totalRejected(), 0u);
  EXPECT_EQ(ecu_->holdReason(), "");
  EXPECT_NEAR(ecu_->lastValidCommandTime(), 7.9, 1e-6);  // commands every 0.1 s, the last at 7.9 s
}

TEST_F(EcuStubTest, StopsWhenCommandsAreLost) {
  drive(6.0, 0.0, 1.0);
  ASSERT_GT(plant_->speed(), 0.9);
  // The last commands went out at t = 5.90 s; the plant is at 6.00 s.
  idle(0.15);  // 0.25 s since: still fresh
  EXPECT_FALSE(ecu_->commandsLost());
  EXPECT_FALSE(plant_->emergencyStopped());
  idle(0.1);  // 0.35 s since: lost
  EXPECT_TRUE(ecu_->commandsLost());
  EXPECT_TRUE(plant_->emergencyStopped());
  idle(5.0);  // 1 m/s at 0.4 m/s^2 stops within 2.5 s
  EXPECT_DOUBLE_EQ(plant_->speed(), 0.0);
  // Fresh commands release the hold.
  drive(0.2, 0.0, 1.0);
  EXPECT_FALSE(ecu_->holding());
  EXPECT_FALSE(plant_->emergencyStopped());
}

TEST_F(EcuStubTest, MalformedAndForeignFramesAreCountedNotApplied) {
  drive(3.0, 0.05, 1.0);
  const double before = ecu_->curvatureCommand();
  // DLC 7, curvature "not available", wrong source, wrong destination, an 11-bit frame.
  nav_bus_->send(makeExtendedFrame(0x0CADF080, {0x00, 0x10, 0xFD, 0xFF, 0xFF, 0xFF, 0xFF}));
  nav_bus_->send(makeExtendedFrame(0x0CADF080, {0xFF, 0xFF, 0xFD, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}));
  nav_bus_->send(makeExtendedFrame(0x0CADF081, {0x00, 0x10, 0xFD, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}));
  nav_bus_->send(makeExtendedFrame(0x0CAD2780, {0x00, 0x10, 0xFD, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}));
  nav_bus_->send(makeStandardFrame(0x123, {0x00, 0x10, 0xFD, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}));
  ecu_->step(0.01);
  EXPECT_DOUBLE_EQ(ecu_->curvatureCommand(), before);
  const DecodeCounters& c = ecu_->counters();
  EXPECT_EQ(c.count(RejectReason::kBadDlc), 1u);
  EXPECT_EQ(c.count(RejectReason::kOutOfRange), 1u);
  EXPECT_EQ(c.count(RejectReason::kUnexpectedSource), 1u);
  EXPECT_EQ(c.count(RejectReason::kNotAddressedToUs), 1u);
  EXPECT_EQ(c.count(RejectReason::kBadId), 1u);
  // Rejected frames do not refresh the command timeout either.
  for (int i = 0; i < 50; ++i) {
    nav_bus_->send(makeExtendedFrame(0x0CADF081, {0x80, 0x7D, 0xFD, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}));
    ecu_->step(0.01);
  }
  EXPECT_TRUE(ecu_->commandsLost());
}

TEST_F(EcuStubTest, ReportsStatusEvery100ms) {
  FrameDecoder nav_decoder(DecoderOptions{kNavigatorAddress, {kTractorEcuAddress}, {}});
  int info = 0, wheel = 0, status = 0;
  double last_speed = -1.0;
  for (int i = 0; i < 200; ++i) {  // 2 s
    if (i % 10 == 0) sendCommands(0.0, 2.0);
    ecu_->step(0.01);
    can_frame f{};
    while (nav_bus_->receive(f, 0ms)) {
      const DecodeResult r = nav_decoder.decode(f);
      ASSERT_TRUE(r.ok()) << r.detail;
      if (std::holds_alternative<GuidanceMachineInfo>(r.frame->message)) ++info;
      if (const auto* w = std::get_if<WheelBasedSpeedDistance>(&r.frame->message)) {
        ++wheel;
        last_speed = w->speed;
      }
      if (std::holds_alternative<TractorFunctionStatus>(r.frame->message)) ++status;
    }
  }
  // Sent at plant times 0.01, 0.1, 0.2, ..., 1.9 (+- one cycle of rounding): 20 cycles.
  EXPECT_NEAR(info, 20, 1);
  EXPECT_EQ(info, wheel);
  EXPECT_EQ(info, status);
  EXPECT_EQ(static_cast<std::uint64_t>(info), ecu_->statusCyclesSent());
  EXPECT_NEAR(last_speed, plant_->speed(), 0.03);  // at most 0.1 s old, accel 0.3 m/s^2
}

TEST_F(EcuStubTest, BrakeAndFunctionCommands) {
  drive(6.0, 0.0, 1.0);
  TractorFunctionCommand cmd;
  cmd.brake = BitState::kOn;
  cmd.pto = BitState::kOn;
  cmd.hitch_position_percent = 20.0;
  nav_bus_->send(encodeFrame(cmd, {kNavigatorAddress, kGlobalAddress, {}}));
  drive(0.1, 0.0, 1.0);
  EXPECT_TRUE(ecu_->holding());
  EXPECT_FALSE(ecu_->commandsLost());
  EXPECT_EQ(ecu_->holdReason(), "brake on");
  EXPECT_TRUE(plant_->emergencyStopped());
  EXPECT_EQ(ecu_->functions().pto, BitState::kOn);
  ASSERT_TRUE(ecu_->functions().hitch_position_percent.has_value());
  EXPECT_DOUBLE_EQ(*ecu_->functions().hitch_position_percent, 20.0);
  TractorFunctionCommand release;  // only the brake changes; PTO and hitch stay
  release.brake = BitState::kOff;
  nav_bus_->send(encodeFrame(release, {kNavigatorAddress, kGlobalAddress, {}}));
  drive(0.1, 0.0, 1.0);
  EXPECT_FALSE(ecu_->holding());
  EXPECT_EQ(ecu_->functions().pto, BitState::kOn);
}

TEST_F(EcuStubTest, SendsTheConfiguredSpeedReportsAllWithThePlantSpeed) {
  // A tractor with a radar: all three speed reports. (The fixture's default ECU sends the machine
  // selected and the wheel-based speed only.)
  EcuStubOptions o;
  o.send_ground_based_speed = true;
  ecu_ = std::make_unique<EcuStub>(*ecu_bus_, *plant_, o);
  FrameDecoder nav_decoder(DecoderOptions{kNavigatorAddress, {kTractorEcuAddress}, {}});
  int cycles = 0, matching = 0;
  for (int i = 0; i < 600; ++i) {  // 6 s: standstill, then accelerating to 1 m/s
    if (i % 10 == 0) sendCommands(0.0, 1.0);
    ecu_->step(0.01);
    std::optional<MachineSelectedSpeed> mss;
    std::optional<GroundBasedSpeedDistance> ground;
    std::optional<WheelBasedSpeedDistance> wheel;
    can_frame f{};
    while (nav_bus_->receive(f, 0ms)) {
      const DecodeResult r = nav_decoder.decode(f);
      ASSERT_TRUE(r.ok()) << r.detail;
      if (const auto* m = std::get_if<MachineSelectedSpeed>(&r.frame->message)) mss = *m;
      if (const auto* g = std::get_if<GroundBasedSpeedDistance>(&r.frame->message)) ground = *g;
      if (const auto* w = std::get_if<WheelBasedSpeedDistance>(&r.frame->message)) wheel = *w;
    }
    if (!mss && !ground && !wheel) continue;
    ++cycles;
    ASSERT_TRUE(mss && ground && wheel) << "a status cycle without all three reports at cycle " << i;
    EXPECT_EQ(mss->source, SpeedSource::kGroundBased);  // the ECU's choice with a radar
    // The same plant speed and odometer at the same 1 mm/s, 1 mm resolution.
    EXPECT_DOUBLE_EQ(mss->speed, wheel->speed);
    EXPECT_DOUBLE_EQ(ground->speed, wheel->speed);
    EXPECT_DOUBLE_EQ(mss->distance, wheel->distance);
    EXPECT_DOUBLE_EQ(ground->distance, wheel->distance);
    EXPECT_EQ(mss->direction, wheel->direction);
    EXPECT_EQ(ground->direction, wheel->direction);
    if (wheel->speed > 0.0) ++matching;
    if (ecu_->holding()) {
      EXPECT_EQ(mss->limit_status, LimitStatus::kOperatorLimited);
    } else {
      EXPECT_EQ(mss->limit_status, LimitStatus::kNotLimited);
      EXPECT_EQ(mss->exit_reason_code, 0);
    }
  }
  EXPECT_NEAR(cycles, 60, 1);
  EXPECT_GT(matching, 20);  // it did move
}

TEST_F(EcuStubTest, DefaultSpeedReportsAreMachineSelectedAndWheelBased) {
  FrameDecoder nav_decoder(DecoderOptions{kNavigatorAddress, {kTractorEcuAddress}, {}});
  std::map<std::uint32_t, int> per_pgn;
  for (int i = 0; i < 100; ++i) {
    if (i % 10 == 0) sendCommands(0.0, 1.0);
    ecu_->step(0.01);
    can_frame f{};
    while (nav_bus_->receive(f, 0ms)) {
      const DecodeResult r = nav_decoder.decode(f);
      ASSERT_TRUE(r.ok()) << r.detail;
      ++per_pgn[pgnOf(r.frame->message)];
      if (const auto* m = std::get_if<MachineSelectedSpeed>(&r.frame->message)) {
        EXPECT_EQ(m->source, SpeedSource::kWheelBased);
      }
    }
  }
  EXPECT_NEAR(per_pgn[MachineSelectedSpeed::kPgn], 10, 1);
  EXPECT_EQ(per_pgn[MachineSelectedSpeed::kPgn], per_pgn[WheelBasedSpeedDistance::kPgn]);
  EXPECT_EQ(per_pgn.count(GroundBasedSpeedDistance::kPgn), 0u);
}

TEST_F(EcuStubTest, AnUnlistedPgnIsCountedAsUnknownAndNeverApplied) {
  drive(3.0, 0.0, 1.0);
  // From the navigator: PGN 0xFF22 carrying what would be a brake-on function command in 0xFF20.
  nav_bus_->send(makeExtendedFrame(0x0CFF2280, {0x45, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}));
  ecu_->step(0.01);
  EXPECT_EQ(ecu_->counters().count(RejectReason::kUnknownPgn), 1u);
  EXPECT_NE(ecu_->functions().brake, BitState::kOn);
  EXPECT_FALSE(ecu_->holding());
}

TEST(EcuStubOptions, Validate) {
  EcuStubOptions o;
  EXPECT_NO_THROW(o.validate("ecu"));
  o.command_timeout = 0.0;
  EXPECT_THROW(o.validate("ecu"), InvalidInput);
  o = EcuStubOptions{};
  o.navigator_address = o.ecu_address;
  EXPECT_THROW(o.validate("ecu"), InvalidInput);
  o = EcuStubOptions{};
  o.ecu_address = 0xFF;
  EXPECT_THROW(o.validate("ecu"), InvalidInput);
  o = EcuStubOptions{};
  o.send_machine_selected_speed = false;
  o.send_wheel_based_speed = false;
  EXPECT_THROW(o.validate("ecu"), InvalidInput);  // no speed report at all
  o.send_ground_based_speed = true;
  EXPECT_NO_THROW(o.validate("ecu"));
}

namespace {
can_frame stopSwitch(std::uint8_t source, ImplementOperations state, std::uint8_t count) {
  StopAllImplementOperations m;
  m.state = state;
  m.transition_count = count;
  return encodeFrame(m, {source, kGlobalAddress, {}});
}
}  // namespace

TEST_F(EcuStubTest, EmergencyStopBrakesAtMaxDecelAndHoldsUntilTheNavigatorsPermit) {
  drive(15.0, 0.0, 1.0);
  ASSERT_NEAR(plant_->speed(), 1.0, 0.02);
  const double v0 = plant_->speed();
  nav_bus_->send(stopSwitch(kNavigatorAddress, ImplementOperations::kStop, 1));
  ecu_->step(0.01);
  EXPECT_TRUE(ecu_->emergencyStopped());
  EXPECT_TRUE(ecu_->holding());
  EXPECT_EQ(ecu_->holdReason(), "emergency stop");
  // Fresh guidance and speed commands keep coming (the navigator keeps its command cycle): they
  // do not release the latch. Standstill after v / max_decel, without the 1.8 s dead time.
  double t = 0.01;
  int cycles = 0;
  while (plant_->speed() > 0.0 && t < 10.0) {
    if (cycles++ % 10 == 0) sendCommands(0.0, 1.0);
    ecu_->step(0.01);
    t += 0.01;
  }
  EXPECT_LE(t, v0 / VehicleParams{}.max_decel + 0.02) << "braking took " << t << " s";
  drive(10.0, 0.0, 1.0);
  EXPECT_EQ(plant_->speed(), 0.0);
  // A permit from another node is no resume; only the navigator's permit releases the latch.
  nav_bus_->send(stopSwitch(0x2A, ImplementOperations::kPermit, 0));
  drive(1.0, 0.0, 1.0);
  EXPECT_TRUE(ecu_->emergencyStopped());
  nav_bus_->send(stopSwitch(kNavigatorAddress, ImplementOperations::kPermit, 1));
  ecu_->step(0.01);
  EXPECT_FALSE(ecu_->emergencyStopped());
  drive(5.0, 0.0, 1.0);
  EXPECT_GT(plant_->speed(), 0.5);  // drives again (after the plant's dead time)
}

TEST_F(EcuStubTest, AStopSwitchOfAnotherNodeHoldsUntilReleasedAndPermitted) {
  drive(15.0, 0.0, 1.0);
  nav_bus_->send(stopSwitch(0x2A, ImplementOperations::kStop, 1));  // a physical e-stop ECU
  ecu_->step(0.01);
  EXPECT_TRUE(ecu_->emergencyStopped());
  EXPECT_EQ(ecu_->emergencyStopSource(), 0x2A);
  EXPECT_EQ(ecu_->counters().count(RejectReason::kUnexpectedSource), 0u);
  // The navigator's permit while the button is still pressed: still held.
  nav_bus_->send(stopSwitch(kNavigatorAddress, ImplementOperations::kPermit, 0));
  drive(3.0, 0.0, 1.0);
  EXPECT_TRUE(ecu_->emergencyStopped());
  EXPECT_EQ(plant_->speed(), 0.0);
  nav_bus_->send(stopSwitch(0x2A, ImplementOperations::kPermit, 1));  // button released
  drive(1.0, 0.0, 1.0);
  EXPECT_TRUE(ecu_->emergencyStopped());  // releasing the button is no resume
  nav_bus_->send(stopSwitch(kNavigatorAddress, ImplementOperations::kPermit, 0));
  ecu_->step(0.01);
  EXPECT_FALSE(ecu_->emergencyStopped());
}
