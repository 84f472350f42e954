#include "tractor_coop_link/LinkConfig.hpp"

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_link/UdpmTransport.hpp"

namespace tractor_coop {

LinkConfig readLinkConfig(const YamlReader& link) {
  link.rejectUnknownKeys({"self_id", "peer_id", "channel_prefix", "lcm_url", "key_file",
                          "heartbeat_period_s", "max_packet_bytes", "watchdog", "replay"});
  LinkConfig c;
  LinkOptions& o = c.options;
  o.self_id = link.getString("self_id", o.self_id);
  o.peer_id = link.getString("peer_id", o.peer_id);
  o.channel_prefix = link.getString("channel_prefix", o.channel_prefix);
  c.lcm_url = link.getString("lcm_url", c.lcm_url);
  c.key_file = link.getString("key_file");
  if (c.key_file.empty()) failInput(link.name("key_file"), "\"\"", "must name the pairing key file");
  o.heartbeat_period_s = link.getDouble("heartbeat_period_s", o.heartbeat_period_s);
  const int max_bytes = link.getInt("max_packet_bytes", static_cast<int>(o.max_packet_bytes));
  if (max_bytes < 0) failInput(link.name("max_packet_bytes"), std::to_string(max_bytes), "must be >= 0");
  o.max_packet_bytes = static_cast<std::size_t>(max_bytes);
  if (link.has("watchdog")) {
    const YamlReader w = link.child("watchdog");
    w.rejectUnknownKeys({"timeout_s", "resume_after_s"});
    o.watchdog.timeout_s = w.getDouble("timeout_s", o.watchdog.timeout_s);
    o.watchdog.resume_after_s = w.getDouble("resume_after_s", o.watchdog.resume_after_s);
  }
  if (link.has("replay")) {
    const YamlReader r = link.child("replay");
    r.rejectUnknownKeys({"window", "max_candidate_boots", "max_retired_boots"});
    o.replay.window = r.getInt("window", o.replay.window);
    o.replay.max_candidate_boots = r.getInt("max_candidate_boots", o.replay.max_candidate_boots);
    o.replay.max_retired_boots = r.getInt("max_retired_boots", o.replay.max_retired_boots);
  }
  // The deployed link pairs the two tractors of the paper: anything else is a typo (rt9) that
  // would make the link wait forever for a peer that never exists.
  for (const auto& [key, id] : {std::pair<const char*, std::string>{"self_id", o.self_id}, {"peer_id", o.peer_id}}) {
    if (id != "rt1" && id != "rt2") failInput(link.name(key), id, "must be rt1 or rt2");
  }
  o.validate();
  parseUdpmUrl(link.name("lcm_url"), c.lcm_url);  // the transport's own check, at load time
  return c;
}

}  // namespace tractor_coop
