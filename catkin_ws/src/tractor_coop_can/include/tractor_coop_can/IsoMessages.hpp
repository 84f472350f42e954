#pragma once

#include <linux/can.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <variant>

#include "tractor_coop_can/J1939Id.hpp"

namespace tractor_coop {
namespace can {

// ISO 11783-7 style messages between the navigator and the tractor ECU (docs/can.md has the byte
// layouts, where they come from and how to add one). Structs carry SI units and REP 103 signs; the
// codec scales to the wire units (km^-1, mm/s, mm) and converts the curvature sign at this boundary
// only.
//
// A message type is one struct that carries everything about its parameter group:
//   kPgn, kName, kLength (data bytes), kDefaultPriority,
//   Payload encode() const          validates every field (InvalidInput naming "<kName>.<field>" and
//                                   the value for NaN, out-of-range or reserved values), scales, and
//                                   fills unused bits with 1s;
//   static std::optional<T> decode(const Payload&, std::string* problem)
//                                   nullopt with *problem set for a J1939 error / not-available
//                                   code in a data field or a reserved enum value.
// Every type is registered once, in the IsoMessage type list at the end of this header: the frame
// decoder, pgnName and the PGN uniqueness check all read that list.

/// Source addresses on the tractor bus (our choice; docs/can.md): the tractor ECU and the navigator
/// (first address of the self-configurable range).
constexpr std::uint8_t kTractorEcuAddress = 0xF0;
constexpr std::uint8_t kNavigatorAddress = 0x80;

/// Every message is 8 data bytes (ISO 11783-7 requires DLC 8; unused bytes are 0xFF).
using Payload = std::array<std::uint8_t, 8>;

/// Generic J1939 2-bit state (SAE bs02): off/passive, on/active, error, not available (in a
/// command: take no action / leave unchanged).
enum class BitState : std::uint8_t { kOff = 0, kOn = 1, kError = 2, kNotAvailable = 3 };

/// Direction of travel as ISO 11783-7 codes it (00 reverse, 01 forward).
enum class MachineDirection : std::uint8_t { kReverse = 0, kForward = 1, kError = 2, kNotAvailable = 3 };

/// Curvature command status of the Guidance System Command.
enum class CurvatureCommandStatus : std::uint8_t {
  kNotIntendedToSteer = 0,
  kIntendedToSteer = 1,
  kError = 2,
  kNotAvailable = 3
};

/// Limit status of ISO 11783-7's machine reports (Guidance Machine Info, Machine Selected Speed;
/// 3 bits; 4 and 5 are reserved and rejected).
enum class LimitStatus : std::uint8_t {
  kNotLimited = 0,
  kOperatorLimited = 1,  ///< request cannot be implemented
  kLimitedHigh = 2,      ///< only lower command values change anything
  kLimitedLow = 3,       ///< only higher command values change anything
  kNonRecoverableFault = 6,
  kNotAvailable = 7
};

/// Which sensor the tractor ECU took the Machine Selected Speed from (3 bits; 5 and 6 are reserved
/// and rejected).
enum class SpeedSource : std::uint8_t {
  kWheelBased = 0,       ///< wheel or transmission sensor
  kGroundBased = 1,      ///< radar
  kNavigationBased = 2,  ///< GNSS
  kBlended = 3,
  kSimulated = 4,
  kNotAvailable = 7
};

/// Shuttle (forward/reverse switch) of the proprietary function message.
enum class ShuttleDirection : std::uint8_t { kReverse = 0, kForward = 1, kNeutral = 2, kNoChange = 3 };

/// Guidance System Command (PGN 0xAD00, PDU1), navigator -> ECU, 100 ms: the curvature to steer.
struct GuidanceSystemCommand {
  static constexpr std::uint32_t kPgn = 0xAD00;
  static constexpr const char* kName = "GuidanceSystemCommand";
  static constexpr std::uint8_t kLength = 8;
  static constexpr std::uint8_t kDefaultPriority = 3;
  double curvature = 0.0;  ///< 1/m, REP 103: positive = turning left when driving forward
  CurvatureCommandStatus status = CurvatureCommandStatus::kNotIntendedToSteer;

  Payload encode() const;
  static std::optional<GuidanceSystemCommand> decode(const Payload& p, std::string* problem = nullptr);
};

/// Agricultural Guidance Machine Info (PGN 0xAC00, PDU1), ECU -> navigator, 100 ms: what the
/// steering actually does and whether it accepts commands.
struct GuidanceMachineInfo {
  static constexpr std::uint32_t kPgn = 0xAC00;
  static constexpr const char* kName = "GuidanceMachineInfo";
  static constexpr std::uint8_t kLength = 8;
  static constexpr std::uint8_t kDefaultPriority = 3;
  double estimated_curvature = 0.0;  ///< 1/m, REP 103 sign (+ = left)
  BitState mechanical_system_lockout = BitState::kNotAvailable;
  BitState steering_readiness = BitState::kNotAvailable;     ///< kOn = ready for guidance
  BitState steering_input_position = BitState::kNotAvailable;
  BitState request_reset_command_status = BitState::kNotAvailable;  ///< kOn = reset required
  LimitStatus limit_status = LimitStatus::kNotAvailable;
  std::uint8_t exit_reason_code = 0x3F;  ///< 6 bits; 0x3F = not available
  BitState remote_engage_switch = BitState::kNotAvailable;

  Payload encode() const;
  static std::optional<GuidanceMachineInfo> decode(const Payload& p, std::string* problem = nullptr);
};

/// Machine Selected Speed Command (PGN 0xFD43, PDU2), navigator -> ECU, 100 ms.
struct MachineSelectedSpeedCommand {
  static constexpr std::uint32_t kPgn = 0xFD43;
  static constexpr const char* kName = "MachineSelectedSpeedCommand";
  static constexpr std::uint8_t kLength = 8;
  static constexpr std::uint8_t kDefaultPriority = 3;
  double speed_setpoint = 0.0;  ///< m/s, >= 0 (a magnitude; `direction` gives the sign)
  double speed_limit = 0.0;     ///< m/s, >= 0, the most the ECU may drive
  MachineDirection direction = MachineDirection::kForward;

  Payload encode() const;
  static std::optional<MachineSelectedSpeedCommand> decode(const Payload& p, std::string* problem = nullptr);
};

/// What the three ISO 11783-7 speed reports of the tractor ECU share: bytes 0-1 speed (mm/s),
/// bytes 2-5 distance (mm), byte 7 bits 0-1 the direction of travel.
struct SpeedDistance {
  double speed = 0.0;     ///< m/s, >= 0 (magnitude)
  double distance = 0.0;  ///< m travelled, >= 0; the sender wraps it below 4211081.215 m
  MachineDirection direction = MachineDirection::kForward;
};

/// Machine Selected Speed (PGN 0xF022, PDU2), ECU -> all, 100 ms: the speed the tractor ECU takes
/// as the best it has (ISO 11783-7 asks receivers to prefer it over the other two).
struct MachineSelectedSpeed : SpeedDistance {
  static constexpr std::uint32_t kPgn = 0xF022;
  static constexpr const char* kName = "MachineSelectedSpeed";
  static constexpr std::uint8_t kLength = 8;
  static constexpr std::uint8_t kDefaultPriority = 3;
  std::uint8_t exit_reason_code = 0x3F;  ///< 6 bits (byte 6); 0x3F = not available
  SpeedSource source = SpeedSource::kNotAvailable;
  LimitStatus limit_status = LimitStatus::kNotAvailable;

  Payload encode() const;
  static std::optional<MachineSelectedSpeed> decode(const Payload& p, std::string* problem = nullptr);
};

/// Ground-based Speed and Distance (PGN 0xFE49, PDU2), ECU -> all, 100 ms: the radar's speed.
struct GroundBasedSpeedDistance : SpeedDistance {
  static constexpr std::uint32_t kPgn = 0xFE49;
  static constexpr const char* kName = "GroundBasedSpeedDistance";
  static constexpr std::uint8_t kLength = 8;
  static constexpr std::uint8_t kDefaultPriority = 3;

  Payload encode() const;
  static std::optional<GroundBasedSpeedDistance> decode(const Payload& p, std::string* problem = nullptr);
};

/// Wheel-based Speed and Distance (PGN 0xFE48, PDU2), ECU -> all, 100 ms.
struct WheelBasedSpeedDistance : SpeedDistance {
  static constexpr std::uint32_t kPgn = 0xFE48;
  static constexpr const char* kName = "WheelBasedSpeedDistance";
  static constexpr std::uint8_t kLength = 8;
  static constexpr std::uint8_t kDefaultPriority = 3;
  std::uint8_t max_time_of_tractor_power_min = 0xFF;  ///< min; 0xFF = not available
  BitState key_switch = BitState::kNotAvailable;                   ///< kOn = key not off
  BitState implement_start_stop = BitState::kNotAvailable;         ///< kOn = start/enable
  BitState operator_direction_reversed = BitState::kNotAvailable;  ///< kOn = operator reversed

  Payload encode() const;
  static std::optional<WheelBasedSpeedDistance> decode(const Payload& p, std::string* problem = nullptr);
};

/// The functions the paper's tractors switch besides steering and speed (Zhang & Noguchi 2016,
/// section 2.1): forward/reverse, PTO, hitch, engine speed, engine stop, brake, gear. Carried
/// in our proprietary B PGNs (layout in docs/can.md). Optional fields: nullopt = no change
/// (command) or not available (status).
struct TractorFunctions {
  ShuttleDirection shuttle = ShuttleDirection::kNoChange;
  BitState pto = BitState::kNotAvailable;          ///< kOn = PTO engaged
  BitState engine_stop = BitState::kNotAvailable;  ///< kOn = stop the engine
  BitState brake = BitState::kNotAvailable;        ///< kOn = brake applied
  std::optional<double> hitch_position_percent;    ///< 0 (down) .. 100 (up), 0.4 %/bit
  std::optional<std::uint8_t> gear;                ///< 0 .. 31
  std::optional<double> engine_speed_rpm;          ///< 0 .. 8031.875 rpm, 0.125 rpm/bit
};

/// Proprietary B PGN 0xFF20, navigator -> ECU: the switches to set.
struct TractorFunctionCommand : TractorFunctions {
  static constexpr std::uint32_t kPgn = 0xFF20;
  static constexpr const char* kName = "TractorFunctionCommand";
  static constexpr std::uint8_t kLength = 8;
  static constexpr std::uint8_t kDefaultPriority = 3;

  Payload encode() const;
  static std::optional<TractorFunctionCommand> decode(const Payload& p, std::string* problem = nullptr);
};

/// Proprietary B PGN 0xFF21, ECU -> navigator: the switches as they are.
struct TractorFunctionStatus : TractorFunctions {
  static constexpr std::uint32_t kPgn = 0xFF21;
  static constexpr const char* kName = "TractorFunctionStatus";
  static constexpr std::uint8_t kLength = 8;
  static constexpr std::uint8_t kDefaultPriority = 6;

  Payload encode() const;
  static std::optional<TractorFunctionStatus> decode(const Payload& p, std::string* problem = nullptr);
};

/// SPN 5140 "Stop all implement operations" (2 bits): 0 stop, 1 permit, 2 error, 3 not available.
enum class ImplementOperations : std::uint8_t { kStop = 0, kPermit = 1, kError = 2, kNotAvailable = 3 };

/// All Implements Stop Operations Switch State (PGN 0xFD02, PDU2), broadcast by any control function
/// with a stop switch (ISOBUS shortcut button, the navigator's emergency stop): every receiver goes
/// to its safe state on kStop. transition_count counts the sender's permit -> stop transitions since
/// power up, so a receiver that sees it rise without having seen the stop knows it missed one.
struct StopAllImplementOperations {
  static constexpr std::uint32_t kPgn = 0xFD02;
  static constexpr const char* kName = "StopAllImplementOperations";
  static constexpr std::uint8_t kLength = 8;
  static constexpr std::uint8_t kDefaultPriority = 3;
  std::uint8_t transition_count = 0;                        ///< byte 6
  ImplementOperations state = ImplementOperations::kNotAvailable;  ///< byte 7 bits 0-1
  /// kStop and kError both stop (fail safe); kNotAvailable says nothing.
  bool stops() const { return state == ImplementOperations::kStop || state == ImplementOperations::kError; }

  Payload encode() const;
  static std::optional<StopAllImplementOperations> decode(const Payload& p, std::string* problem = nullptr);
};

/// The registry: every message the codec knows, once. A PGN not in this list is an unknown frame
/// (FrameDecoder: RejectReason::kUnknownPgn), never decoded as another message.
using IsoMessage =
    std::variant<GuidanceSystemCommand, GuidanceMachineInfo, MachineSelectedSpeedCommand, MachineSelectedSpeed,
                 GroundBasedSpeedDistance, WheelBasedSpeedDistance, TractorFunctionCommand, TractorFunctionStatus,
                 StopAllImplementOperations>;

namespace detail {
template <class V, std::size_t... I>
constexpr bool uniquePgns(std::index_sequence<I...>) {
  constexpr std::uint32_t pgns[] = {std::variant_alternative_t<I, V>::kPgn...};
  for (std::size_t a = 0; a < sizeof...(I); ++a)
    for (std::size_t b = a + 1; b < sizeof...(I); ++b)
      if (pgns[a] == pgns[b]) return false;
  return true;
}
template <class V, std::size_t... I>
constexpr bool lengthsFit(std::index_sequence<I...>) {
  return ((std::variant_alternative_t<I, V>::kLength <= 8) && ...);
}
}  // namespace detail
static_assert(detail::uniquePgns<IsoMessage>(std::make_index_sequence<std::variant_size_v<IsoMessage>>{}),
              "two message types of IsoMessage carry the same PGN");
static_assert(detail::lengthsFit<IsoMessage>(std::make_index_sequence<std::variant_size_v<IsoMessage>>{}),
              "a message longer than 8 bytes needs a transport protocol");

/// Wire scaling constants of ISO 11783-7 / J1939 (per bit, offset).
constexpr double kCurvatureKmPerBit = 0.25;     ///< km^-1 per bit
constexpr double kCurvatureOffsetKm = -8032.0;  ///< km^-1 at raw 0
constexpr std::uint16_t kMaxValid16 = 0xFAFF;   ///< J1939: 0xFB00..0xFFFF are not data
constexpr std::uint32_t kMaxValid32 = 0xFAFFFFFF;
/// The largest distance the speed messages carry (0xFAFFFFFF mm); senders wrap below it.
constexpr double kMaxDistance = kMaxValid32 * 0.001;
/// The largest speed the speed messages carry (0xFAFF mm/s).
constexpr double kMaxSpeed = kMaxValid16 * 0.001;

/// Curvature conversions at the CAN boundary: REP 103 1/m (+ left) <-> ISO raw (+ right, km^-1).
/// toIsoCurvatureRaw rounds to the nearest 0.25 km^-1 and throws InvalidInput (naming `name`)
/// outside [-8.03175, 8.032] 1/m (ISO raw 0..0xFAFF).
std::uint16_t toIsoCurvatureRaw(const std::string& name, double curvature_rep103);
double fromIsoCurvatureRaw(std::uint16_t raw);

/// Sender addressing of one frame. destination matters for PDU1 PGNs only.
struct Addressing {
  std::uint8_t source = 0xFE;
  std::uint8_t destination = kGlobalAddress;
  std::optional<std::uint8_t> priority;  ///< nullopt = the message's kDefaultPriority
};

/// Encodes a message into a complete extended CAN frame (id with CAN_EFF_FLAG, DLC kLength).
can_frame encodeFrame(const IsoMessage& message, const Addressing& addressing);

/// The PGN of the message held by the variant.
std::uint32_t pgnOf(const IsoMessage& message);

/// True if a message type of IsoMessage carries `pgn`.
bool knownPgn(std::uint32_t pgn);

/// kLength of the message type carrying `pgn`; nullopt for a PGN no type carries.
std::optional<std::uint8_t> pgnLength(std::uint32_t pgn);

/// The kName of the message type carrying `pgn` ("GuidanceSystemCommand"), or "PGN 0x...." for
/// a PGN no type carries.
std::string pgnName(std::uint32_t pgn);

/// Decodes `payload` with the decode of the message type registered for `pgn`. nullopt with
/// *problem set when no type carries the PGN or the type's decode refuses a value.
std::optional<IsoMessage> decodePayload(std::uint32_t pgn, const Payload& payload, std::string* problem = nullptr);

}  // namespace can
}  // namespace tractor_coop
