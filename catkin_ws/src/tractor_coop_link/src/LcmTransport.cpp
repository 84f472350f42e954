#include "tractor_coop_link/LcmTransport.hpp"

#include <cmath>
#include <stdexcept>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {

std::string escapeLcmChannel(const std::string& channel) {
  static const std::string kMeta = "\\^$.|?*+()[]{}";
  std::string out;
  for (const char c : channel) {
    if (kMeta.find(c) != std::string::npos) out += '\\';
    out += c;
  }
  return out;
}

LcmTransport::LcmTransport(const std::string& url) : url_(url), lcm_(url) {
  if (!lcm_.good()) {
    failInput("lcm_url", url,
              "LCM cannot open it (check the URL, and that a multicast route exists, e.g. "
              "'ip route add 224.0.0.0/4 dev lo' on a single host)");
  }
}

LcmTransport::~LcmTransport() = default;

void LcmTransport::publish(const std::string& channel, const std::vector<std::uint8_t>& bytes) {
  if (lcm_.publish(channel, bytes.data(), static_cast<unsigned int>(bytes.size())) != 0) {
    throw std::runtime_error("LCM publish on " + channel + " via " + url_ + " failed");
  }
}

void LcmTransport::Subscriber::onMessage(const lcm::ReceiveBuffer* rbuf,
                                         const std::string& channel) {
  handler(channel, static_cast<const std::uint8_t*>(rbuf->data), rbuf->data_size);
}

void LcmTransport::subscribe(const std::string& channel, Handler handler) {
  subscribers_.push_back(Subscriber{std::move(handler)});
  lcm::Subscription* sub =
      lcm_.subscribe(escapeLcmChannel(channel), &Subscriber::onMessage, &subscribers_.back());
  if (sub == nullptr) throw std::runtime_error("LCM subscribe to " + channel + " failed");
  // Bounded receive queue per subscription: a flood cannot grow memory without limit.
  sub->setQueueCapacity(1000);
}

int LcmTransport::handle(double timeout_s) {
  const int timeout_ms = timeout_s <= 0.0 ? 0 : static_cast<int>(std::ceil(timeout_s * 1000.0));
  int delivered = 0;
  int rc = lcm_.handleTimeout(timeout_ms);
  // Drain what is already waiting, without blocking again; bounded so a flood cannot starve
  // the caller's other duties (heartbeat, watchdog).
  while (rc > 0) {
    ++delivered;
    if (delivered >= 1000) break;
    rc = lcm_.handleTimeout(0);
  }
  if (rc < 0) throw std::runtime_error("LCM handle on " + url_ + " failed");
  return delivered;
}

}  // namespace tractor_coop
