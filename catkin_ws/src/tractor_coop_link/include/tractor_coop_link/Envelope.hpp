#pragma once

#include <tractor_coop_lcm/auth_envelope_t.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "tractor_coop_link/PairingKey.hpp"

namespace tractor_coop {

/// Why a received packet was dropped. Every reason has its own counter in LinkStats.
enum class DropReason : int {
  Oversized = 0,  ///< more bytes than max_packet_bytes
  Truncated,      ///< starts like an envelope but ends early
  Undecodable,    ///< not an envelope, bad lengths, trailing bytes, wrong payload type or payload
  UnknownSender,  ///< sender id is not the paired peer (our own id reflected back included)
  BadTag,         ///< HMAC-SHA256 tag does not verify (wrong key or altered bytes)
  Replayed,       ///< sequence number not above the last accepted one, or a retired boot
  UnprovenBoot,   ///< authentic but from a boot of the peer not yet proven fresh (see docs/link.md)
};
constexpr int kDropReasonCount = 7;

/// Short snake_case name of a reason ("bad_tag"), used in logs and diagnostics keys.
const char* dropReasonName(DropReason reason);

using Tag = std::array<std::uint8_t, 32>;

/// HMAC-SHA256 over "tractor_coop_link/v1" || channel || sender_id || boot_id || seq ||
/// payload_type || payload, each variable-length part prefixed with its length (u32 big-endian),
/// integers big-endian; binding the channel stops a packet being moved to another channel.
Tag computeTag(const PairingKey& key, const std::string& channel,
               const tractor_coop_lcm::auth_envelope_t& env);

/// Constant-time check of env.tag against computeTag().
bool verifyTag(const PairingKey& key, const std::string& channel,
               const tractor_coop_lcm::auth_envelope_t& env);

/// Builds, signs and encodes one envelope.
std::vector<std::uint8_t> sealEnvelope(const PairingKey& key, const std::string& channel,
                                       const std::string& sender_id, std::int64_t boot_id,
                                       std::int64_t seq, std::int32_t payload_type,
                                       const std::vector<std::uint8_t>& payload);

/// Result of parseEnvelope: ok, or the drop reason and a one-line detail.
struct ParsedEnvelope {
  bool ok = false;
  DropReason reason = DropReason::Undecodable;
  std::string detail;
  tractor_coop_lcm::auth_envelope_t env;
};

/// Decodes untrusted bytes into an envelope without trusting any length inside them (the
/// lcm-gen decoder would allocate whatever payload_size claims): checks the LCM fingerprint,
/// every length against the bytes present, sender id 1..32 chars, boot_id != 0, seq >= 1,
/// payload_size in [0, size], and that nothing follows the tag. Says nothing of authenticity.
ParsedEnvelope parseEnvelope(const std::uint8_t* data, std::size_t size, std::size_t max_size);

/// LCM-encodes a message (payload of an envelope).
template <class T>
std::vector<std::uint8_t> encodeLcm(const T& msg) {
  std::vector<std::uint8_t> out(static_cast<std::size_t>(msg.getEncodedSize()));
  msg.encode(out.data(), 0, static_cast<int>(out.size()));
  return out;
}

/// Decodes a payload that must be exactly one T. Only for the payload types of this package,
/// which hold fixed-size fields only, so the generated decoder never allocates from input.
template <class T>
bool decodeLcmExact(const std::vector<std::uint8_t>& bytes, T& out) {
  if (bytes.size() != static_cast<std::size_t>(out.getEncodedSize())) return false;
  return out.decode(bytes.data(), 0, static_cast<int>(bytes.size())) ==
         static_cast<int>(bytes.size());
}

}  // namespace tractor_coop
