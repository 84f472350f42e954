// Writes seed inputs for udpm_fuzzer into a directory: genuine datagrams of each link channel
// (sealed with the fuzz body's all-zero key, so the fuzzer starts behind the HMAC), fragments,
// and the LC03 datagram that crashes liblcm's receive path.
//   udpm_fuzz_seeds DIR
#include <tractor_coop_lcm/coop_command_t.hpp>
#include <tractor_coop_lcm/heartbeat_t.hpp>
#include <tractor_coop_lcm/tractor_state_t.hpp>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "tractor_coop_link/Channels.hpp"
#include "tractor_coop_link/Envelope.hpp"
#include "tractor_coop_link/UdpmWire.hpp"

using namespace tractor_coop;

namespace {

void write(const std::string& dir, const std::string& name, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(dir + "/seed_" + name, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

void put32(std::vector<std::uint8_t>& v, std::uint32_t x) {
  for (int s = 24; s >= 0; s -= 8) v.push_back(static_cast<std::uint8_t>(x >> s));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: udpm_fuzz_seeds DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  const PairingKey key{PairingKey::Bytes{}};
  const struct {
    ChannelKind kind;
    std::vector<std::uint8_t> payload;
    const char* name;
  } kinds[] = {{ChannelKind::TractorState, encodeLcm(tractor_coop_lcm::tractor_state_t{}), "state"},
               {ChannelKind::CoopCommand, encodeLcm(tractor_coop_lcm::coop_command_t{}), "command"},
               {ChannelKind::Heartbeat, encodeLcm(tractor_coop_lcm::heartbeat_t{}), "heartbeat"}};
  for (const auto& k : kinds) {
    for (const char* sender : {"rt1", "rt2"}) {
      const std::string channel = channelName("TRACTOR_COOP", sender, k.kind);
      const auto env = sealEnvelope(key, channel, sender, 42, 1, payloadTypeOf(k.kind), k.payload);
      write(dir, std::string(sender) + "_" + k.name, encodeUdpmShort(1, channel, env.data(), env.size()));
    }
  }
  const std::string ch = channelName("TRACTOR_COOP", "rt2", ChannelKind::TractorState);
  std::vector<std::uint8_t> crash;
  put32(crash, kUdpmMagicFragment);
  put32(crash, 1);
  put32(crash, 1024);
  put32(crash, 0xFFFFFFF0u);
  put32(crash, 1);  // fragment 0 of 1
  crash.insert(crash.end(), ch.begin(), ch.end());
  crash.push_back(0);
  crash.insert(crash.end(), 32, 'A');
  write(dir, "crash_lc03", crash);
  std::vector<std::uint8_t> frag;
  put32(frag, kUdpmMagicFragment);
  put32(frag, 2);
  put32(frag, 300);
  put32(frag, 100);
  put32(frag, 0x00010002);  // fragment 1 of 2
  frag.insert(frag.end(), 50, 'f');
  write(dir, "fragment", frag);
  return 0;
}
