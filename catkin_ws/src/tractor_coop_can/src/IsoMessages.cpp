#include "tractor_coop_can/IsoMessages.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {
namespace can {

namespace {

// J1939 multi-byte values are little endian.
void put16(Payload& p, int at, std::uint16_t v) {
  p[at] = static_cast<std::uint8_t>(v & 0xFF);
  p[at + 1] = static_cast<std::uint8_t>(v >> 8);
}
void put32(Payload& p, int at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[at + i] = static_cast<std::uint8_t>((v >> (8 * i)) & 0xFF);
}
std::uint16_t get16(const Payload& p, int at) {
  return static_cast<std::uint16_t>(p[at] | (p[at + 1] << 8));
}
std::uint32_t get32(const Payload& p, int at) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | p[at + i];
  return v;
}

Payload filled() {
  Payload p;
  p.fill(0xFF);
  return p;
}

std::string hex(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "0x%X", v);
  return buf;
}

// Scales a non-negative SI value to an unsigned raw count, rejecting what does not fit.
std::uint32_t scaleUnsigned(const std::string& name, double value, double per_bit, std::uint32_t max_raw) {
  requireFinite(name, value);
  const double raw = std::round(value / per_bit);
  if (raw < 0.0 || raw > static_cast<double>(max_raw)) {
    failInput(name, formatValue(value),
              "outside the encodable range [0, " + formatValue(max_raw * per_bit) + "]");
  }
  return static_cast<std::uint32_t>(raw);
}

std::uint8_t bits2(const std::string& name, std::uint8_t v) {
  if (v > 3) failInput(name, std::to_string(v), "a 2-bit state must be 0..3");
  return v;
}

template <class E>
std::uint8_t u8(E e) {
  return static_cast<std::uint8_t>(e);
}

bool setProblem(std::string* problem, const std::string& text) {
  if (problem) *problem = text;
  return false;
}

bool validLimitStatus(std::uint8_t v) { return v <= 3 || v == 6 || v == 7; }
bool validSpeedSource(std::uint8_t v) { return v <= 4 || v == 7; }

std::uint8_t limitStatus(const std::string& name, LimitStatus s) {
  if (!validLimitStatus(u8(s))) failInput(name, std::to_string(u8(s)), "4 and 5 are reserved, valid: 0..3, 6, 7");
  return u8(s);
}

// Bytes 0-5 and the direction bits of the three speed reports (SpeedDistance).
void encodeSpeedDistance(Payload& p, const std::string& n, const SpeedDistance& m) {
  put16(p, 0, static_cast<std::uint16_t>(scaleUnsigned(n + ".speed", m.speed, 0.001, kMaxValid16)));
  put32(p, 2, scaleUnsigned(n + ".distance", m.distance, 0.001, kMaxValid32));
  bits2(n + ".direction", u8(m.direction));
}

bool decodeSpeedDistance(const Payload& p, SpeedDistance& m, std::string* problem) {
  const std::uint16_t speed = get16(p, 0);
  const std::uint32_t distance = get32(p, 2);
  if (speed > kMaxValid16) return setProblem(problem, "speed raw " + hex(speed) + " is a J1939 error/not-available code");
  if (distance > kMaxValid32) {
    return setProblem(problem, "distance raw " + hex(distance) + " is a J1939 error/not-available code");
  }
  m.speed = speed * 0.001;
  m.distance = distance * 0.001;
  m.direction = static_cast<MachineDirection>(p[7] & 0x3);
  return true;
}

template <class T>
std::optional<T> decodedOr(bool ok, const T& m) {
  return ok ? std::optional<T>(m) : std::nullopt;
}

Payload encodeFunctions(const std::string& n, const TractorFunctions& m) {
  Payload p = filled();
  p[0] = static_cast<std::uint8_t>(bits2(n + ".shuttle", u8(m.shuttle)) | (bits2(n + ".pto", u8(m.pto)) << 2) |
                                   (bits2(n + ".engine_stop", u8(m.engine_stop)) << 4) |
                                   (bits2(n + ".brake", u8(m.brake)) << 6));
  if (m.hitch_position_percent) {
    p[1] = static_cast<std::uint8_t>(scaleUnsigned(n + ".hitch_position_percent", *m.hitch_position_percent, 0.4, 250));
  }
  if (m.gear) {
    if (*m.gear > 31) failInput(n + ".gear", std::to_string(*m.gear), "must be 0..31");
    p[2] = *m.gear;
  }
  if (m.engine_speed_rpm) {
    put16(p, 3, static_cast<std::uint16_t>(scaleUnsigned(n + ".engine_speed_rpm", *m.engine_speed_rpm, 0.125, kMaxValid16)));
  }
  return p;
}

bool decodeFunctions(const Payload& p, TractorFunctions& m, std::string* problem) {
  m.shuttle = static_cast<ShuttleDirection>(p[0] & 0x3);
  m.pto = static_cast<BitState>((p[0] >> 2) & 0x3);
  m.engine_stop = static_cast<BitState>((p[0] >> 4) & 0x3);
  m.brake = static_cast<BitState>((p[0] >> 6) & 0x3);
  if (p[1] == 0xFF) {
    m.hitch_position_percent.reset();
  } else if (p[1] > 250) {
    return setProblem(problem, "hitch position raw " + hex(p[1]) + " > 250 (100 %)");
  } else {
    m.hitch_position_percent = p[1] * 0.4;
  }
  if (p[2] == 0xFF) {
    m.gear.reset();
  } else if (p[2] > 31) {
    return setProblem(problem, "gear raw " + hex(p[2]) + " > 31");
  } else {
    m.gear = p[2];
  }
  const std::uint16_t rpm = get16(p, 3);
  if (rpm == 0xFFFF) {
    m.engine_speed_rpm.reset();
  } else if (rpm > kMaxValid16) {
    return setProblem(problem, "engine speed raw " + hex(rpm) + " is a J1939 error/reserved code");
  } else {
    m.engine_speed_rpm = rpm * 0.125;
  }
  return true;
}

}  // namespace

std::uint16_t toIsoCurvatureRaw(const std::string& name, double curvature_rep103) {
  requireFinite(name, curvature_rep103);
  // ISO 11783-7: km^-1, positive = right turn driving forward; REP 103: 1/m, positive = left.
  const double iso_km = -curvature_rep103 * 1000.0;
  const double raw = std::round((iso_km - kCurvatureOffsetKm) / kCurvatureKmPerBit);
  if (raw < 0.0 || raw > kMaxValid16) {
    failInput(name, formatValue(curvature_rep103), "outside the ISO 11783-7 range [-8.03175, 8.032] 1/m");
  }
  return static_cast<std::uint16_t>(raw);
}

double fromIsoCurvatureRaw(std::uint16_t raw) {
  const double iso_km = raw * kCurvatureKmPerBit + kCurvatureOffsetKm;
  return -iso_km / 1000.0;
}

Payload GuidanceSystemCommand::encode() const {
  const std::string n = kName;
  Payload p = filled();
  put16(p, 0, toIsoCurvatureRaw(n + ".curvature", curvature));
  p[2] = static_cast<std::uint8_t>(0xFC | bits2(n + ".status", u8(status)));
  return p;
}

std::optional<GuidanceSystemCommand> GuidanceSystemCommand::decode(const Payload& p, std::string* problem) {
  const std::uint16_t raw = get16(p, 0);
  if (raw > kMaxValid16) {
    setProblem(problem, "curvature raw " + hex(raw) + " is a J1939 error/not-available code");
    return std::nullopt;
  }
  GuidanceSystemCommand m;
  m.curvature = fromIsoCurvatureRaw(raw);
  m.status = static_cast<CurvatureCommandStatus>(p[2] & 0x3);
  return m;
}

Payload GuidanceMachineInfo::encode() const {
  const std::string n = kName;
  Payload p = filled();
  put16(p, 0, toIsoCurvatureRaw(n + ".estimated_curvature", estimated_curvature));
  p[2] = static_cast<std::uint8_t>(bits2(n + ".mechanical_system_lockout", u8(mechanical_system_lockout)) |
                                   (bits2(n + ".steering_readiness", u8(steering_readiness)) << 2) |
                                   (bits2(n + ".steering_input_position", u8(steering_input_position)) << 4) |
                                   (bits2(n + ".request_reset_command_status", u8(request_reset_command_status)) << 6));
  p[3] = static_cast<std::uint8_t>((limitStatus(n + ".limit_status", limit_status) << 5) | 0x1F);
  if (exit_reason_code > 0x3F) failInput(n + ".exit_reason_code", std::to_string(exit_reason_code), "6 bits: 0..63");
  p[4] = static_cast<std::uint8_t>(exit_reason_code | (bits2(n + ".remote_engage_switch", u8(remote_engage_switch)) << 6));
  return p;
}

std::optional<GuidanceMachineInfo> GuidanceMachineInfo::decode(const Payload& p, std::string* problem) {
  const std::uint16_t raw = get16(p, 0);
  if (raw > kMaxValid16) {
    setProblem(problem, "estimated curvature raw " + hex(raw) + " is a J1939 error/not-available code");
    return std::nullopt;
  }
  const std::uint8_t limit = p[3] >> 5;
  if (!validLimitStatus(limit)) {
    setProblem(problem, "guidance limit status " + std::to_string(limit) + " is reserved");
    return std::nullopt;
  }
  GuidanceMachineInfo m;
  m.estimated_curvature = fromIsoCurvatureRaw(raw);
  m.mechanical_system_lockout = static_cast<BitState>(p[2] & 0x3);
  m.steering_readiness = static_cast<BitState>((p[2] >> 2) & 0x3);
  m.steering_input_position = static_cast<BitState>((p[2] >> 4) & 0x3);
  m.request_reset_command_status = static_cast<BitState>((p[2] >> 6) & 0x3);
  m.limit_status = static_cast<LimitStatus>(limit);
  m.exit_reason_code = p[4] & 0x3F;
  m.remote_engage_switch = static_cast<BitState>((p[4] >> 6) & 0x3);
  return m;
}

Payload MachineSelectedSpeedCommand::encode() const {
  const std::string n = kName;
  Payload p = filled();
  put16(p, 0, static_cast<std::uint16_t>(scaleUnsigned(n + ".speed_setpoint", speed_setpoint, 0.001, kMaxValid16)));
  put16(p, 2, static_cast<std::uint16_t>(scaleUnsigned(n + ".speed_limit", speed_limit, 0.001, kMaxValid16)));
  p[7] = static_cast<std::uint8_t>(0xFC | bits2(n + ".direction", u8(direction)));
  return p;
}

std::optional<MachineSelectedSpeedCommand> MachineSelectedSpeedCommand::decode(const Payload& p, std::string* problem) {
  const std::uint16_t setpoint = get16(p, 0);
  const std::uint16_t limit = get16(p, 2);
  if (setpoint > kMaxValid16) {
    setProblem(problem, "speed setpoint raw " + hex(setpoint) + " is a J1939 error/not-available code");
    return std::nullopt;
  }
  if (limit > kMaxValid16) {
    setProblem(problem, "speed limit raw " + hex(limit) + " is a J1939 error/not-available code");
    return std::nullopt;
  }
  MachineSelectedSpeedCommand m;
  m.speed_setpoint = setpoint * 0.001;
  m.speed_limit = limit * 0.001;
  m.direction = static_cast<MachineDirection>(p[7] & 0x3);
  return m;
}

Payload MachineSelectedSpeed::encode() const {
  const std::string n = kName;
  Payload p = filled();
  encodeSpeedDistance(p, n, *this);
  if (exit_reason_code > 0x3F) failInput(n + ".exit_reason_code", std::to_string(exit_reason_code), "6 bits: 0..63");
  p[6] = static_cast<std::uint8_t>(0xC0 | exit_reason_code);  // bits 6-7 reserved
  if (!validSpeedSource(u8(source))) {
    failInput(n + ".source", std::to_string(u8(source)), "5 and 6 are reserved, valid: 0..4, 7");
  }
  p[7] = static_cast<std::uint8_t>(u8(direction) | (u8(source) << 2) | (limitStatus(n + ".limit_status", limit_status) << 5));
  return p;
}

std::optional<MachineSelectedSpeed> MachineSelectedSpeed::decode(const Payload& p, std::string* problem) {
  MachineSelectedSpeed m;
  if (!decodeSpeedDistance(p, m, problem)) return std::nullopt;
  const std::uint8_t source = (p[7] >> 2) & 0x7;
  const std::uint8_t limit = p[7] >> 5;
  if (!validSpeedSource(source)) {
    setProblem(problem, "speed source " + std::to_string(source) + " is reserved");
    return std::nullopt;
  }
  if (!validLimitStatus(limit)) {
    setProblem(problem, "limit status " + std::to_string(limit) + " is reserved");
    return std::nullopt;
  }
  m.exit_reason_code = p[6] & 0x3F;
  m.source = static_cast<SpeedSource>(source);
  m.limit_status = static_cast<LimitStatus>(limit);
  return m;
}

Payload GroundBasedSpeedDistance::encode() const {
  Payload p = filled();  // byte 6 reserved
  encodeSpeedDistance(p, kName, *this);
  p[7] = static_cast<std::uint8_t>(0xFC | u8(direction));
  return p;
}

std::optional<GroundBasedSpeedDistance> GroundBasedSpeedDistance::decode(const Payload& p, std::string* problem) {
  GroundBasedSpeedDistance m;
  return decodedOr(decodeSpeedDistance(p, m, problem), m);
}

Payload WheelBasedSpeedDistance::encode() const {
  const std::string n = kName;
  Payload p = filled();
  encodeSpeedDistance(p, n, *this);
  p[6] = max_time_of_tractor_power_min;
  p[7] = static_cast<std::uint8_t>(u8(direction) | (bits2(n + ".key_switch", u8(key_switch)) << 2) |
                                   (bits2(n + ".implement_start_stop", u8(implement_start_stop)) << 4) |
                                   (bits2(n + ".operator_direction_reversed", u8(operator_direction_reversed)) << 6));
  return p;
}

std::optional<WheelBasedSpeedDistance> WheelBasedSpeedDistance::decode(const Payload& p, std::string* problem) {
  WheelBasedSpeedDistance m;
  if (!decodeSpeedDistance(p, m, problem)) return std::nullopt;
  m.max_time_of_tractor_power_min = p[6];
  m.key_switch = static_cast<BitState>((p[7] >> 2) & 0x3);
  m.implement_start_stop = static_cast<BitState>((p[7] >> 4) & 0x3);
  m.operator_direction_reversed = static_cast<BitState>((p[7] >> 6) & 0x3);
  return m;
}

Payload TractorFunctionCommand::encode() const { return encodeFunctions(kName, *this); }
Payload TractorFunctionStatus::encode() const { return encodeFunctions(kName, *this); }

std::optional<TractorFunctionCommand> TractorFunctionCommand::decode(const Payload& p, std::string* problem) {
  TractorFunctionCommand m;
  return decodedOr(decodeFunctions(p, m, problem), m);
}

std::optional<TractorFunctionStatus> TractorFunctionStatus::decode(const Payload& p, std::string* problem) {
  TractorFunctionStatus m;
  return decodedOr(decodeFunctions(p, m, problem), m);
}

Payload StopAllImplementOperations::encode() const {
  Payload p = filled();  // bytes 0-5 reserved
  p[6] = transition_count;
  p[7] = static_cast<std::uint8_t>(0xFC | bits2(std::string(kName) + ".state", u8(state)));
  return p;
}

std::optional<StopAllImplementOperations> StopAllImplementOperations::decode(const Payload& p, std::string* problem) {
  // Every 2-bit code is meaningful (error stops, n/a says nothing); reserved bits are not checked,
  // as receivers of the ISOBUS shortcut button do not check them either.
  (void)problem;
  StopAllImplementOperations m;
  m.transition_count = p[6];
  m.state = static_cast<ImplementOperations>(p[7] & 0x3);
  return m;
}

namespace {

template <class T>
struct Type {
  using type = T;
};

// Calls f(Type<T>{}) for the message type T of IsoMessage carrying `pgn`; false if none does.
template <class F, std::size_t... I>
bool withTypeOf(std::uint32_t pgn, F&& f, std::index_sequence<I...>) {
  return ((std::variant_alternative_t<I, IsoMessage>::kPgn == pgn
               ? (f(Type<std::variant_alternative_t<I, IsoMessage>>{}), true)
               : false) ||
          ...);
}

template <class F>
bool withTypeOf(std::uint32_t pgn, F&& f) {
  return withTypeOf(pgn, std::forward<F>(f), std::make_index_sequence<std::variant_size_v<IsoMessage>>{});
}

}  // namespace

std::uint32_t pgnOf(const IsoMessage& message) {
  return std::visit([](const auto& m) { return std::decay_t<decltype(m)>::kPgn; }, message);
}

bool knownPgn(std::uint32_t pgn) {
  return withTypeOf(pgn, [](auto) {});
}

std::optional<std::uint8_t> pgnLength(std::uint32_t pgn) {
  std::optional<std::uint8_t> length;
  withTypeOf(pgn, [&](auto t) { length = decltype(t)::type::kLength; });
  return length;
}

std::string pgnName(std::uint32_t pgn) {
  std::string name = "PGN " + hex(pgn);
  withTypeOf(pgn, [&](auto t) { name = decltype(t)::type::kName; });
  return name;
}

std::optional<IsoMessage> decodePayload(std::uint32_t pgn, const Payload& payload, std::string* problem) {
  std::optional<IsoMessage> message;
  const bool known = withTypeOf(pgn, [&](auto t) {
    if (auto m = decltype(t)::type::decode(payload, problem)) message = std::move(*m);
  });
  if (!known) setProblem(problem, "no message type carries PGN " + hex(pgn));
  return message;
}

can_frame encodeFrame(const IsoMessage& message, const Addressing& addressing) {
  return std::visit(
      [&](const auto& m) {
        using T = std::decay_t<decltype(m)>;
        J1939Id id;
        id.pgn = T::kPgn;
        id.priority = addressing.priority.value_or(T::kDefaultPriority);
        id.source = addressing.source;
        id.destination = addressing.destination;
        const Payload payload = m.encode();
        can_frame f{};
        f.can_id = encodeJ1939Id(id) | CAN_EFF_FLAG;
        f.can_dlc = T::kLength;
        std::memcpy(f.data, payload.data(), T::kLength);
        return f;
      },
      message);
}

}  // namespace can
}  // namespace tractor_coop
