#pragma once

#include <linux/can.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>

#include "tractor_coop_can/J1939Id.hpp"

namespace tractor_coop {
namespace can {

// ISO 11783-7 style messages between the navigator and the tractor ECU (docs/can.md has the byte
// layouts and where they come from). Structs carry SI units and REP 103 signs; the codec scales
// to the wire units (km^-1, mm/s, mm) and converts the curvature sign at this boundary only.

/// Parameter group numbers used on the tractor bus.
constexpr std::uint32_t kPgnGuidanceMachineInfo = 0xAC00;      ///< 44032, PDU1
constexpr std::uint32_t kPgnGuidanceSystemCommand = 0xAD00;    ///< 44288, PDU1
constexpr std::uint32_t kPgnMachineSelectedSpeedCmd = 0xFD43;  ///< 64835, PDU2
constexpr std::uint32_t kPgnWheelBasedSpeedDistance = 0xFE48;  ///< 65096, PDU2
constexpr std::uint32_t kPgnTractorFunctionCommand = 0xFF20;   ///< Proprietary B, ours
constexpr std::uint32_t kPgnTractorFunctionStatus = 0xFF21;    ///< Proprietary B, ours
/// All Implements Stop Operations Switch State (ISO 11783-7, the ISOBUS shortcut button), PDU2.
constexpr std::uint32_t kPgnStopAllImplementOperations = 0xFD02;  ///< 64770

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

/// Guidance limit status of the Machine Info message (3 bits; 4 and 5 are reserved and rejected).
enum class GuidanceLimitStatus : std::uint8_t {
  kNotLimited = 0,
  kOperatorLimited = 1,  ///< request cannot be implemented
  kLimitedHigh = 2,      ///< only lower command values change anything
  kLimitedLow = 3,       ///< only higher command values change anything
  kNonRecoverableFault = 6,
  kNotAvailable = 7
};

/// Shuttle (forward/reverse switch) of the proprietary function message.
enum class ShuttleDirection : std::uint8_t { kReverse = 0, kForward = 1, kNeutral = 2, kNoChange = 3 };

/// Guidance System Command (PGN 0xAD00), navigator -> ECU, 100 ms: the curvature to steer.
struct GuidanceSystemCommand {
  static constexpr std::uint32_t kPgn = kPgnGuidanceSystemCommand;
  static constexpr std::uint8_t kDefaultPriority = 3;
  double curvature = 0.0;  ///< 1/m, REP 103: positive = turning left when driving forward
  CurvatureCommandStatus status = CurvatureCommandStatus::kNotIntendedToSteer;
};

/// Agricultural Guidance Machine Info (PGN 0xAC00), ECU -> navigator, 100 ms: what the steering
/// actually does and whether it accepts commands.
struct GuidanceMachineInfo {
  static constexpr std::uint32_t kPgn = kPgnGuidanceMachineInfo;
  static constexpr std::uint8_t kDefaultPriority = 3;
  double estimated_curvature = 0.0;  ///< 1/m, REP 103 sign (+ = left)
  BitState mechanical_system_lockout = BitState::kNotAvailable;
  BitState steering_readiness = BitState::kNotAvailable;     ///< kOn = ready for guidance
  BitState steering_input_position = BitState::kNotAvailable;
  BitState request_reset_command_status = BitState::kNotAvailable;  ///< kOn = reset required
  GuidanceLimitStatus limit_status = GuidanceLimitStatus::kNotAvailable;
  std::uint8_t exit_reason_code = 0x3F;  ///< 6 bits; 0x3F = not available
  BitState remote_engage_switch = BitState::kNotAvailable;
};

/// Machine Selected Speed Command (PGN 0xFD43), navigator -> ECU, 100 ms.
struct MachineSelectedSpeedCommand {
  static constexpr std::uint32_t kPgn = kPgnMachineSelectedSpeedCmd;
  static constexpr std::uint8_t kDefaultPriority = 3;
  double speed_setpoint = 0.0;  ///< m/s, >= 0 (a magnitude; `direction` gives the sign)
  double speed_limit = 0.0;     ///< m/s, >= 0, the most the ECU may drive
  MachineDirection direction = MachineDirection::kForward;
};

/// Wheel-based Speed and Distance (PGN 0xFE48), ECU -> all, 100 ms.
struct WheelBasedSpeedDistance {
  static constexpr std::uint32_t kPgn = kPgnWheelBasedSpeedDistance;
  static constexpr std::uint8_t kDefaultPriority = 3;
  double speed = 0.0;     ///< m/s, >= 0 (magnitude)
  double distance = 0.0;  ///< m travelled, >= 0; the sender wraps it below 4211081.215 m
  std::uint8_t max_time_of_tractor_power_min = 0xFF;  ///< min; 0xFF = not available
  MachineDirection direction = MachineDirection::kForward;
  BitState key_switch = BitState::kNotAvailable;                   ///< kOn = key not off
  BitState implement_start_stop = BitState::kNotAvailable;         ///< kOn = start/enable
  BitState operator_direction_reversed = BitState::kNotAvailable;  ///< kOn = operator reversed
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
  static constexpr std::uint32_t kPgn = kPgnTractorFunctionCommand;
  static constexpr std::uint8_t kDefaultPriority = 3;
};

/// Proprietary B PGN 0xFF21, ECU -> navigator: the switches as they are.
struct TractorFunctionStatus : TractorFunctions {
  static constexpr std::uint32_t kPgn = kPgnTractorFunctionStatus;
  static constexpr std::uint8_t kDefaultPriority = 6;
};

/// SPN 5140 "Stop all implement operations" (2 bits): 0 stop, 1 permit, 2 error, 3 not available.
enum class ImplementOperations : std::uint8_t { kStop = 0, kPermit = 1, kError = 2, kNotAvailable = 3 };

/// All Implements Stop Operations Switch State (PGN 0xFD02), broadcast by any control function with
/// a stop switch (ISOBUS shortcut button, the navigator's emergency stop): every receiver goes to its
/// safe state on kStop. transition_count counts the sender's permit -> stop transitions since power
/// up, so a receiver that sees it rise without having seen the stop knows it missed one.
struct StopAllImplementOperations {
  static constexpr std::uint32_t kPgn = kPgnStopAllImplementOperations;
  static constexpr std::uint8_t kDefaultPriority = 3;
  std::uint8_t transition_count = 0;                        ///< byte 6
  ImplementOperations state = ImplementOperations::kNotAvailable;  ///< byte 7 bits 0-1
  /// kStop and kError both stop (fail safe); kNotAvailable says nothing.
  bool stops() const { return state == ImplementOperations::kStop || state == ImplementOperations::kError; }
};

/// Any message the codec knows.
using IsoMessage = std::variant<GuidanceSystemCommand, GuidanceMachineInfo, MachineSelectedSpeedCommand,
                                WheelBasedSpeedDistance, TractorFunctionCommand, TractorFunctionStatus,
                                StopAllImplementOperations>;

/// Wire scaling constants of ISO 11783-7 / J1939 (per bit, offset).
constexpr double kCurvatureKmPerBit = 0.25;     ///< km^-1 per bit
constexpr double kCurvatureOffsetKm = -8032.0;  ///< km^-1 at raw 0
constexpr std::uint16_t kMaxValid16 = 0xFAFF;   ///< J1939: 0xFB00..0xFFFF are not data
constexpr std::uint32_t kMaxValid32 = 0xFAFFFFFF;

/// Payload encoders: validate every field (InvalidInput naming "<Message>.<field>" and the value
/// for NaN, out-of-range or reserved values), scale, and fill unused bits with 1s.
Payload encodePayload(const GuidanceSystemCommand& m);
Payload encodePayload(const GuidanceMachineInfo& m);
Payload encodePayload(const MachineSelectedSpeedCommand& m);
Payload encodePayload(const WheelBasedSpeedDistance& m);
Payload encodePayload(const TractorFunctionCommand& m);
Payload encodePayload(const TractorFunctionStatus& m);
Payload encodePayload(const StopAllImplementOperations& m);

/// Payload decoders: return nullopt and set *problem (if given) when a value is outside its
/// valid range (J1939 error/not-available codes in a data field, reserved enum values).
std::optional<GuidanceSystemCommand> decodeGuidanceSystemCommand(const Payload& p, std::string* problem = nullptr);
std::optional<GuidanceMachineInfo> decodeGuidanceMachineInfo(const Payload& p, std::string* problem = nullptr);
std::optional<MachineSelectedSpeedCommand> decodeMachineSelectedSpeedCommand(const Payload& p,
                                                                             std::string* problem = nullptr);
std::optional<WheelBasedSpeedDistance> decodeWheelBasedSpeedDistance(const Payload& p, std::string* problem = nullptr);
std::optional<TractorFunctionCommand> decodeTractorFunctionCommand(const Payload& p, std::string* problem = nullptr);
std::optional<TractorFunctionStatus> decodeTractorFunctionStatus(const Payload& p, std::string* problem = nullptr);
std::optional<StopAllImplementOperations> decodeStopAllImplementOperations(const Payload& p,
                                                                           std::string* problem = nullptr);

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

/// Encodes a message into a complete extended CAN frame (id with CAN_EFF_FLAG, DLC 8).
can_frame encodeFrame(const IsoMessage& message, const Addressing& addressing);

/// The PGN of the message held by the variant.
std::uint32_t pgnOf(const IsoMessage& message);

/// Human-readable name of a PGN ("GuidanceSystemCommand") or "PGN 0x...." for unknown ones.
std::string pgnName(std::uint32_t pgn);

}  // namespace can
}  // namespace tractor_coop
