#include "tractor_coop_link/Envelope.hpp"

#include <sodium.h>

#include <cstring>

namespace tractor_coop {
namespace {

const char kDomain[] = "tractor_coop_link/v1";
constexpr std::size_t kMaxSenderLen = 32;

void putU32(crypto_auth_hmacsha256_state& st, std::uint32_t v) {
  const std::uint8_t b[4] = {static_cast<std::uint8_t>(v >> 24), static_cast<std::uint8_t>(v >> 16),
                             static_cast<std::uint8_t>(v >> 8), static_cast<std::uint8_t>(v)};
  crypto_auth_hmacsha256_update(&st, b, 4);
}

void putU64(crypto_auth_hmacsha256_state& st, std::uint64_t v) {
  std::uint8_t b[8];
  for (int i = 0; i < 8; ++i) b[i] = static_cast<std::uint8_t>(v >> (56 - 8 * i));
  crypto_auth_hmacsha256_update(&st, b, 8);
}

void putBytes(crypto_auth_hmacsha256_state& st, const void* p, std::size_t n) {
  putU32(st, static_cast<std::uint32_t>(n));
  if (n > 0) crypto_auth_hmacsha256_update(&st, static_cast<const unsigned char*>(p), n);
}

// Bounds-checked big-endian reader over untrusted bytes.
struct Reader {
  const std::uint8_t* p;
  std::size_t n;
  std::size_t pos = 0;
  bool take(std::size_t k) const { return n - pos >= k; }
  std::int64_t i64() {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v = (v << 8) | p[pos++];
    return static_cast<std::int64_t>(v);
  }
  std::int32_t i32() {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v = (v << 8) | p[pos++];
    return static_cast<std::int32_t>(v);
  }
};

}  // namespace

const char* dropReasonName(DropReason reason) {
  switch (reason) {
    case DropReason::Oversized:
      return "oversized";
    case DropReason::Truncated:
      return "truncated";
    case DropReason::Undecodable:
      return "undecodable";
    case DropReason::UnknownSender:
      return "unknown_sender";
    case DropReason::BadTag:
      return "bad_tag";
    case DropReason::Replayed:
      return "replayed";
    case DropReason::UnprovenBoot:
      return "unproven_boot";
  }
  return "unknown";
}

Tag computeTag(const PairingKey& key, const std::string& channel,
               const tractor_coop_lcm::auth_envelope_t& env) {
  ensureSodium();
  crypto_auth_hmacsha256_state st;
  crypto_auth_hmacsha256_init(&st, key.bytes().data(), key.bytes().size());
  putBytes(st, kDomain, sizeof(kDomain) - 1);
  putBytes(st, channel.data(), channel.size());
  putBytes(st, env.sender_id.data(), env.sender_id.size());
  putU64(st, static_cast<std::uint64_t>(env.boot_id));
  putU64(st, static_cast<std::uint64_t>(env.seq));
  putU32(st, static_cast<std::uint32_t>(env.payload_type));
  putBytes(st, env.payload.data(), env.payload.size());
  Tag tag{};
  crypto_auth_hmacsha256_final(&st, tag.data());
  sodium_memzero(&st, sizeof(st));
  return tag;
}

bool verifyTag(const PairingKey& key, const std::string& channel,
               const tractor_coop_lcm::auth_envelope_t& env) {
  const Tag expected = computeTag(key, channel, env);
  return crypto_verify_32(expected.data(), reinterpret_cast<const unsigned char*>(env.tag)) == 0;
}

std::vector<std::uint8_t> sealEnvelope(const PairingKey& key, const std::string& channel,
                                       const std::string& sender_id, std::int64_t boot_id,
                                       std::int64_t seq, std::int32_t payload_type,
                                       const std::vector<std::uint8_t>& payload) {
  tractor_coop_lcm::auth_envelope_t env;
  env.sender_id = sender_id;
  env.boot_id = boot_id;
  env.seq = seq;
  env.payload_type = payload_type;
  env.payload_size = static_cast<std::int32_t>(payload.size());
  env.payload = payload;
  const Tag tag = computeTag(key, channel, env);
  std::memcpy(env.tag, tag.data(), tag.size());
  return encodeLcm(env);
}

ParsedEnvelope parseEnvelope(const std::uint8_t* data, std::size_t size, std::size_t max_size) {
  ParsedEnvelope out;
  auto fail = [&](DropReason r, std::string detail) {
    out.ok = false;
    out.reason = r;
    out.detail = std::move(detail);
    return out;
  };
  if (size > max_size) {
    return fail(DropReason::Oversized,
                std::to_string(size) + " bytes > max " + std::to_string(max_size));
  }
  Reader r{data, size};
  const std::int64_t hash = tractor_coop_lcm::auth_envelope_t::getHash();
  if (!r.take(8)) {
    // Too short to tell: truncated if what is there matches the fingerprint's first bytes.
    std::uint8_t h[8];
    for (int i = 0; i < 8; ++i) h[i] = static_cast<std::uint8_t>(static_cast<std::uint64_t>(hash) >> (56 - 8 * i));
    if (size > 0 && std::memcmp(h, data, size) == 0) {
      return fail(DropReason::Truncated, std::to_string(size) + " bytes, fingerprint cut");
    }
    return fail(DropReason::Undecodable, std::to_string(size) + " bytes, not an envelope");
  }
  if (r.i64() != hash) return fail(DropReason::Undecodable, "wrong LCM fingerprint");
  const auto truncated = [&](const char* where) {
    return fail(DropReason::Truncated, std::to_string(size) + " bytes, ends in " + where);
  };
  if (!r.take(4)) return truncated("sender_id length");
  const std::int32_t sender_len = r.i32();  // includes the terminating NUL
  if (sender_len < 2 || sender_len > static_cast<std::int32_t>(kMaxSenderLen) + 1) {
    return fail(DropReason::Undecodable, "sender_id length " + std::to_string(sender_len));
  }
  if (!r.take(static_cast<std::size_t>(sender_len))) return truncated("sender_id");
  const char* s = reinterpret_cast<const char*>(data + r.pos);
  if (s[sender_len - 1] != '\0' || std::memchr(s, '\0', sender_len - 1) != nullptr) {
    return fail(DropReason::Undecodable, "sender_id not a NUL-terminated string");
  }
  r.pos += static_cast<std::size_t>(sender_len);
  if (!r.take(8 + 8 + 4 + 4)) return truncated("header");
  const std::int64_t boot = r.i64();
  const std::int64_t seq = r.i64();
  r.i32();  // payload_type: checked by the receiver against the channel
  const std::int32_t payload_size = r.i32();
  if (boot == 0) return fail(DropReason::Undecodable, "boot_id 0");
  if (seq < 1) return fail(DropReason::Undecodable, "seq " + std::to_string(seq));
  if (payload_size < 0 || static_cast<std::size_t>(payload_size) > max_size) {
    return fail(DropReason::Undecodable, "payload_size " + std::to_string(payload_size));
  }
  if (!r.take(static_cast<std::size_t>(payload_size))) return truncated("payload");
  r.pos += static_cast<std::size_t>(payload_size);
  if (!r.take(32)) return truncated("tag");
  r.pos += 32;
  if (r.pos != size) {
    return fail(DropReason::Undecodable, std::to_string(size - r.pos) + " bytes after the tag");
  }
  // Every length is now known to be consistent, so the generated decoder is safe to run.
  if (out.env.decode(data, 0, static_cast<int>(size)) != static_cast<int>(size)) {
    return fail(DropReason::Undecodable, "LCM decode failed");
  }
  out.ok = true;
  return out;
}

}  // namespace tractor_coop
