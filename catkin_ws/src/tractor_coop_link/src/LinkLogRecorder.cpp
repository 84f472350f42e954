#include "tractor_coop_link/LinkLogRecorder.hpp"

#include <chrono>
#include <cstdio>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_link/Channels.hpp"

namespace tractor_coop {

std::vector<std::string> LinkLogRecorder::linkChannels(const std::string& prefix,
                                                       const std::vector<std::string>& ids) {
  std::vector<std::string> out;
  for (const std::string& id : ids) {
    requireValidSenderId("recorder id", id);
    for (ChannelKind k : {ChannelKind::TractorState, ChannelKind::CoopCommand, ChannelKind::Heartbeat}) {
      out.push_back(channelName(prefix, id, k));
    }
  }
  return out;
}

LinkLogRecorder::LinkLogRecorder(const std::string& url, const std::string& file,
                                 const std::vector<std::string>& channels,
                                 std::size_t max_payload_bytes)
    : transport_(url, max_payload_bytes), file_(file) {
  log_ = std::make_unique<lcm::LogFile>(file, "w");
  if (!log_->good()) failInput("LCM log file", file, "cannot be created");
  for (const std::string& channel : channels) {
    transport_.subscribe(channel, [this](const std::string& ch, const std::uint8_t* data, std::size_t size) {
      lcm::LogEvent ev{};
      ev.timestamp = std::chrono::duration_cast<std::chrono::microseconds>(
                         std::chrono::system_clock::now().time_since_epoch())
                         .count();
      ev.channel = ch;
      ev.datalen = static_cast<int32_t>(size);
      ev.data = const_cast<std::uint8_t*>(data);  // lcm::LogEvent's field is non-const; only read
      if (log_->writeEvent(&ev) != 0) throw std::runtime_error("writing the LCM log " + file_ + " failed");
      ++events_;
    });
  }
}

int LinkLogRecorder::poll(double timeout_s) { return transport_.handle(timeout_s); }

void LinkLogRecorder::flush() { std::fflush(log_->getFilePtr()); }

}  // namespace tractor_coop
