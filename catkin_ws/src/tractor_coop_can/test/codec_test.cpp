// Codec tests. Byte vectors are worked out by hand from the ISO 11783-7 / J1939 scaling in the
// comments next to them (layouts: docs/can.md), not produced by the code under test.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "tractor_coop_can/CanFrame.hpp"
#include "tractor_coop_can/FrameDecoder.hpp"
#include "tractor_coop_can/IsoMessages.hpp"
#include "tractor_coop_can/J1939Id.hpp"
#include "tractor_coop_core/common/Validate.hpp"

using namespace tractor_coop::can;
using tractor_coop::InvalidInput;

namespace {

std::vector<std::uint8_t> bytes(const Payload& p) { return std::vector<std::uint8_t>(p.begin(), p.end()); }

can_frame frameWith(std::uint32_t id29, const std::vector<std::uint8_t>& data) { return makeExtendedFrame(id29, data); }

// Expects `fn` to throw InvalidInput whose message contains every one of `parts`.
template <class Fn>
void expectInvalid(Fn fn, std::initializer_list<const char*> parts) {
  try {
    fn();
    FAIL() << "no InvalidInput thrown";
  } catch (const InvalidInput& e) {
    for (const char* part : parts) EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(J1939Id, EncodesPdu1WithDestinationInPs) {
  // priority 3 -> 3 << 26 = 0x0C000000; PF 0xAD -> 0x00AD0000; DA 0xF0 -> 0xF000; SA 0x80.
  J1939Id id{3, GuidanceSystemCommand::kPgn, 0xF0, 0x80};
  EXPECT_EQ(encodeJ1939Id(id), 0x0CADF080u);
}

TEST(J1939Id, EncodesPdu2WithGroupExtension) {
  // priority 3, PF 0xFE, PS 0x48 (part of PGN 0xFE48), SA 0xF0 -> 0x0CFE48F0.
  J1939Id id{3, WheelBasedSpeedDistance::kPgn, kGlobalAddress, 0xF0};
  EXPECT_EQ(encodeJ1939Id(id), 0x0CFE48F0u);
}

TEST(J1939Id, DecodesTheDesignExampleId) {
  // 0x18AD00F0: bits 28..26 = 110b = 6, PF 0xAD (PDU1), PS 0x00 = destination, SA 0xF0.
  const auto id = decodeJ1939Id(0x18AD00F0);
  ASSERT_TRUE(id.has_value());
  EXPECT_EQ(id->priority, 6);
  EXPECT_EQ(id->pgn, 0xAD00u);
  EXPECT_EQ(id->destination, 0x00);
  EXPECT_EQ(id->source, 0xF0);
}

TEST(J1939Id, Pdu2DecodesToGlobalDestination) {
  const auto id = decodeJ1939Id(0x0CFD4380);
  ASSERT_TRUE(id.has_value());
  EXPECT_EQ(id->pgn, 0xFD43u);
  EXPECT_EQ(id->destination, kGlobalAddress);
  EXPECT_EQ(id->source, 0x80);
}

TEST(J1939Id, RejectsInvalidFields) {
  expectInvalid([] { encodeJ1939Id(J1939Id{8, 0xAD00, 0xF0, 0x80}); }, {"priority", "8"});
  expectInvalid([] { encodeJ1939Id(J1939Id{3, 0xAD12, 0xF0, 0x80}); }, {"PGN", "0xAD12"});
  expectInvalid([] { encodeJ1939Id(J1939Id{3, 0xFE48, 0x27, 0xF0}); }, {"PDU2", "0x27"});
  expectInvalid([] { encodeJ1939Id(J1939Id{3, 0x2AD00, 0xF0, 0x80}); }, {"PGN", "0x2AD00"});
  EXPECT_FALSE(decodeJ1939Id(0x0EADF080).has_value());  // EDP (bit 25) set
  EXPECT_FALSE(decodeJ1939Id(0x20000000).has_value());  // 30 bits
}

TEST(Curvature, ConvertsRep103ToIsoAtTheBoundary) {
  // raw = (kappa_iso_km + 8032) / 0.25, kappa_iso_km = -1000 * kappa_rep103 (ISO: + = right).
  EXPECT_EQ(toIsoCurvatureRaw("k", 0.0), 32128);       // 8032 * 4
  EXPECT_EQ(toIsoCurvatureRaw("k", 0.1), 31728);       // left, R = 10 m: (-100 + 8032) * 4
  EXPECT_EQ(toIsoCurvatureRaw("k", -0.25), 33128);     // right, R = 4 m: (250 + 8032) * 4
  EXPECT_EQ(toIsoCurvatureRaw("k", 8.032), 0);         // -8032 km^-1, the lowest code
  EXPECT_EQ(toIsoCurvatureRaw("k", -8.03175), 0xFAFF); // 8031.75 km^-1, the highest valid code
  EXPECT_DOUBLE_EQ(fromIsoCurvatureRaw(31728), 0.1);
  EXPECT_DOUBLE_EQ(fromIsoCurvatureRaw(33128), -0.25);
  EXPECT_DOUBLE_EQ(fromIsoCurvatureRaw(0), 8.032);
  expectInvalid([] { toIsoCurvatureRaw("GuidanceSystemCommand.curvature", 8.1); },
                {"GuidanceSystemCommand.curvature", "8.1"});
  expectInvalid([] { toIsoCurvatureRaw("c", -8.04); }, {"c", "-8.04"});
  expectInvalid([] { toIsoCurvatureRaw("c", std::nan("")); }, {"c", "nan"});
}

TEST(GuidanceSystemCommand, StraightIntendedToSteerBytes) {
  // curvature 0 -> raw 0x7D80 little endian 80 7D; byte 2 = 0xFC | 01 (intended to steer) = FD.
  GuidanceSystemCommand m{0.0, CurvatureCommandStatus::kIntendedToSteer};
  EXPECT_EQ(bytes(m.encode()), (std::vector<std::uint8_t>{0x80, 0x7D, 0xFD, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}));
}

TEST(GuidanceSystemCommand, LeftTurnBytesAndDecode) {
  // +0.1 1/m (left, REP 103) = -100 km^-1 ISO -> raw 31728 = 0x7BF0 -> F0 7B; not intended -> FC.
  GuidanceSystemCommand m{0.1, CurvatureCommandStatus::kNotIntendedToSteer};
  const std::vector<std::uint8_t> expected{0xF0, 0x7B, 0xFC, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF};
  EXPECT_EQ(bytes(m.encode()), expected);
  Payload p;
  std::copy(expected.begin(), expected.end(), p.begin());
  const auto back = GuidanceSystemCommand::decode(p);
  ASSERT_TRUE(back.has_value());
  EXPECT_DOUBLE_EQ(back->curvature, 0.1);
  EXPECT_EQ(back->status, CurvatureCommandStatus::kNotIntendedToSteer);
}

TEST(GuidanceSystemCommand, DecodesRightTurnFromIsoBytes) {
  // 68 81 = 0x8168 = 33128 -> 33128 * 0.25 - 8032 = +250 km^-1 (ISO right) = -0.25 1/m REP 103.
  Payload p{0x68, 0x81, 0xFD, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF};
  const auto m = GuidanceSystemCommand::decode(p);
  ASSERT_TRUE(m.has_value());
  EXPECT_DOUBLE_EQ(m->curvature, -0.25);
  EXPECT_EQ(m->status, CurvatureCommandStatus::kIntendedToSteer);
}

TEST(GuidanceSystemCommand, FullFrameId) {
  // Navigator 0x80 -> tractor ECU 0xF0, priority 3: id 0x0CADF080 with CAN_EFF_FLAG, DLC 8.
  const can_frame f = encodeFrame(GuidanceSystemCommand{0.0, CurvatureCommandStatus::kIntendedToSteer}, {0x80, 0xF0, {}});
  EXPECT_EQ(f.can_id, 0x0CADF080u | CAN_EFF_FLAG);
  EXPECT_EQ(f.can_dlc, 8);
  EXPECT_EQ(formatFrame(f), "0CADF080#807DFDFFFFFFFFFF");
}

TEST(GuidanceMachineInfo, Bytes) {
  // -0.05 1/m (right, R = 20 m) = +50 km^-1 -> raw (50 + 8032) * 4 = 32328 = 0x7E48 -> 48 7E.
  // byte 2: lockout 00 | readiness 01 << 2 | input position 00 << 4 | reset 00 << 6 = 0x04.
  // byte 3: limit status 000 << 5 | reserved 11111 = 0x1F. byte 4: exit code 0x3F | remote 11 << 6 = FF.
  GuidanceMachineInfo m;
  m.estimated_curvature = -0.05;
  m.mechanical_system_lockout = BitState::kOff;
  m.steering_readiness = BitState::kOn;
  m.steering_input_position = BitState::kOff;
  m.request_reset_command_status = BitState::kOff;
  m.limit_status = LimitStatus::kNotLimited;
  m.exit_reason_code = 0x3F;
  m.remote_engage_switch = BitState::kNotAvailable;
  EXPECT_EQ(bytes(m.encode()), (std::vector<std::uint8_t>{0x48, 0x7E, 0x04, 0x1F, 0xFF, 0xFF, 0xFF, 0xFF}));
}

TEST(GuidanceMachineInfo, DecodesFieldsAndRejectsReservedLimitStatus) {
  // byte 2 = 0xE1: lockout 01, readiness 00, input 10, reset 11; byte 3 = 0xDF: limit 110 = fault;
  // byte 4 = 0x45: exit code 5, remote engage 01.
  Payload p{0x80, 0x7D, 0xE1, 0xDF, 0x45, 0xFF, 0xFF, 0xFF};
  const auto m = GuidanceMachineInfo::decode(p);
  ASSERT_TRUE(m.has_value());
  EXPECT_DOUBLE_EQ(m->estimated_curvature, 0.0);
  EXPECT_EQ(m->mechanical_system_lockout, BitState::kOn);
  EXPECT_EQ(m->steering_readiness, BitState::kOff);
  EXPECT_EQ(m->steering_input_position, BitState::kError);
  EXPECT_EQ(m->request_reset_command_status, BitState::kNotAvailable);
  EXPECT_EQ(m->limit_status, LimitStatus::kNonRecoverableFault);
  EXPECT_EQ(m->exit_reason_code, 5);
  EXPECT_EQ(m->remote_engage_switch, BitState::kOn);
  p[3] = 0x9F;  // limit status 100 = reserved
  std::string problem;
  EXPECT_FALSE(GuidanceMachineInfo::decode(p, &problem).has_value());
  EXPECT_NE(problem.find("reserved"), std::string::npos);
}

TEST(MachineSelectedSpeedCommand, Bytes) {
  // 2.5 m/s = 2500 mm/s = 0x09C4 -> C4 09; limit 3.0 m/s = 3000 = 0x0BB8 -> B8 0B;
  // bytes 4..6 not used (FF); byte 7 = 0xFC | direction 01 (forward) = FD.
  MachineSelectedSpeedCommand m{2.5, 3.0, MachineDirection::kForward};
  EXPECT_EQ(bytes(m.encode()), (std::vector<std::uint8_t>{0xC4, 0x09, 0xB8, 0x0B, 0xFF, 0xFF, 0xFF, 0xFD}));
  m.direction = MachineDirection::kReverse;  // 00 -> byte 7 = FC
  EXPECT_EQ(m.encode()[7], 0xFC);
  const can_frame f = encodeFrame(m, {0x80, kGlobalAddress, {}});
  EXPECT_EQ(f.can_id, 0x0CFD4380u | CAN_EFF_FLAG);  // priority 3, PGN 0xFD43, SA 0x80
}

TEST(MachineSelectedSpeedCommand, RejectsUnencodableSpeeds) {
  expectInvalid([] { (MachineSelectedSpeedCommand{-0.1, 3.0, MachineDirection::kForward}).encode(); },
                {"MachineSelectedSpeedCommand.speed_setpoint", "-0.1"});
  expectInvalid([] { (MachineSelectedSpeedCommand{1.0, 64.3, MachineDirection::kForward}).encode(); },
                {"MachineSelectedSpeedCommand.speed_limit", "64.3"});
  // 64.255 m/s = 0xFAFF, the largest valid code.
  EXPECT_EQ((MachineSelectedSpeedCommand{64.255, 0.0, MachineDirection::kForward}).encode()[1], 0xFA);
}

TEST(WheelBasedSpeedDistance, Bytes) {
  // 1.234 m/s = 1234 = 0x04D2 -> D2 04; 123456.789 m = 123456789 mm = 0x075BCD15 -> 15 CD 5B 07;
  // byte 6 max time of tractor power FF; byte 7: forward 01 | key not off 01 << 2 | start/stop
  // n/a 11 << 4 | operator reversed 00 << 6 = 0x35.
  WheelBasedSpeedDistance m;
  m.speed = 1.234;
  m.distance = 123456.789;
  m.max_time_of_tractor_power_min = 0xFF;
  m.direction = MachineDirection::kForward;
  m.key_switch = BitState::kOn;
  m.implement_start_stop = BitState::kNotAvailable;
  m.operator_direction_reversed = BitState::kOff;
  EXPECT_EQ(bytes(m.encode()), (std::vector<std::uint8_t>{0xD2, 0x04, 0x15, 0xCD, 0x5B, 0x07, 0xFF, 0x35}));
  const auto back = WheelBasedSpeedDistance::decode(m.encode());
  ASSERT_TRUE(back.has_value());
  EXPECT_NEAR(back->speed, 1.234, 1e-12);
  EXPECT_NEAR(back->distance, 123456.789, 1e-6);
  EXPECT_EQ(back->key_switch, BitState::kOn);
}

TEST(WheelBasedSpeedDistance, RejectsErrorCodesOnDecode) {
  Payload p{0x00, 0xFE, 0, 0, 0, 0, 0xFF, 0xFD};  // speed 0xFE00: J1939 error indicator
  std::string problem;
  EXPECT_FALSE(WheelBasedSpeedDistance::decode(p, &problem).has_value());
  EXPECT_NE(problem.find("0xFE00"), std::string::npos);
  Payload q{0x00, 0x00, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFD};  // distance not available
  EXPECT_FALSE(WheelBasedSpeedDistance::decode(q).has_value());
}

TEST(TractorFunctions, CommandBytes) {
  // byte 0: shuttle forward 01 | PTO on 01 << 2 | engine stop off 00 << 4 | brake off 00 << 6 = 05;
  // byte 1: hitch 50 % / 0.4 = 125 = 7D; byte 2: gear 3; bytes 3-4: 1800 rpm / 0.125 = 14400 =
  // 0x3840 -> 40 38; bytes 5-7 FF.
  TractorFunctionCommand m;
  m.shuttle = ShuttleDirection::kForward;
  m.pto = BitState::kOn;
  m.engine_stop = BitState::kOff;
  m.brake = BitState::kOff;
  m.hitch_position_percent = 50.0;
  m.gear = 3;
  m.engine_speed_rpm = 1800.0;
  EXPECT_EQ(bytes(m.encode()), (std::vector<std::uint8_t>{0x05, 0x7D, 0x03, 0x40, 0x38, 0xFF, 0xFF, 0xFF}));
  const can_frame f = encodeFrame(m, {0x80, kGlobalAddress, {}});
  EXPECT_EQ(f.can_id, 0x0CFF2080u | CAN_EFF_FLAG);  // priority 3, proprietary B PGN 0xFF20
}

TEST(TractorFunctions, AllNoChangeIsAllOnes) {
  TractorFunctionCommand m;  // defaults: no change everywhere
  EXPECT_EQ(bytes(m.encode()), std::vector<std::uint8_t>(8, 0xFF));
  const auto back = TractorFunctionCommand::decode(m.encode());
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->shuttle, ShuttleDirection::kNoChange);
  EXPECT_FALSE(back->hitch_position_percent.has_value());
  EXPECT_FALSE(back->gear.has_value());
  EXPECT_FALSE(back->engine_speed_rpm.has_value());
}

TEST(TractorFunctions, RejectsOutOfRange) {
  TractorFunctionCommand m;
  m.hitch_position_percent = 100.5;
  expectInvalid([&] { m.encode(); }, {"TractorFunctionCommand.hitch_position_percent", "100.5"});
  m.hitch_position_percent.reset();
  m.gear = 32;
  expectInvalid([&] { m.encode(); }, {"TractorFunctionCommand.gear", "32"});
  Payload p{0xFF, 251, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF};  // hitch 251 > 250 (100 %)
  EXPECT_FALSE(TractorFunctionCommand::decode(p).has_value());
  Payload q{0xFF, 0xFF, 0xFF, 0x00, 0xFB, 0xFF, 0xFF, 0xFF};  // engine speed 0xFB00 reserved
  EXPECT_FALSE(TractorFunctionStatus::decode(q).has_value());
}

TEST(RoundTrip, RandomMessagesSurviveEncodeAndDecodeWithinHalfABit) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> curv(-8.03, 8.03), speed(0.0, 64.0), dist(0.0, 4.0e6), pct(0.0, 100.0),
      rpm(0.0, 8000.0);
  FrameDecoder decoder;
  for (int i = 0; i < 500; ++i) {
    const GuidanceSystemCommand g{curv(rng), static_cast<CurvatureCommandStatus>(i % 4)};
    const auto dg = decoder.decode(encodeFrame(g, {0x80, 0xF0, {}}));
    ASSERT_TRUE(dg.ok()) << dg.detail;
    const auto& g2 = std::get<GuidanceSystemCommand>(dg.frame->message);
    EXPECT_NEAR(g2.curvature, g.curvature, 0.000125 + 1e-12);  // half of 0.25 km^-1
    EXPECT_EQ(g2.status, g.status);
    EXPECT_EQ(dg.frame->id.source, 0x80);
    EXPECT_EQ(dg.frame->id.destination, 0xF0);

    WheelBasedSpeedDistance w;
    w.speed = speed(rng);
    w.distance = dist(rng);
    w.direction = static_cast<MachineDirection>(i % 4);
    w.key_switch = static_cast<BitState>((i / 4) % 4);
    const auto dw = decoder.decode(encodeFrame(w, {0xF0, kGlobalAddress, {}}));
    ASSERT_TRUE(dw.ok()) << dw.detail;
    const auto& w2 = std::get<WheelBasedSpeedDistance>(dw.frame->message);
    EXPECT_NEAR(w2.speed, w.speed, 0.0005 + 1e-12);
    EXPECT_NEAR(w2.distance, w.distance, 0.0005 + 1e-9);
    EXPECT_EQ(w2.direction, w.direction);
    EXPECT_EQ(w2.key_switch, w.key_switch);

    const MachineSelectedSpeedCommand s{speed(rng), speed(rng), static_cast<MachineDirection>(i % 2)};
    const auto ds = decoder.decode(encodeFrame(s, {0x80, kGlobalAddress, {}}));
    ASSERT_TRUE(ds.ok()) << ds.detail;
    EXPECT_NEAR(std::get<MachineSelectedSpeedCommand>(ds.frame->message).speed_setpoint, s.speed_setpoint, 0.0005 + 1e-12);
    EXPECT_NEAR(std::get<MachineSelectedSpeedCommand>(ds.frame->message).speed_limit, s.speed_limit, 0.0005 + 1e-12);

    TractorFunctionStatus t;
    t.shuttle = static_cast<ShuttleDirection>(i % 4);
    t.brake = static_cast<BitState>((i / 2) % 4);
    if (i % 3) t.hitch_position_percent = pct(rng);
    if (i % 5) t.engine_speed_rpm = rpm(rng);
    if (i % 7) t.gear = static_cast<std::uint8_t>(i % 32);
    const auto dt = decoder.decode(encodeFrame(t, {0xF0, kGlobalAddress, {}}));
    ASSERT_TRUE(dt.ok()) << dt.detail;
    const auto& t2 = std::get<TractorFunctionStatus>(dt.frame->message);
    EXPECT_EQ(t2.shuttle, t.shuttle);
    EXPECT_EQ(t2.brake, t.brake);
    ASSERT_EQ(t2.hitch_position_percent.has_value(), t.hitch_position_percent.has_value());
    if (t.hitch_position_percent) {
      EXPECT_NEAR(*t2.hitch_position_percent, *t.hitch_position_percent, 0.2 + 1e-9);
    }
    ASSERT_EQ(t2.engine_speed_rpm.has_value(), t.engine_speed_rpm.has_value());
    if (t.engine_speed_rpm) {
      EXPECT_NEAR(*t2.engine_speed_rpm, *t.engine_speed_rpm, 0.0625 + 1e-9);
    }
    EXPECT_EQ(t2.gear, t.gear);
  }
  EXPECT_EQ(decoder.counters().accepted, 2000u);
  EXPECT_EQ(decoder.counters().totalRejected(), 0u);
}

// ISO 11783-7 All Implements Stop Operations Switch State, PGN 0xFD02 (64770), PDU2 broadcast:
// bytes 0-5 reserved (FF), byte 6 = permit->stop transitions since power up, byte 7 bits 0-1 =
// SPN 5140 (00 stop, 01 permit), bits 2-7 reserved (1s). Layout as AgIsoStack++'s
// isobus_shortcut_button_interface.cpp sends it (0xFC | state).
TEST(StopAllImplementOperations, StopAndPermitBytesAndTheFrameId) {
  StopAllImplementOperations stop;
  stop.state = ImplementOperations::kStop;
  stop.transition_count = 1;
  EXPECT_EQ(bytes(stop.encode()), (std::vector<std::uint8_t>{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x01, 0xFC}));
  StopAllImplementOperations permit;
  permit.state = ImplementOperations::kPermit;
  permit.transition_count = 7;
  EXPECT_EQ(bytes(permit.encode()), (std::vector<std::uint8_t>{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x07, 0xFD}));
  // Priority 3, PGN 0xFD02, from the navigator 0x80: 3 << 26 | 0xFD02 << 8 | 0x80 = 0x0CFD0280.
  const can_frame f = encodeFrame(stop, Addressing{0x80, kGlobalAddress, {}});
  EXPECT_EQ(f.can_id, 0x0CFD0280u | CAN_EFF_FLAG);
  EXPECT_EQ(pgnName(StopAllImplementOperations::kPgn), "StopAllImplementOperations");
  // Decode: every state code is meaningful; error stops (fail safe), n/a says nothing.
  const auto d = StopAllImplementOperations::decode({0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x2A, 0xFC});
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->state, ImplementOperations::kStop);
  EXPECT_EQ(d->transition_count, 0x2A);
  EXPECT_TRUE(d->stops());
  EXPECT_TRUE(StopAllImplementOperations::decode({0, 0, 0, 0, 0, 0, 0, 0xFE})->stops());   // error
  EXPECT_FALSE(StopAllImplementOperations::decode({0, 0, 0, 0, 0, 0, 0, 0xFF})->stops());  // n/a
  EXPECT_FALSE(StopAllImplementOperations::decode({0, 0, 0, 0, 0, 0, 0, 0xFD})->stops());  // permit
  StopAllImplementOperations bad;
  bad.state = static_cast<ImplementOperations>(4);
  expectInvalid([&] { bad.encode(); }, {"StopAllImplementOperations.state", "4"});
}

TEST(FrameDecoder, StopSwitchFramesAreAcceptedFromAnySourceButNothingElseIs) {
  DecoderOptions options;
  options.own_address = 0xF0;
  options.accepted_sources = {0x80};
  options.any_source_pgns = {StopAllImplementOperations::kPgn};
  FrameDecoder decoder(options);
  // A physical e-stop ECU at 0x2A: 0x0CFD022A.
  const DecodeResult r = decoder.decode(frameWith(0x0CFD022A, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x01, 0xFC}));
  ASSERT_TRUE(r.ok()) << r.detail;
  EXPECT_EQ(r.frame->id.source, 0x2A);
  EXPECT_TRUE(std::get<StopAllImplementOperations>(r.frame->message).stops());
  // A speed command from 0x2A is still refused.
  const DecodeResult cmd = decoder.decode(frameWith(0x0CFD432A, {0xC4, 0x09, 0xB8, 0x0B, 0xFF, 0xFF, 0xFF, 0xFD}));
  EXPECT_FALSE(cmd.ok());
  EXPECT_EQ(cmd.reason, RejectReason::kUnexpectedSource);
  // Without any_source_pgns the stop switch from 0x2A is refused like anything else.
  FrameDecoder strict(DecoderOptions{0xF0, {0x80}, {}});
  EXPECT_EQ(strict.decode(frameWith(0x0CFD022A, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x01, 0xFC})).reason,
            RejectReason::kUnexpectedSource);
  // DLC 7 is rejected.
  EXPECT_EQ(decoder.decode(frameWith(0x0CFD022A, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x01})).reason, RejectReason::kBadDlc);
}

TEST(FrameDecoder, RejectsAndCountsEachReasonWithoutAMessage) {
  DecoderOptions options;
  options.own_address = 0xF0;
  options.accepted_sources = {0x80};
  FrameDecoder decoder(options);
  const std::vector<std::uint8_t> straight{0x80, 0x7D, 0xFD, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF};

  // Accepted: GSC 0x80 -> 0xF0, and the same to the global address.
  EXPECT_TRUE(decoder.decode(frameWith(0x0CADF080, straight)).ok());
  EXPECT_TRUE(decoder.decode(frameWith(0x0CADFF80, straight)).ok());

  auto expectReject = [&](const can_frame& f, RejectReason reason) {
    const DecodeResult r = decoder.decode(f);
    EXPECT_FALSE(r.ok()) << formatFrame(f);
    EXPECT_FALSE(r.frame.has_value());
    EXPECT_EQ(r.reason, reason) << r.detail;
    EXPECT_FALSE(r.detail.empty());
  };
  // DLC 7 instead of 8.
  expectReject(frameWith(0x0CADF080, {0x80, 0x7D, 0xFD, 0xFF, 0xFF, 0xFF, 0xFF}), RejectReason::kBadDlc);
  // PGN 0xFEF1 (cruise control / vehicle speed): not ours.
  expectReject(frameWith(0x18FEF100, straight), RejectReason::kUnknownPgn);
  // 11-bit id, remote request, EDP bit set.
  expectReject(makeStandardFrame(0x123, straight), RejectReason::kBadId);
  can_frame rtr = frameWith(0x0CADF080, {});
  rtr.can_id |= CAN_RTR_FLAG;
  expectReject(rtr, RejectReason::kBadId);
  expectReject(frameWith(0x0EADF080, straight), RejectReason::kBadId);
  // Curvature 0xFFFF = not available: never applied as a steering command.
  expectReject(frameWith(0x0CADF080, {0xFF, 0xFF, 0xFD, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}), RejectReason::kOutOfRange);
  // For another destination (0x27), and from an unknown source (0x81).
  expectReject(frameWith(0x0CAD2780, straight), RejectReason::kNotAddressedToUs);
  expectReject(frameWith(0x0CADF081, straight), RejectReason::kUnexpectedSource);

  const DecodeCounters& c = decoder.counters();
  EXPECT_EQ(c.accepted, 2u);
  EXPECT_EQ(c.count(RejectReason::kBadDlc), 1u);
  EXPECT_EQ(c.count(RejectReason::kUnknownPgn), 1u);
  EXPECT_EQ(c.count(RejectReason::kBadId), 3u);
  EXPECT_EQ(c.count(RejectReason::kOutOfRange), 1u);
  EXPECT_EQ(c.count(RejectReason::kNotAddressedToUs), 1u);
  EXPECT_EQ(c.count(RejectReason::kUnexpectedSource), 1u);
  EXPECT_EQ(c.totalRejected(), 8u);
  EXPECT_STREQ(rejectReasonName(RejectReason::kBadDlc), "bad_dlc");
}

TEST(CanFrame, ValidatesIdsBeforeSending) {
  expectInvalid([] { makeExtendedFrame(0x20000000, {}); }, {"extended CAN id", "0x20000000"});
  expectInvalid([] { makeStandardFrame(0x800, {}); }, {"standard CAN id", "0x800"});
  expectInvalid([] { makeStandardFrame(0x100, std::vector<std::uint8_t>(9, 0)); }, {"data length", "9"});
  can_frame f{};
  f.can_id = 0x800;  // 12 bits without CAN_EFF_FLAG
  EXPECT_NE(frameSendProblem(f).find("11 bits"), std::string::npos);
  f.can_id = 0x1FFFFFFF | CAN_EFF_FLAG;
  EXPECT_EQ(frameSendProblem(f), "");
  f.can_dlc = 9;
  EXPECT_NE(frameSendProblem(f).find("DLC 9"), std::string::npos);
  f.can_dlc = 0;
  f.can_id = CAN_ERR_FLAG | 0x40;
  EXPECT_FALSE(frameSendProblem(f).empty());
}

TEST(CanFrame, FormatsAndParsesCandumpFrameText) {
  EXPECT_EQ(formatFrame(makeStandardFrame(0x123, {0xDE, 0xAD, 0xBE, 0xEF})), "123#DEADBEEF");
  EXPECT_EQ(formatFrame(makeExtendedFrame(0x18FEF100, {})), "18FEF100#");
  can_frame rtr = makeStandardFrame(0x7FF, {});
  rtr.can_id |= CAN_RTR_FLAG;
  EXPECT_EQ(formatFrame(rtr), "7FF#R");
  for (const char* text : {"123#DEADBEEF", "18FEF100#", "7FF#R", "0CADF080#807DFDFFFFFFFFFF"}) {
    EXPECT_EQ(formatFrame(parseFrame(text)), text);
  }
  expectInvalid([] { parseFrame("12#00"); }, {"'12#00'"});
  expectInvalid([] { parseFrame("123#0"); }, {"'123#0'"});
  expectInvalid([] { parseFrame("123#GG"); }, {"'123#GG'"});
  expectInvalid([] { parseFrame("1234"); }, {"'1234'"});
}

TEST(Filters, SocketCanSemantics) {
  const can_frame gsc = frameWith(0x0CADF080, {1});
  const can_frame wbsd = frameWith(0x0CFE48F0, {1});
  // Exact 29-bit id (mask includes CAN_EFF_FLAG so 11-bit frames do not match).
  std::vector<can_filter> exact{{0x0CADF080 | CAN_EFF_FLAG, CAN_EFF_MASK | CAN_EFF_FLAG}};
  EXPECT_TRUE(passesFilters(gsc, exact));
  EXPECT_FALSE(passesFilters(wbsd, exact));
  // By PGN, any source and priority: mask bits 25..8.
  std::vector<can_filter> by_pgn{{(0xFE48u << 8) | CAN_EFF_FLAG, 0x03FFFF00u | CAN_EFF_FLAG}};
  EXPECT_TRUE(passesFilters(wbsd, by_pgn));
  EXPECT_TRUE(passesFilters(frameWith(0x18FE4801, {}), by_pgn));
  EXPECT_FALSE(passesFilters(gsc, by_pgn));
  // Inverted: everything except that PGN.
  std::vector<can_filter> inverted{{(0xFE48u << 8) | CAN_EFF_FLAG | CAN_INV_FILTER, 0x03FFFF00u | CAN_EFF_FLAG}};
  EXPECT_FALSE(passesFilters(wbsd, inverted));
  EXPECT_TRUE(passesFilters(gsc, inverted));
  // Accept-all passes data frames, not error frames; an empty set passes nothing.
  EXPECT_TRUE(passesFilters(gsc, acceptAllFilters()));
  can_frame err{};
  err.can_id = CAN_ERR_FLAG | 0x40;
  EXPECT_FALSE(passesFilters(err, acceptAllFilters()));
  EXPECT_FALSE(passesFilters(gsc, {}));
}

// The registry (IsoMessage): every registered type goes out and comes back as itself through its
// PGN, with its name and length; a PGN no type carries is an unknown frame, never another message.
namespace {
template <std::size_t... I>
void expectEveryTypeRoundTrips(std::index_sequence<I...>) {
  (
      [] {
        using T = std::variant_alternative_t<I, IsoMessage>;
        const can_frame f = encodeFrame(T{}, {0xF0, kGlobalAddress, {}});
        EXPECT_EQ(f.can_dlc, T::kLength) << T::kName;
        EXPECT_TRUE(knownPgn(T::kPgn)) << T::kName;
        EXPECT_EQ(pgnName(T::kPgn), T::kName);
        EXPECT_EQ(pgnLength(T::kPgn), std::optional<std::uint8_t>(T::kLength));
        const DecodeResult r = decodeFrame(f, DecoderOptions{});
        ASSERT_TRUE(r.ok()) << T::kName << ": " << r.detail;
        EXPECT_TRUE(std::holds_alternative<T>(r.frame->message)) << T::kName;
        EXPECT_EQ(pgnOf(r.frame->message), T::kPgn);
      }(),
      ...);
}
}  // namespace

TEST(Registry, EveryRegisteredTypeDecodesAsItselfThroughItsPgn) {
  expectEveryTypeRoundTrips(std::make_index_sequence<std::variant_size_v<IsoMessage>>{});
}

TEST(Registry, AnUnlistedPgnIsCountedAsUnknownNeverAsAnotherMessage) {
  // 0xFF22 sits next to our function status 0xFF21 (the old decoder's fall-through went there);
  // 0xFEF1 is cruise control / vehicle speed, 0xFE47 a PDU2 neighbour of the wheel-based speed.
  FrameDecoder decoder;
  const std::vector<std::uint8_t> payload{0x05, 0x7D, 0x03, 0x40, 0x38, 0xFF, 0xFF, 0xFF};
  for (std::uint32_t id : {0x18FF22F0u, 0x18FEF1F0u, 0x0CFE47F0u}) {
    const DecodeResult r = decoder.decode(frameWith(id, payload));
    EXPECT_FALSE(r.ok());
    EXPECT_EQ(r.reason, RejectReason::kUnknownPgn) << r.detail;
    EXPECT_NE(r.detail.find("PGN 0x"), std::string::npos) << r.detail;
  }
  EXPECT_EQ(decoder.counters().count(RejectReason::kUnknownPgn), 3u);
  EXPECT_EQ(decoder.counters().accepted, 0u);
  EXPECT_FALSE(knownPgn(0xFF22));
  EXPECT_EQ(pgnName(0xFF22), "PGN 0xFF22");
  EXPECT_FALSE(pgnLength(0xFF22).has_value());
  std::string problem;
  EXPECT_FALSE(decodePayload(0xFF22, Payload{}, &problem).has_value());
  EXPECT_NE(problem.find("0xFF22"), std::string::npos);
  // The diagnostics rows name the reason.
  bool found = false;
  for (const auto& [name, count] : decoder.counters().diagnosticRows()) {
    if (name == "frames rejected unknown_pgn") {
      found = true;
      EXPECT_EQ(count, 3u);
    }
  }
  EXPECT_TRUE(found);
}

TEST(HostileFrames, EverySpeedReportRefusesErrorAndNotAvailableCodes) {
  // Speed 0xFE00 (J1939 error indicator), speed 0xFFFF (n/a), distance 0xFF000000 (n/a) and, for
  // the machine selected speed, the reserved speed sources 5, 6 and limit statuses 4, 5: refused,
  // counted, no message.
  FrameDecoder decoder;
  const std::vector<std::uint32_t> ids{0x0CF022F0, 0x0CFE49F0, 0x0CFE48F0};
  const std::vector<std::vector<std::uint8_t>> bad{{0x00, 0xFE, 0, 0, 0, 0, 0xFF, 0xFD},
                                                   {0xFF, 0xFF, 0, 0, 0, 0, 0xFF, 0xFD},
                                                   {0x10, 0x00, 0x00, 0x00, 0x00, 0xFF, 0xFF, 0xFD}};
  for (std::uint32_t id : ids) {
    for (const auto& data : bad) {
      const DecodeResult r = decoder.decode(frameWith(id, data));
      EXPECT_FALSE(r.ok()) << formatFrame(frameWith(id, data));
      EXPECT_EQ(r.reason, RejectReason::kOutOfRange) << r.detail;
    }
    // DLC 7: refused before any field is read.
    EXPECT_EQ(decoder.decode(frameWith(id, {0x10, 0x00, 0, 0, 0, 0, 0xFF})).reason, RejectReason::kBadDlc);
  }
  // Byte 7 of the machine selected speed: forward 01 | source << 2 | limit << 5.
  for (std::uint8_t source : {5, 6}) {
    const auto b7 = static_cast<std::uint8_t>(0x01 | (source << 2));
    EXPECT_EQ(decoder.decode(frameWith(0x0CF022F0, {0x10, 0x00, 0, 0, 0, 0, 0xFF, b7})).reason, RejectReason::kOutOfRange);
  }
  for (std::uint8_t limit : {4, 5}) {
    const auto b7 = static_cast<std::uint8_t>(0x01 | (limit << 5));
    EXPECT_EQ(decoder.decode(frameWith(0x0CF022F0, {0x10, 0x00, 0, 0, 0, 0, 0xFF, b7})).reason, RejectReason::kOutOfRange);
  }
  EXPECT_EQ(decoder.counters().accepted, 0u);
  EXPECT_EQ(decoder.counters().count(RejectReason::kOutOfRange), 13u);
  EXPECT_EQ(decoder.counters().count(RejectReason::kBadDlc), 3u);
  // The encoder refuses the reserved codes too, naming the field.
  MachineSelectedSpeed m;
  m.source = static_cast<SpeedSource>(5);
  expectInvalid([&] { m.encode(); }, {"MachineSelectedSpeed.source", "5"});
  m.source = SpeedSource::kWheelBased;
  m.limit_status = static_cast<LimitStatus>(4);
  expectInvalid([&] { m.encode(); }, {"MachineSelectedSpeed.limit_status", "4"});
  m.limit_status = LimitStatus::kNotLimited;
  m.exit_reason_code = 64;
  expectInvalid([&] { m.encode(); }, {"MachineSelectedSpeed.exit_reason_code", "64"});
}
