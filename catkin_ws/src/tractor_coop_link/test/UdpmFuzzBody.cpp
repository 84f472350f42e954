#include "UdpmFuzzBody.hpp"

#include <cstdio>
#include <cstdlib>
#include <vector>

#include "UdpmReference.hpp"
#include <tractor_coop_lcm/coop_command_t.hpp>
#include <tractor_coop_lcm/heartbeat_t.hpp>
#include <tractor_coop_lcm/tractor_state_t.hpp>

#include "tractor_coop_link/Channels.hpp"
#include "tractor_coop_link/Envelope.hpp"
#include "tractor_coop_link/UdpmWire.hpp"

namespace tractor_coop {
namespace test {
namespace {

struct Setup {
  std::vector<std::string> accepted, own;
  UdpmParser parser{1400};
  PairingKey key = PairingKey(PairingKey::Bytes{});
  Setup() {
    for (ChannelKind k : {ChannelKind::TractorState, ChannelKind::CoopCommand, ChannelKind::Heartbeat}) {
      accepted.push_back(channelName("TRACTOR_COOP", "rt2", k));
      own.push_back(channelName("TRACTOR_COOP", "rt1", k));
    }
    for (const auto& c : accepted) parser.addChannel(c, true);
    for (const auto& c : own) parser.addChannel(c, false);
  }
};

[[noreturn]] void fail(const char* what, const std::string& a, const std::string& b) {
  std::fprintf(stderr, "udpm fuzz: %s: parser %s, reference %s\n", what, a.c_str(), b.c_str());
  std::abort();
}

void decodeEnvelope(const Setup& s, const std::string& channel, const std::uint8_t* data, std::size_t size) {
  const ParsedEnvelope p = parseEnvelope(data, size, 1400);
  if (!p.ok) return;
  (void)verifyTag(s.key, channel, p.env);
  tractor_coop_lcm::tractor_state_t state{};
  tractor_coop_lcm::coop_command_t command{};
  tractor_coop_lcm::heartbeat_t hb{};
  (void)decodeLcmExact(p.env.payload, state);
  (void)decodeLcmExact(p.env.payload, command);
  (void)decodeLcmExact(p.env.payload, hb);
}

}  // namespace

std::string udpmFuzzOne(const std::uint8_t* data, std::size_t size) {
  static const Setup s;
  const UdpmParsed p = s.parser.parse(data, size);
  std::string outcome = p.kind == UdpmParsed::Kind::Accepted  ? "accepted"
                        : p.kind == UdpmParsed::Kind::OwnEcho ? "own_echo"
                                                              : udpmDropName(p.reason);
  const ReferenceVerdict ref = referenceClassify(
      std::string(reinterpret_cast<const char*>(data), size), 1400, s.accepted, s.own);
  if (ref.outcome != outcome) fail("verdicts differ", outcome, ref.outcome);
  if (p.kind != UdpmParsed::Kind::Dropped) {
    if (p.payload != data + ref.payload_offset || p.payload_size != ref.payload_size) {
      fail("payload bounds differ", std::to_string(p.payload - data) + "+" + std::to_string(p.payload_size),
           std::to_string(ref.payload_offset) + "+" + std::to_string(ref.payload_size));
    }
  }
  if (p.kind == UdpmParsed::Kind::Accepted) {
    decodeEnvelope(s, s.parser.channel(p.channel_index), p.payload, p.payload_size);
  }
  decodeEnvelope(s, s.accepted[0], data, size);
  return outcome;
}

}  // namespace test
}  // namespace tractor_coop
