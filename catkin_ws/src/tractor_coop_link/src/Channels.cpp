#include "tractor_coop_link/Channels.hpp"

#include <tractor_coop_lcm/auth_envelope_t.hpp>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {

std::string channelName(const std::string& prefix, const std::string& sender, ChannelKind kind) {
  switch (kind) {
    case ChannelKind::TractorState:
      return prefix + "/" + sender + "/STATE";
    case ChannelKind::CoopCommand:
      return prefix + "/" + sender + "/COMMAND";
    case ChannelKind::Heartbeat:
      return prefix + "/" + sender + "/HEARTBEAT";
  }
  return prefix + "/" + sender + "/UNKNOWN";
}

int payloadTypeOf(ChannelKind kind) {
  using E = tractor_coop_lcm::auth_envelope_t;
  switch (kind) {
    case ChannelKind::TractorState:
      return E::PAYLOAD_TRACTOR_STATE;
    case ChannelKind::CoopCommand:
      return E::PAYLOAD_COOP_COMMAND;
    case ChannelKind::Heartbeat:
      return E::PAYLOAD_HEARTBEAT;
  }
  return 0;
}

void requireValidSenderId(const std::string& name, const std::string& id) {
  if (id.empty() || id.size() > 32) failInput(name, "\"" + id + "\"", "must be 1..32 characters");
  for (const char c : id) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
    if (!ok) failInput(name, "\"" + id + "\"", "may only hold letters, digits, '_' and '-'");
  }
}

}  // namespace tractor_coop
