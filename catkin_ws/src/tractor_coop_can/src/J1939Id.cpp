#include "tractor_coop_can/J1939Id.hpp"

#include <cstdio>
#include <string>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {
namespace can {

namespace {
std::string hex(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "0x%X", v);
  return buf;
}
}  // namespace

bool isPdu1(std::uint32_t pgn) { return ((pgn >> 8) & 0xFF) < 240; }

std::uint32_t encodeJ1939Id(const J1939Id& id) {
  if (id.priority > 7) failInput("J1939 priority", std::to_string(id.priority), "must be 0..7");
  if (id.pgn > 0x1FFFF) {
    failInput("J1939 PGN", hex(id.pgn), "must fit in 17 bits (DP|PF|PS; EDP = 1 is not J1939)");
  }
  std::uint32_t ps = id.pgn & 0xFF;
  if (isPdu1(id.pgn)) {
    if (ps != 0) failInput("J1939 PGN", hex(id.pgn), "a PDU1 PGN (PF < 240) has a zero low byte");
    ps = id.destination;
  } else if (id.destination != kGlobalAddress) {
    failInput("J1939 destination for PDU2 PGN " + hex(id.pgn), hex(id.destination),
              "PDU2 messages are broadcast; use 0xFF");
  }
  return (static_cast<std::uint32_t>(id.priority) << 26) | ((id.pgn & 0x1FF00) << 8) | (ps << 8) | id.source;
}

std::optional<J1939Id> decodeJ1939Id(std::uint32_t id29) {
  if (id29 > 0x1FFFFFFF) return std::nullopt;
  if (id29 & (1u << 25)) return std::nullopt;  // EDP
  J1939Id id;
  id.priority = static_cast<std::uint8_t>((id29 >> 26) & 0x7);
  id.source = static_cast<std::uint8_t>(id29 & 0xFF);
  const std::uint32_t pf = (id29 >> 16) & 0xFF;
  const std::uint32_t ps = (id29 >> 8) & 0xFF;
  const std::uint32_t dp = (id29 >> 24) & 0x1;
  if (pf < 240) {
    id.pgn = (dp << 16) | (pf << 8);
    id.destination = static_cast<std::uint8_t>(ps);
  } else {
    id.pgn = (dp << 16) | (pf << 8) | ps;
    id.destination = kGlobalAddress;
  }
  return id;
}

}  // namespace can
}  // namespace tractor_coop
