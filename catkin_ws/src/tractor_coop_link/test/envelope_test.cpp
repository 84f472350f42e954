#include <gtest/gtest.h>
#include <sodium.h>

#include <cstring>
#include <random>
#include <set>

#include "TestUtil.hpp"
#include <tractor_coop_lcm/heartbeat_t.hpp>
#include <tractor_coop_lcm/tractor_state_t.hpp>

#include "tractor_coop_link/Envelope.hpp"

using namespace tractor_coop;
using tractor_coop::test::keyOf;

namespace {

const std::string kChannel = "TRACTOR_COOP/rt1/STATE";

std::vector<std::uint8_t> samplePayload() {
  tractor_coop_lcm::tractor_state_t s{};
  s.stamp_ns = 123456789;
  s.x = 12.5;
  s.y = -3.25;
  s.yaw = 0.7;
  s.speed = 1.1;
  s.pass_index = 4;
  s.turn_state = 7;
  s.d1 = 2.0;
  s.d2 = 3.0;
  s.flags = tractor_coop_lcm::tractor_state_t::FLAG_AUTONOMOUS;
  return encodeLcm(s);
}

std::vector<std::uint8_t> samplePacket(const PairingKey& key) {
  return sealEnvelope(key, kChannel, "rt1", 0x1122334455667788LL, 42,
                      tractor_coop_lcm::auth_envelope_t::PAYLOAD_TRACTOR_STATE, samplePayload());
}

bool acceptedWith(const PairingKey& key, const std::string& channel,
                  const std::vector<std::uint8_t>& bytes) {
  const ParsedEnvelope p = parseEnvelope(bytes.data(), bytes.size(), 1400);
  return p.ok && verifyTag(key, channel, p.env);
}

void appendU32(std::vector<std::uint8_t>& v, std::uint32_t x) {
  for (int i = 3; i >= 0; --i) v.push_back(static_cast<std::uint8_t>(x >> (8 * i)));
}
void appendU64(std::vector<std::uint8_t>& v, std::uint64_t x) {
  for (int i = 7; i >= 0; --i) v.push_back(static_cast<std::uint8_t>(x >> (8 * i)));
}
void appendLenBytes(std::vector<std::uint8_t>& v, const void* p, std::size_t n) {
  appendU32(v, static_cast<std::uint32_t>(n));
  const auto* b = static_cast<const std::uint8_t*>(p);
  v.insert(v.end(), b, b + n);
}

}  // namespace

TEST(Envelope, SealThenParseRoundTripsEveryField) {
  const PairingKey key = keyOf(0x5a);
  const auto bytes = samplePacket(key);
  const ParsedEnvelope p = parseEnvelope(bytes.data(), bytes.size(), 1400);
  ASSERT_TRUE(p.ok) << p.detail;
  EXPECT_EQ(p.env.sender_id, "rt1");
  EXPECT_EQ(p.env.boot_id, 0x1122334455667788LL);
  EXPECT_EQ(p.env.seq, 42);
  EXPECT_EQ(p.env.payload_type, tractor_coop_lcm::auth_envelope_t::PAYLOAD_TRACTOR_STATE);
  EXPECT_EQ(p.env.payload, samplePayload());
  EXPECT_TRUE(verifyTag(key, kChannel, p.env));
  tractor_coop_lcm::tractor_state_t s{};
  ASSERT_TRUE(decodeLcmExact(p.env.payload, s));
  EXPECT_EQ(s.turn_state, 7);
  EXPECT_DOUBLE_EQ(s.x, 12.5);
}

TEST(Envelope, TagIsTheDocumentedHmacSha256) {
  // Rebuild the authenticated bytes by hand from docs/link.md and compare with libsodium's
  // one-shot HMAC-SHA256: pins the wire format of the tag.
  const PairingKey key = keyOf(0x21);
  tractor_coop_lcm::auth_envelope_t env;
  env.sender_id = "rt2";
  env.boot_id = -5;
  env.seq = 7;
  env.payload_type = 3;
  env.payload = {1, 2, 3, 250};
  env.payload_size = 4;
  std::vector<std::uint8_t> msg;
  const std::string domain = "tractor_coop_link/v1";
  const std::string channel = "TRACTOR_COOP/rt2/HEARTBEAT";
  appendLenBytes(msg, domain.data(), domain.size());
  appendLenBytes(msg, channel.data(), channel.size());
  appendLenBytes(msg, env.sender_id.data(), env.sender_id.size());
  appendU64(msg, static_cast<std::uint64_t>(env.boot_id));
  appendU64(msg, 7);
  appendU32(msg, 3);
  appendLenBytes(msg, env.payload.data(), env.payload.size());
  Tag expected{};
  ASSERT_EQ(sodium_init() >= 0, true);
  crypto_auth_hmacsha256(expected.data(), msg.data(), msg.size(), key.bytes().data());
  EXPECT_EQ(computeTag(key, channel, env), expected);
}

TEST(Envelope, WrongKeyOrOtherChannelFailsVerification) {
  const auto bytes = samplePacket(keyOf(1));
  EXPECT_TRUE(acceptedWith(keyOf(1), kChannel, bytes));
  EXPECT_FALSE(acceptedWith(keyOf(2), kChannel, bytes));
  EXPECT_FALSE(acceptedWith(keyOf(1), "TRACTOR_COOP/rt1/COMMAND", bytes));
}

TEST(Envelope, EverySingleBitFlipIsRejected) {
  const PairingKey key = keyOf(9);
  const auto good = samplePacket(key);
  int rejected = 0;
  for (std::size_t i = 0; i < good.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      auto bad = good;
      bad[i] ^= static_cast<std::uint8_t>(1u << bit);
      EXPECT_FALSE(acceptedWith(key, kChannel, bad)) << "byte " << i << " bit " << bit;
      ++rejected;
    }
  }
  EXPECT_EQ(rejected, static_cast<int>(good.size() * 8));
}

TEST(Envelope, EveryPrefixIsTruncated) {
  const auto good = samplePacket(keyOf(3));
  for (std::size_t n = 1; n < good.size(); ++n) {
    const ParsedEnvelope p = parseEnvelope(good.data(), n, 1400);
    EXPECT_FALSE(p.ok);
    EXPECT_EQ(p.reason, DropReason::Truncated) << n << " bytes: " << p.detail;
  }
  EXPECT_EQ(parseEnvelope(good.data(), 0, 1400).reason, DropReason::Undecodable);
}

TEST(Envelope, OversizedIsRejectedBeforeParsing) {
  auto big = samplePacket(keyOf(3));
  const ParsedEnvelope ok = parseEnvelope(big.data(), big.size(), big.size());
  EXPECT_TRUE(ok.ok);
  const ParsedEnvelope p = parseEnvelope(big.data(), big.size(), big.size() - 1);
  EXPECT_FALSE(p.ok);
  EXPECT_EQ(p.reason, DropReason::Oversized);
}

TEST(Envelope, TrailingBytesAndRandomBytesAreUndecodable) {
  auto longer = samplePacket(keyOf(3));
  longer.push_back(0);
  EXPECT_EQ(parseEnvelope(longer.data(), longer.size(), 1400).reason, DropReason::Undecodable);
  std::mt19937 rng(7);
  for (int i = 0; i < 2000; ++i) {
    std::vector<std::uint8_t> junk(8 + rng() % 600);
    for (auto& b : junk) b = static_cast<std::uint8_t>(rng());
    const ParsedEnvelope p = parseEnvelope(junk.data(), junk.size(), 1400);
    EXPECT_FALSE(p.ok);
    EXPECT_EQ(p.reason, DropReason::Undecodable);
  }
}

TEST(Envelope, HostileLengthsAreRejectedWithoutTrustingThem) {
  // Right fingerprint, then lengths that would make the generated decoder allocate gigabytes or
  // read out of bounds.
  const auto good = samplePacket(keyOf(3));
  const std::size_t sender_len_at = 8;
  const std::size_t payload_size_at = 8 + 4 + 4 /* "rt1\0" */ + 8 + 8 + 4;
  for (std::uint32_t bad : {0u, 1u, 0xffffffffu, 0x7fffffffu, 40u}) {
    auto v = good;
    for (int i = 0; i < 4; ++i) v[sender_len_at + i] = static_cast<std::uint8_t>(bad >> (24 - 8 * i));
    const ParsedEnvelope p = parseEnvelope(v.data(), v.size(), 1400);
    EXPECT_FALSE(p.ok) << bad;
  }
  for (std::uint32_t bad : {0x7fffffffu, 0x80000000u, 0xffffffffu, 5000u}) {
    auto v = good;
    for (int i = 0; i < 4; ++i) v[payload_size_at + i] = static_cast<std::uint8_t>(bad >> (24 - 8 * i));
    const ParsedEnvelope p = parseEnvelope(v.data(), v.size(), 1400);
    EXPECT_FALSE(p.ok) << bad;
    EXPECT_EQ(p.reason, DropReason::Undecodable) << bad << ": " << p.detail;
  }
}

TEST(Envelope, ZeroBootAndNonPositiveSeqAreUndecodable) {
  const PairingKey key = keyOf(4);
  const auto zero_boot = sealEnvelope(key, kChannel, "rt1", 0, 1, 1, samplePayload());
  EXPECT_EQ(parseEnvelope(zero_boot.data(), zero_boot.size(), 1400).reason,
            DropReason::Undecodable);
  const auto zero_seq = sealEnvelope(key, kChannel, "rt1", 5, 0, 1, samplePayload());
  EXPECT_EQ(parseEnvelope(zero_seq.data(), zero_seq.size(), 1400).reason, DropReason::Undecodable);
}

TEST(Envelope, DecodeLcmExactRejectsWrongSizes) {
  auto payload = samplePayload();
  tractor_coop_lcm::tractor_state_t s{};
  EXPECT_TRUE(decodeLcmExact(payload, s));
  payload.push_back(1);
  EXPECT_FALSE(decodeLcmExact(payload, s));
  payload.resize(payload.size() - 2);
  EXPECT_FALSE(decodeLcmExact(payload, s));
  tractor_coop_lcm::heartbeat_t hb{};
  EXPECT_FALSE(decodeLcmExact(samplePayload(), hb));  // right size would be a coincidence
}

TEST(Envelope, DropReasonNamesAreDistinct) {
  std::set<std::string> names;
  for (int i = 0; i < kDropReasonCount; ++i) names.insert(dropReasonName(static_cast<DropReason>(i)));
  EXPECT_EQ(names.size(), static_cast<std::size_t>(kDropReasonCount));
  EXPECT_EQ(std::string(dropReasonName(DropReason::BadTag)), "bad_tag");
}
