// The udpm receive path (UdpmParser) against hostile datagrams: the LC03 datagram that crashes
// liblcm 1.3.1, every header field at its boundaries, every truncation, bad channel names, and
// 100,000 random plus 100,000 mutated datagrams checked against an independent reference
// classifier (UdpmReference.hpp), with exact per-reason counts.
#include <gtest/gtest.h>

#include <dirent.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "TestUtil.hpp"
#include "UdpmFuzzBody.hpp"
#include "UdpmReference.hpp"
#include "tractor_coop_core/common/Validate.hpp"
#include <tractor_coop_lcm/coop_command_t.hpp>
#include <tractor_coop_lcm/heartbeat_t.hpp>
#include <tractor_coop_lcm/tractor_state_t.hpp>

#include "tractor_coop_link/Channels.hpp"
#include "tractor_coop_link/Envelope.hpp"
#include "tractor_coop_link/UdpmTransport.hpp"
#include "tractor_coop_link/UdpmWire.hpp"

using namespace tractor_coop;
using tractor_coop::test::referenceClassify;

namespace {

const std::size_t kMaxPayload = 1400;
const std::size_t kMaxDatagram = 8 + 64 + kMaxPayload;  // 1472

std::string u32(std::uint32_t v) {
  return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8), static_cast<char>(v)};
}
std::string u16(std::uint16_t v) { return {static_cast<char>(v >> 8), static_cast<char>(v)}; }

std::string lc02(std::uint32_t seq, const std::string& channel, const std::string& payload) {
  return u32(kUdpmMagicShort) + u32(seq) + channel + std::string(1, '\0') + payload;
}

std::string lc03(std::uint32_t seq, std::uint32_t msg_size, std::uint32_t offset, std::uint16_t no,
                 std::uint16_t count, const std::string& body) {
  return u32(kUdpmMagicFragment) + u32(seq) + u32(msg_size) + u32(offset) + u16(no) + u16(count) + body;
}

class UdpmWire : public ::testing::Test {
 protected:
  UdpmWire() : parser(kMaxPayload) {
    for (ChannelKind k : {ChannelKind::TractorState, ChannelKind::CoopCommand, ChannelKind::Heartbeat}) {
      accepted.push_back(channelName("TRACTOR_COOP", "rt2", k));
      own.push_back(channelName("TRACTOR_COOP", "rt1", k));
    }
    for (const auto& c : accepted) parser.addChannel(c, true);
    for (const auto& c : own) parser.addChannel(c, false);
  }

  std::string outcome(const std::string& d) const {
    const UdpmParsed p = parser.parse(reinterpret_cast<const std::uint8_t*>(d.data()), d.size());
    if (p.kind == UdpmParsed::Kind::Accepted) return "accepted";
    if (p.kind == UdpmParsed::Kind::OwnEcho) return "own_echo";
    return udpmDropName(p.reason);
  }

  /// Parser verdict vs reference verdict for one datagram; counts both.
  void compare(const std::string& d) {
    const UdpmParsed p = parser.parse(reinterpret_cast<const std::uint8_t*>(d.data()), d.size());
    const std::string got = p.kind == UdpmParsed::Kind::Accepted  ? "accepted"
                            : p.kind == UdpmParsed::Kind::OwnEcho ? "own_echo"
                                                                  : udpmDropName(p.reason);
    const auto ref = referenceClassify(d, kMaxPayload, accepted, own);
    ++parser_counts[got];
    ++reference_counts[ref.outcome];
    if (p.kind != UdpmParsed::Kind::Dropped) {
      const std::size_t off = static_cast<std::size_t>(p.payload - reinterpret_cast<const std::uint8_t*>(d.data()));
      if (off != ref.payload_offset || p.payload_size != ref.payload_size) ++payload_mismatches;
    }
    if (got != ref.outcome && mismatches++ < 5) {
      ADD_FAILURE() << "datagram of " << d.size() << " bytes: parser " << got << ", reference " << ref.outcome;
    }
  }

  UdpmParser parser;
  std::vector<std::string> accepted, own;
  std::map<std::string, int> parser_counts, reference_counts;
  int mismatches = 0, payload_mismatches = 0;
};

std::string validEnvelope(std::int64_t seq) {
  const PairingKey key = tractor_coop::test::keyOf(7);
  return [&] {
    const auto b = sealEnvelope(key, "TRACTOR_COOP/rt2/STATE", "rt2", 42, seq, payloadTypeOf(ChannelKind::TractorState),
                                encodeLcm(tractor_coop_lcm::tractor_state_t{}));
    return std::string(b.begin(), b.end());
  }();
}

}  // namespace

TEST_F(UdpmWire, TheDatagramThatCrashesLiblcmIsABadFragment) {
  // LC03, fragment 0 of a subscribed channel, fragment_offset 0xFFFFFFF0, msg_size 1024, 32 bytes
  // of payload: liblcm's uint32 sum 0xFFFFFFF0 + 32 wraps to 16 <= 1024 and memcpy writes 4 GiB
  // past its buffer. Here the sum is 64-bit (and fragment 0 must start at offset 0).
  const std::string crash = lc03(1, 1024, 0xFFFFFFF0u, 0, 1, "TRACTOR_COOP/rt2/STATE" + std::string(1, '\0') + std::string(32, 'A'));
  EXPECT_EQ(outcome(crash), "bad_fragment");
  // The same wrap with a later fragment (offset checked only by the sum).
  EXPECT_EQ(outcome(lc03(1, 1024, 0xFFFFFFF0u, 1, 2, std::string(32, 'A'))), "bad_fragment");
  compare(crash);
  EXPECT_EQ(parser_counts, (std::map<std::string, int>{{"bad_fragment", 1}}));
}

TEST_F(UdpmWire, HeaderFieldsAtZeroOneMaximumAndTheCaps) {
  const std::string ch = accepted[0];
  const std::string env = validEnvelope(1);
  std::vector<std::pair<std::string, std::string>> cases;  // datagram, expected outcome
  // magic: 0, 1, max, the neighbours of LC02 (LC02 + 1 is LC03: then the fragment rules apply).
  for (std::uint32_t m : {0u, 1u, 0xFFFFFFFFu, kUdpmMagicShort - 1, kUdpmMagicFragment + 1}) {
    cases.push_back({u32(m) + u32(1) + ch + std::string(1, '\0') + env, "bad_magic"});
  }
  cases.push_back({u32(kUdpmMagicShort + 1) + u32(1) + ch + std::string(1, '\0') + env, "bad_fragment"});
  // seqno: any value is accepted (LCM's counter wraps).
  for (std::uint32_t s : {0u, 1u, 0xFFFFFFFFu}) cases.push_back({lc02(s, ch, env), "accepted"});
  // A fragment that is consistent: msg 100 bytes, fragment 1 of 2 at offset 90, 10 bytes.
  const std::string ten(10, 'x');
  cases.push_back({lc03(5, 100, 90, 1, 2, ten), "fragment"});
  // msg_size: 0, 1, max, the cap (max_payload_bytes) and one above.
  cases.push_back({lc03(5, 0, 0, 1, 2, ""), "bad_fragment"});
  cases.push_back({lc03(5, 1, 0, 1, 2, "x"), "fragment"});
  cases.push_back({lc03(5, 1, 0, 1, 2, "xy"), "bad_fragment"});
  cases.push_back({lc03(5, 0xFFFFFFFFu, 0, 1, 2, ten), "bad_fragment"});
  cases.push_back({lc03(5, kMaxPayload, kMaxPayload - 10, 1, 2, ten), "fragment"});
  cases.push_back({lc03(5, kMaxPayload + 1, 0, 1, 2, ten), "bad_fragment"});
  // fragment_offset: 0, 1, max, msg_size - body (last fitting) and one more, and the wrap values.
  cases.push_back({lc03(5, 100, 0, 1, 2, ten), "fragment"});
  cases.push_back({lc03(5, 100, 1, 1, 2, ten), "fragment"});
  cases.push_back({lc03(5, 100, 0xFFFFFFFFu, 1, 2, ten), "bad_fragment"});
  cases.push_back({lc03(5, 100, 91, 1, 2, ten), "bad_fragment"});
  cases.push_back({lc03(5, 100, 0xFFFFFFF6u, 1, 2, ten), "bad_fragment"});  // + 10 wraps to 0 in u32
  // fragment_no: 0 (needs offset 0 and a channel), 1, count - 1, count, max.
  cases.push_back({lc03(5, 100, 0, 0, 2, ch + std::string(1, '\0') + ten), "fragment"});
  cases.push_back({lc03(5, 100, 10, 0, 2, ch + std::string(1, '\0') + ten), "bad_fragment"});
  cases.push_back({lc03(5, 100, 0, 0, 2, ten), "bad_fragment"});  // no NUL: no channel
  cases.push_back({lc03(5, 100, 0, 0, 2, std::string(64, 'c') + std::string(1, '\0')), "bad_fragment"});
  cases.push_back({lc03(5, 100, 0, 0, 2, std::string(63, 'c') + std::string(1, '\0')), "fragment"});
  cases.push_back({lc03(5, 100, 0, 0, 2, ch + std::string(1, '\0') + std::string(101, 'x')), "bad_fragment"});
  cases.push_back({lc03(5, 100, 0, 0, 2, ch + std::string(1, '\0') + std::string(100, 'x')), "fragment"});
  cases.push_back({lc03(5, 100, 0, 1, 3, ten), "fragment"});
  cases.push_back({lc03(5, 100, 0, 2, 3, ten), "fragment"});
  cases.push_back({lc03(5, 100, 0, 3, 3, ten), "bad_fragment"});
  cases.push_back({lc03(5, 100, 0, 0xFFFF, 3, ten), "bad_fragment"});
  // fragments_in_msg: 0, 1 (fragment 1 of 1 does not exist), 2, max.
  cases.push_back({lc03(5, 100, 0, 1, 0, ten), "bad_fragment"});
  cases.push_back({lc03(5, 100, 0, 1, 1, ten), "bad_fragment"});
  cases.push_back({lc03(5, 100, 0, 0, 1, ch + std::string(1, '\0') + ten), "fragment"});
  cases.push_back({lc03(5, 100, 0, 1, 0xFFFF, ten), "fragment"});
  // Datagram size: the header boundaries and the cap (8 + 64 + 1400 = 1472).
  cases.push_back({"", "short_header"});
  cases.push_back({u32(kUdpmMagicShort), "short_header"});
  cases.push_back({(u32(kUdpmMagicShort) + u32(1)).substr(0, 7), "short_header"});
  cases.push_back({u32(kUdpmMagicShort) + u32(1), "unterminated_channel"});
  cases.push_back({lc03(5, 100, 0, 1, 2, "").substr(0, 19), "short_header"});
  cases.push_back({lc03(5, 100, 0, 1, 2, ""), "fragment"});
  const std::string fill_max(kMaxDatagram - 8 - ch.size() - 1, 'p');
  cases.push_back({lc02(1, ch, fill_max), "accepted"});
  cases.push_back({lc02(1, ch, fill_max + "p"), "oversized"});
  cases.push_back({lc03(5, 100, 0, 1, 2, std::string(kMaxDatagram - 20 + 1, 'x')), "oversized"});
  cases.push_back({std::string(65536, '\0'), "oversized"});
  // Channel length: 0, 63 (LCM's limit), 64; exact names only.
  cases.push_back({lc02(1, "", env), "unknown_channel"});
  cases.push_back({lc02(1, std::string(63, 'c'), env), "unknown_channel"});
  cases.push_back({lc02(1, std::string(64, 'c'), env), "long_channel"});
  cases.push_back({lc02(1, ch + "X", env), "unknown_channel"});
  cases.push_back({lc02(1, ch.substr(0, ch.size() - 1), env), "unknown_channel"});
  cases.push_back({lc02(1, "TRACTOR_COOP/rt2/.*", env), "unknown_channel"});  // no regex matching
  cases.push_back({lc02(1, own[0], env), "own_echo"});
  cases.push_back({lc02(1, ch, ""), "accepted"});  // empty payload: the link drops it as truncated

  std::map<std::string, int> expected_counts;
  for (const auto& [d, want] : cases) {
    EXPECT_EQ(outcome(d), want) << "case of " << d.size() << " bytes";
    ++expected_counts[want];
    compare(d);
  }
  EXPECT_EQ(parser_counts, expected_counts);
  EXPECT_EQ(reference_counts, expected_counts);
  EXPECT_EQ(payload_mismatches, 0);
}

TEST_F(UdpmWire, EveryTruncationOfValidDatagrams) {
  const std::string ch = accepted[1];
  const std::string d = lc02(9, ch, validEnvelope(3));
  std::map<std::string, int> expected;
  for (std::size_t n = 0; n <= d.size(); ++n) {
    const std::string cut = d.substr(0, n);
    const std::string want = n < 8 ? "short_header" : n < 8 + ch.size() + 1 ? "unterminated_channel" : "accepted";
    EXPECT_EQ(outcome(cut), want) << n;
    ++expected[want];
    compare(cut);
    if (want == "accepted") {
      const UdpmParsed p = parser.parse(reinterpret_cast<const std::uint8_t*>(cut.data()), cut.size());
      EXPECT_EQ(p.payload_size, n - (8 + ch.size() + 1));
    }
  }
  const std::string f = lc03(9, 200, 0, 0, 2, ch + std::string(1, '\0') + std::string(50, 'z'));
  for (std::size_t n = 0; n <= f.size(); ++n) {
    const std::string cut = f.substr(0, n);
    const std::string want = n < 20 ? "short_header" : n < 20 + ch.size() + 1 ? "bad_fragment" : "fragment";
    EXPECT_EQ(outcome(cut), want) << n;
    ++expected[want];
    compare(cut);
  }
  EXPECT_EQ(parser_counts, expected);
  EXPECT_EQ(expected["short_header"], 8 + 20);
  EXPECT_EQ(expected["accepted"], static_cast<int>(d.size() - (8 + ch.size() + 1) + 1));
}

TEST_F(UdpmWire, ChannelNamesWithoutNulAndOversizedNames) {
  std::map<std::string, int> expected;
  const auto expect = [&](const std::string& d, const std::string& want) {
    EXPECT_EQ(outcome(d), want) << d.size();
    ++expected[want];
    compare(d);
  };
  const std::string hdr = u32(kUdpmMagicShort) + u32(77);
  // The real channel name, cut anywhere, with no NUL after it.
  for (std::size_t n = 0; n <= accepted[0].size(); ++n) expect(hdr + accepted[0].substr(0, n), "unterminated_channel");
  // Non-NUL bytes up to the datagram cap, then one over it.
  for (std::size_t n = 0; n + 8 <= kMaxDatagram; n += 7) expect(hdr + std::string(n, '\x01'), "unterminated_channel");
  expect(hdr + std::string(kMaxDatagram - 8, '\xff'), "unterminated_channel");
  expect(hdr + std::string(kMaxDatagram - 7, '\xff'), "oversized");
  // Names from 64 bytes up to what fits, NUL-terminated.
  for (std::size_t n = 64; n + 9 <= kMaxDatagram; n += 13) expect(lc02(1, std::string(n, 'n'), ""), "long_channel");
  expect(lc02(1, std::string(kMaxDatagram - 9, 'n'), ""), "long_channel");
  expect(lc02(1, std::string(kMaxDatagram - 8, 'n'), ""), "oversized");
  // A NUL inside the name ends it: "<ours>\0junk" is ours with payload "junk...".
  expect(lc02(1, accepted[2], "junk"), "accepted");
  expect(hdr + std::string(1, '\0') + accepted[2], "unknown_channel");
  EXPECT_EQ(parser_counts, expected);
  EXPECT_EQ(mismatches, 0);
}

TEST_F(UdpmWire, HundredThousandSeededRandomDatagramsMatchTheReference) {
  std::mt19937_64 rng(20261221);
  bool dense_nul = false;  // per datagram: NUL bytes often (1/8) or rarely (1/256)
  // Appends random bytes up to `size`, 8 from each draw; 1/8 of them 0xff, 1/8 NUL when dense.
  const auto fill = [&](std::string& d, std::size_t size) {
    std::uint64_t r = 0;
    for (std::size_t k = d.size(), j = 0; k < size; ++k, ++j) {
      if (j % 8 == 0) r = rng();
      const auto b = static_cast<std::uint8_t>(r >> (8 * (j % 8)));
      d += b < 32 ? (dense_nul ? char(0) : char(b)) : b < 64 ? char(0xff) : static_cast<char>(b);
    }
  };
  for (int i = 0; i < 100000; ++i) {
    dense_nul = rng() % 2 == 0;
    std::size_t size = rng() % 1600;
    if (i % 50 == 0) size = rng() % 24;
    std::string d;
    const int kind = static_cast<int>(rng() % 4);
    if (kind == 0) d = u32(kUdpmMagicShort);
    if (kind == 1) d = u32(kUdpmMagicFragment);
    if (kind == 2) d = u32(static_cast<std::uint32_t>(rng()));
    d += u32(static_cast<std::uint32_t>(rng()));
    if (kind == 0 && rng() % 2 == 0) {
      const auto& names = rng() % 2 ? accepted : own;
      d += names[rng() % names.size()] + std::string(1, '\0');
    }
    if (kind == 1) {  // fragment fields near the interesting values
      const std::uint32_t sizes[] = {0, 1, 100, 1400, 1401, 0xFFFFFFFFu, static_cast<std::uint32_t>(rng())};
      d += u32(sizes[rng() % 7]) + u32(rng() % 3 == 0 ? static_cast<std::uint32_t>(rng()) : static_cast<std::uint32_t>(rng() % 1500));
      d += u16(static_cast<std::uint16_t>(rng() % 3)) + u16(static_cast<std::uint16_t>(rng() % 4));
    }
    fill(d, size);
    if (kind == 3 || rng() % 8 == 0) d.resize(size);
    compare(d);
  }
  int total = 0;
  for (const auto& [k, n] : parser_counts) total += n;
  EXPECT_EQ(total, 100000);
  EXPECT_EQ(parser_counts, reference_counts);
  EXPECT_EQ(mismatches, 0);
  EXPECT_EQ(payload_mismatches, 0);
  // The generator reaches every outcome, so a parser that refuses everything fails too.
  for (const char* k : {"accepted", "own_echo", "oversized", "short_header", "bad_magic", "bad_fragment", "fragment",
                        "unterminated_channel", "long_channel", "unknown_channel"}) {
    EXPECT_GT(parser_counts[k], 0) << k;
  }
}

TEST_F(UdpmWire, HundredThousandMutationsOfValidDatagramsMatchTheReference) {
  std::mt19937_64 rng(7);
  std::vector<std::string> valid;
  for (int i = 0; i < 6; ++i) valid.push_back(lc02(i, i < 3 ? accepted[i] : own[i - 3], validEnvelope(i + 1)));
  valid.push_back(lc03(1, 300, 0, 0, 2, accepted[0] + std::string(1, '\0') + std::string(100, 'f')));
  valid.push_back(lc03(1, 300, 100, 1, 2, std::string(200, 'g')));
  valid.push_back(lc02(7, accepted[2], std::string(300, 'q')));  // no NUL after the channel's
  const std::uint32_t edges[] = {0, 1, 0xFFFFFFFFu, 0xFFFFFFF0u, 63, 64, 1400, 1401, kUdpmMagicShort, kUdpmMagicFragment};
  for (int i = 0; i < 100000; ++i) {
    std::string d = valid[rng() % valid.size()];
    const int n_mut = 1 + static_cast<int>(rng() % 3);
    for (int m = 0; m < n_mut; ++m) {
      const std::size_t at = d.empty() ? 0 : rng() % d.size();
      switch (rng() % 8) {
        case 0: if (!d.empty()) d[at] = static_cast<char>(d[at] ^ (1 << (rng() % 8))); break;
        case 1: if (!d.empty()) d[at] = static_cast<char>(rng()); break;
        case 2: if (!d.empty()) d[at] = '\0'; break;
        case 3: d.resize(rng() % (d.size() + 1)); break;
        case 4: d.append(rng() % 1500, static_cast<char>(rng() % 3 == 0 ? 0 : rng())); break;
        case 5: d.insert(at, 1, static_cast<char>(rng())); break;
        case 6: if (!d.empty()) d.erase(at, 1); break;
        case 7: {  // a header word at an edge value
          const std::size_t word = 4 * (rng() % 5);
          if (d.size() >= word + 4) d.replace(word, 4, u32(edges[rng() % 10]));
          break;
        }
      }
    }
    compare(d);
  }
  int total = 0;
  for (const auto& [k, n] : parser_counts) total += n;
  EXPECT_EQ(total, 100000);
  EXPECT_EQ(parser_counts, reference_counts);
  EXPECT_EQ(mismatches, 0);
  EXPECT_EQ(payload_mismatches, 0);
  for (const char* k : {"accepted", "own_echo", "short_header", "bad_magic", "bad_fragment", "fragment",
                        "unterminated_channel", "long_channel", "unknown_channel", "oversized"}) {
    EXPECT_GT(parser_counts[k], 0) << k;
  }
}

TEST_F(UdpmWire, ChannelRegistrationRefusesWhatLcmCannotCarry) {
  EXPECT_THROW(parser.addChannel("", true), InvalidInput);
  EXPECT_THROW(parser.addChannel(std::string(64, 'c'), true), InvalidInput);
  EXPECT_THROW(parser.addChannel(std::string("a\0b", 3), true), InvalidInput);
  EXPECT_NO_THROW(parser.addChannel(std::string(63, 'c'), true));
  EXPECT_THROW(encodeUdpmShort(1, std::string(64, 'c'), nullptr, 0), std::length_error);
  const std::vector<std::uint8_t> e = encodeUdpmShort(0x01020304u, "AB", reinterpret_cast<const std::uint8_t*>("xyz"), 3);
  EXPECT_EQ(std::string(e.begin(), e.end()), u32(kUdpmMagicShort) + u32(0x01020304u) + std::string("AB\0xyz", 6));
}

TEST(UdpmUrl, ParsesLcmSyntaxAndRefusesTheRest) {
  const UdpmAddress a = parseUdpmUrl("lcm_url", "udpm://239.255.76.67:7667?ttl=1");
  EXPECT_EQ(a.group, "239.255.76.67");
  EXPECT_EQ(a.port, 7667);
  EXPECT_EQ(a.ttl, 1);
  EXPECT_EQ(parseUdpmUrl("u", "udpm://224.0.0.1:1").ttl, 0);
  EXPECT_EQ(parseUdpmUrl("u", "udpm://239.1.2.3:65535?recv_buf_size=2097152&ttl=0").recv_buf_size, 2097152);
  for (const char* bad : {"memq://", "udpm://", "udpm://239.255.76.67", "udpm://10.0.0.1:7667?ttl=0",
                          "udpm://239.255.76.67:0", "udpm://239.255.76.67:65536", "udpm://239.255.76.67:-1",
                          "udpm://239.255.76.67:7667?ttl=256", "udpm://239.255.76.67:7667?ttl=-1",
                          "udpm://239.255.76.67:7667?ttl=0&ttl=1", "udpm://239.255.76.67:7667?ttl",
                          "udpm://239.255.76.67:7667?foo=1", "udpm://host:7667?ttl=0"}) {
    try {
      parseUdpmUrl("link.lcm_url", bad);
      ADD_FAILURE() << bad << " accepted";
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("link.lcm_url"), std::string::npos) << e.what();
    }
  }
}

// The libFuzzer corpus (scripts/fuzz) replayed through the same chain on every test run.
TEST(UdpmCorpus, ReplaysTheCheckedInFuzzCorpus) {
  const std::string dir = std::string(TRACTOR_COOP_LINK_DIR) + "/test/data/udpm_corpus";
  DIR* d = ::opendir(dir.c_str());
  ASSERT_NE(d, nullptr) << dir;
  std::map<std::string, int> outcomes;
  int files = 0;
  while (dirent* e = ::readdir(d)) {
    if (e->d_name[0] == '.') continue;
    std::ifstream in(dir + "/" + e->d_name, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ++outcomes[tractor_coop::test::udpmFuzzOne(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size())];
    ++files;
  }
  ::closedir(d);
  EXPECT_GE(files, 20);
  // The corpus reaches the envelope behind the parser, and the refusals.
  EXPECT_GT(outcomes["accepted"], 0);
  EXPECT_GT(outcomes["bad_fragment"], 0);
  EXPECT_GT(outcomes["unknown_channel"], 0);
}
