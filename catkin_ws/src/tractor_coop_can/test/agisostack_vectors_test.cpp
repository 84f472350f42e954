// Our frames byte for byte against the frames of AgIsoStack++'s own tests (Open-Agriculture/
// AgIsoStack-plus-plus, an open ISO 11783 stack), read at commit 359cb7cd0c63441a9ab34d3dbb3d76f789a70453
// (the last change of the three test files; the snapshot read was 509a920c):
//   test/speed_distance_message_tests.cpp  SpeedMessages (encoding, source address 0x45) and
//                                          ListenOnlyModeAndDecoding (frames from 0x46)
//   test/guidance_tests.cpp                GuidanceMessages (encoding, 0x44), ListenOnlyModeAndDecoding (0x46)
//   test/isb_tests.cpp                     ShortcutButtonTxTests, ShortcutButtonRxTests (frames from 0x74)
// Their tests set the fields and check the fields of the frame the encoder produced; the full 8
// bytes below are those fields in the layout of isobus/src/isobus_speed_distance_messages.cpp and
// isobus/src/isobus_guidance_interface.cpp (commit 0b702b7ad253ef5e82ccc143f88f25df079a21c0), which
// also fixes the bytes the tests leave unchecked (reserved bytes 0xFF). Decode vectors are the
// frames those tests feed the peer's receiver, byte for byte. Where we differ on purpose
// (docs/can.md "Differences from AgIsoStack++"): reserved bits of Machine Info byte 3 go out as 1s
// (the peer sends 0s), and an out-of-range value is refused where the peer clamps it or sends 0.
#include <gtest/gtest.h>

#include <vector>

#include "tractor_coop_can/CanFrame.hpp"
#include "tractor_coop_can/FrameDecoder.hpp"
#include "tractor_coop_can/IsoMessages.hpp"
#include "tractor_coop_core/common/Validate.hpp"

using namespace tractor_coop::can;
using tractor_coop::InvalidInput;

namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes dataOf(const can_frame& f) { return Bytes(f.data, f.data + f.can_dlc); }

// Encodes `m` as the peer's test ECU at `source` would send it (to global for PDU1).
can_frame peerFrame(const IsoMessage& m, std::uint8_t source) { return encodeFrame(m, {source, kGlobalAddress, {}}); }

// Decodes one of the peer's test frames; fails the test if our decoder refuses it.
template <class T>
T decodePeer(std::uint32_t id29, const Bytes& data) {
  const DecodeResult r = decodeFrame(makeExtendedFrame(id29, data), DecoderOptions{});
  EXPECT_TRUE(r.ok()) << r.detail;
  if (!r.ok()) return T{};
  EXPECT_TRUE(std::holds_alternative<T>(r.frame->message)) << pgnName(pgnOf(r.frame->message));
  return std::get<T>(r.frame->message);
}

}  // namespace

// --- Machine Selected Speed, PGN 0xF022 ---------------------------------------------------------

TEST(AgIsoStackVectors, MachineSelectedSpeedEncodesAsThePeers) {
  // SpeedMessages: speed 1000 mm/s, distance 123456 mm, exit reason 15, forward, navigation-based
  // source, limited low; id 0x0CF02245 (priority 3, PGN F022, SA 0x45). Bytes: E8 03 | 40 E2 01 00 |
  // 0xC0 | 15 = CF | forward 01 | source 2 << 2 | limit 3 << 5 = 0x69.
  MachineSelectedSpeed m;
  m.speed = 1.0;
  m.distance = 123.456;
  m.exit_reason_code = 15;
  m.direction = MachineDirection::kForward;
  m.source = SpeedSource::kNavigationBased;
  m.limit_status = LimitStatus::kLimitedLow;
  const can_frame f = peerFrame(m, 0x45);
  EXPECT_EQ(f.can_id, 0x0CF02245u | CAN_EFF_FLAG);
  EXPECT_EQ(f.can_dlc, 8);
  EXPECT_EQ(dataOf(f), (Bytes{0xE8, 0x03, 0x40, 0xE2, 0x01, 0x00, 0xCF, 0x69}));
}

TEST(AgIsoStackVectors, MachineSelectedSpeedDecodesThePeersFrame) {
  // ListenOnlyModeAndDecoding: speed 4000, distance 965742, exit code 30, byte 7 = 0x25.
  const auto m =
      decodePeer<MachineSelectedSpeed>(0x0CF02246, {0xA0, 0x0F, 0x6E, 0xBC, 0x0E, 0x00, 0x1E, 0x25});
  EXPECT_DOUBLE_EQ(m.speed, 4.0);
  EXPECT_DOUBLE_EQ(m.distance, 965.742);
  EXPECT_EQ(m.exit_reason_code, 30);
  EXPECT_EQ(m.direction, MachineDirection::kForward);
  EXPECT_EQ(m.source, SpeedSource::kGroundBased);
  EXPECT_EQ(m.limit_status, LimitStatus::kOperatorLimited);
}

// --- Ground-based Speed and Distance, PGN 0xFE49 ------------------------------------------------

TEST(AgIsoStackVectors, GroundBasedSpeedEncodesAsThePeers) {
  // SpeedMessages: 9999 mm/s, 80000 mm, forward; byte 6 reserved FF, byte 7 = 0xFC | 01.
  GroundBasedSpeedDistance m;
  m.speed = 9.999;
  m.distance = 80.0;
  m.direction = MachineDirection::kForward;
  const can_frame f = peerFrame(m, 0x45);
  EXPECT_EQ(f.can_id, 0x0CFE4945u | CAN_EFF_FLAG);
  EXPECT_EQ(dataOf(f), (Bytes{0x0F, 0x27, 0x80, 0x38, 0x01, 0x00, 0xFF, 0xFD}));
}

TEST(AgIsoStackVectors, GroundBasedSpeedDecodesThePeersFrame) {
  // The peer's test frame has the reserved bits of byte 7 at 0 (0x01): reserved bits are not checked.
  const auto m =
      decodePeer<GroundBasedSpeedDistance>(0x0CFE4946, {0xA0, 0x0F, 0x6E, 0xBC, 0x0E, 0x00, 0xFF, 0x01});
  EXPECT_DOUBLE_EQ(m.speed, 4.0);
  EXPECT_DOUBLE_EQ(m.distance, 965.742);
  EXPECT_EQ(m.direction, MachineDirection::kForward);
}

// --- Wheel-based Speed and Distance, PGN 0xFE48 -------------------------------------------------

TEST(AgIsoStackVectors, WheelBasedSpeedEncodesAsThePeers) {
  // SpeedMessages: 9876 mm/s, 5000 mm, max time of tractor power 3 min, reverse, key not off,
  // start/enable implement operations, operator direction not reversed: byte 7 = 00 | 01 << 2 |
  // 01 << 4 | 00 << 6 = 0x14.
  WheelBasedSpeedDistance m;
  m.speed = 9.876;
  m.distance = 5.0;
  m.max_time_of_tractor_power_min = 3;
  m.direction = MachineDirection::kReverse;
  m.key_switch = BitState::kOn;
  m.implement_start_stop = BitState::kOn;
  m.operator_direction_reversed = BitState::kOff;
  const can_frame f = peerFrame(m, 0x45);
  EXPECT_EQ(f.can_id, 0x0CFE4845u | CAN_EFF_FLAG);
  EXPECT_EQ(dataOf(f), (Bytes{0x94, 0x26, 0x88, 0x13, 0x00, 0x00, 0x03, 0x14}));
}

TEST(AgIsoStackVectors, WheelBasedSpeedDecodesThePeersFrame) {
  // Byte 6 = 200 min, byte 7 = 0x55 (every 2-bit field 01).
  const auto m =
      decodePeer<WheelBasedSpeedDistance>(0x0CFE4846, {0xA0, 0x0F, 0x6E, 0xBC, 0x0E, 0x00, 0xC8, 0x55});
  EXPECT_DOUBLE_EQ(m.speed, 4.0);
  EXPECT_DOUBLE_EQ(m.distance, 965.742);
  EXPECT_EQ(m.max_time_of_tractor_power_min, 200);
  EXPECT_EQ(m.direction, MachineDirection::kForward);
  EXPECT_EQ(m.key_switch, BitState::kOn);
  EXPECT_EQ(m.implement_start_stop, BitState::kOn);
  EXPECT_EQ(m.operator_direction_reversed, BitState::kOn);
}

// --- Machine Selected Speed Command, PGN 0xFD43 -------------------------------------------------

TEST(AgIsoStackVectors, MachineSelectedSpeedCommandEncodesAsThePeers) {
  // SpeedMessages: setpoint 56789 mm/s, limit 12345 mm/s, forward; bytes 4-6 FF, byte 7 FC | 01.
  const can_frame f = peerFrame(MachineSelectedSpeedCommand{56.789, 12.345, MachineDirection::kForward}, 0x45);
  EXPECT_EQ(f.can_id, 0x0CFD4345u | CAN_EFF_FLAG);
  EXPECT_EQ(dataOf(f), (Bytes{0xD5, 0xDD, 0x39, 0x30, 0xFF, 0xFF, 0xFF, 0xFD}));
}

TEST(AgIsoStackVectors, MachineSelectedSpeedCommandDecodesThePeersFrame) {
  const auto m =
      decodePeer<MachineSelectedSpeedCommand>(0x0CFD4346, {0xA0, 0x0F, 0x88, 0x13, 0xFF, 0xFF, 0xFF, 0xFC});
  EXPECT_DOUBLE_EQ(m.speed_setpoint, 4.0);
  EXPECT_DOUBLE_EQ(m.speed_limit, 5.0);
  EXPECT_EQ(m.direction, MachineDirection::kReverse);
}

// --- Guidance System Command 0xAD00 and Machine Info 0xAC00 -------------------------------------

TEST(AgIsoStackVectors, GuidanceSystemCommandEncodesAsThePeers) {
  // GuidanceMessages: -43.4 km^-1 (ISO, left) intended to steer; the peer's raw is
  // (-43.4 + 8032) / 0.25 = 31954.4 -> 31954 = 0x7CD2 (-43.5 km^-1), ours rounds to the same code.
  // REP 103: left = positive, 1/m.
  const can_frame f = peerFrame(GuidanceSystemCommand{0.0434, CurvatureCommandStatus::kIntendedToSteer}, 0x44);
  EXPECT_EQ(f.can_id, 0x0CADFF44u | CAN_EFF_FLAG);
  EXPECT_EQ(dataOf(f), (Bytes{0xD2, 0x7C, 0xFD, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}));
}

TEST(AgIsoStackVectors, GuidanceSystemCommandDecodesThePeersFrames) {
  // ListenOnlyModeAndDecoding: 94.25 km^-1 (ISO, right) = raw 32505 = 0x7EF9, FD intended to steer.
  const auto g = decodePeer<GuidanceSystemCommand>(0x0CADFF46, {0xF9, 0x7E, 0xFD, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF});
  EXPECT_DOUBLE_EQ(g.curvature, -0.09425);  // REP 103: right = negative
  EXPECT_EQ(g.status, CurvatureCommandStatus::kIntendedToSteer);
  // 99.25 km^-1 with byte 2 = FF: status "not available" (the ECU then holds the wheels straight).
  const auto na = decodePeer<GuidanceSystemCommand>(0x0CADFF46, {0x0D, 0x7F, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF});
  EXPECT_DOUBLE_EQ(na.curvature, -0.09925);
  EXPECT_EQ(na.status, CurvatureCommandStatus::kNotAvailable);
}

TEST(AgIsoStackVectors, MachineInfoEncodesAsThePeersExceptReservedBitsAsOnes) {
  // GuidanceMessages: estimated 10.0 km^-1 (ISO, right) = raw 32168 = 0x7DA8; lockout not active,
  // readiness on, input position off, reset not required -> byte 2 = 0x04; limit status limited low
  // (3 << 5); exit reason 27 and remote engage 01 -> byte 4 = 0x5B; id 0x0CACFF44.
  GuidanceMachineInfo m;
  m.estimated_curvature = -0.010;
  m.mechanical_system_lockout = BitState::kOff;
  m.steering_readiness = BitState::kOn;
  m.steering_input_position = BitState::kOff;
  m.request_reset_command_status = BitState::kOff;
  m.limit_status = LimitStatus::kLimitedLow;
  m.exit_reason_code = 27;
  m.remote_engage_switch = BitState::kOn;
  const can_frame f = peerFrame(m, 0x44);
  EXPECT_EQ(f.can_id, 0x0CACFF44u | CAN_EFF_FLAG);
  const Bytes peer{0xA8, 0x7D, 0x04, 0x60, 0x5B, 0xFF, 0xFF, 0xFF};  // byte 3 = 3 << 5, reserved 0s
  Bytes ours = peer;
  ours[3] = 0x60 | 0x1F;  // on purpose: the reserved bits 0-4 as 1s, as J1939 asks of a sender
  EXPECT_EQ(dataOf(f), ours);
  // The peer's own frame decodes to the same fields: its reserved 0s are not refused.
  const auto back = decodePeer<GuidanceMachineInfo>(0x0CACFF44, peer);
  EXPECT_DOUBLE_EQ(back.estimated_curvature, -0.010);
  EXPECT_EQ(back.limit_status, LimitStatus::kLimitedLow);
  EXPECT_EQ(back.exit_reason_code, 27);
  EXPECT_EQ(back.remote_engage_switch, BitState::kOn);
}

TEST(AgIsoStackVectors, MachineInfoDecodesThePeersFramesAndRefusesTheReservedLimitStatus) {
  // ListenOnlyModeAndDecoding: -47.75 km^-1 (ISO, left) = raw 31937 = 0x7CC1; byte 2 = 0x55;
  // byte 3 = 7 << 5 (n/a); byte 4 = 36 | 1 << 6.
  const auto m = decodePeer<GuidanceMachineInfo>(0x0CACFF46, {0xC1, 0x7C, 0x55, 0xE0, 0x64, 0xFF, 0xFF, 0xFF});
  EXPECT_DOUBLE_EQ(m.estimated_curvature, 0.04775);
  EXPECT_EQ(m.mechanical_system_lockout, BitState::kOn);
  EXPECT_EQ(m.steering_readiness, BitState::kOn);
  EXPECT_EQ(m.steering_input_position, BitState::kOn);
  EXPECT_EQ(m.request_reset_command_status, BitState::kOn);
  EXPECT_EQ(m.limit_status, LimitStatus::kNotAvailable);
  EXPECT_EQ(m.exit_reason_code, 36);
  EXPECT_EQ(m.remote_engage_switch, BitState::kOn);
  // Its next frame (-44.75 km^-1 = 0x7CCD) has limit status 4 (reserved, byte 3 = 4 << 5): the
  // peer takes it, we refuse it.
  const DecodeResult r = decodeFrame(makeExtendedFrame(0x0CACFF46, {0xCD, 0x7C, 0x00, 0x80, 0x24, 0xFF, 0xFF, 0xFF}), {});
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.reason, RejectReason::kOutOfRange);
  EXPECT_NE(r.detail.find("reserved"), std::string::npos) << r.detail;
}

// --- All Implements Stop Operations Switch State, PGN 0xFD02 ------------------------------------

TEST(AgIsoStackVectors, StopSwitchEncodesAsThePeers) {
  // ShortcutButtonTxTests: stop, first transition count 0: FF x 6, 00, FC.
  StopAllImplementOperations stop;
  stop.state = ImplementOperations::kStop;
  stop.transition_count = 0;
  const can_frame f = peerFrame(stop, 0x98);
  EXPECT_EQ(decodeJ1939Id(f.can_id & CAN_EFF_MASK)->pgn, 0xFD02u);
  EXPECT_EQ(dataOf(f), (Bytes{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x00, 0xFC}));
}

TEST(AgIsoStackVectors, StopSwitchDecodesThePeersFrames) {
  // ShortcutButtonRxTests, from 0x74 at priority 6 (0x18FD0274), reserved bits of byte 7 at 0.
  const auto stop = decodePeer<StopAllImplementOperations>(0x18FD0274, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x00, 0x00});
  EXPECT_TRUE(stop.stops());
  EXPECT_EQ(stop.transition_count, 0);
  const auto permit = decodePeer<StopAllImplementOperations>(0x18FD0274, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x01, 0x01});
  EXPECT_EQ(permit.state, ImplementOperations::kPermit);
  EXPECT_EQ(permit.transition_count, 1);
  const auto again = decodePeer<StopAllImplementOperations>(0x18FD0274, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xF0, 0x00});
  EXPECT_TRUE(again.stops());
  EXPECT_EQ(again.transition_count, 0xF0);
}

// --- Where we refuse what the peer clamps -------------------------------------------------------

TEST(AgIsoStackVectors, OutOfRangeValuesAreRefusedWhereThePeerClampsOrSendsZero) {
  // The peer's speed setters take 65534 mm/s and 4211081216 mm and then send 0 (its getters return
  // 0 above the J1939 maxima 64255 / 4211081215); its guidance encoder clamps a curvature beyond
  // +-8032 km^-1 to the end of the range. We throw, naming the field and the value.
  MachineSelectedSpeed mss;
  mss.speed = 65.534;
  try {
    mss.encode();
    ADD_FAILURE() << "65.534 m/s encoded";
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), "MachineSelectedSpeed.speed = 65.534: outside the encodable range [0, 64.255]");
  }
  mss.speed = 1.0;
  mss.distance = 4211081.216;
  EXPECT_THROW(mss.encode(), InvalidInput);
  GroundBasedSpeedDistance gbsd;
  gbsd.speed = 65.534;
  EXPECT_THROW(gbsd.encode(), InvalidInput);
  WheelBasedSpeedDistance wbsd;
  wbsd.distance = 4211081.216;
  EXPECT_THROW(wbsd.encode(), InvalidInput);
  EXPECT_THROW((GuidanceSystemCommand{-8.1, CurvatureCommandStatus::kIntendedToSteer}).encode(), InvalidInput);
  // The largest valid codes still encode.
  mss.distance = kMaxDistance;
  mss.speed = kMaxSpeed;
  // Byte 7: forward 01 | source n/a 7 << 2 | limit n/a 7 << 5 = 0xFD.
  EXPECT_EQ(dataOf(peerFrame(mss, 0x45)), (Bytes{0xFF, 0xFA, 0xFF, 0xFF, 0xFF, 0xFA, 0xFF, 0xFD}));
}
