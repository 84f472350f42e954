#pragma once

#include <lcm/lcm-cpp.hpp>

#include <list>
#include <memory>
#include <mutex>
#include <string>

#include "tractor_coop_link/LinkTransport.hpp"

namespace tractor_coop {

/// LinkTransport over LCM (UDP multicast), e.g. "udpm://239.255.76.67:7667?ttl=0" on one host or
/// "?ttl=1" between the two tractor computers. publish() may be called from any thread while one
/// thread runs handle().
class LcmTransport : public LinkTransport {
 public:
  /// Throws InvalidInput naming `url` if LCM cannot open it.
  explicit LcmTransport(const std::string& url);
  ~LcmTransport() override;

  void publish(const std::string& channel, const std::vector<std::uint8_t>& bytes) override;
  /// Subscribes to exactly `channel` (LCM channels are regexes: this one is escaped).
  void subscribe(const std::string& channel, Handler handler) override;
  int handle(double timeout_s) override;

  /// The LCM file descriptor, for a select()-based loop.
  int fileno() { return lcm_.getFileno(); }
  const std::string& url() const { return url_; }

 private:
  struct Subscriber {
    Handler handler;
    void onMessage(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  };

  std::string url_;
  lcm::LCM lcm_;
  std::list<Subscriber> subscribers_;  // stable addresses: LCM keeps pointers to them
};

/// Escapes regex metacharacters so an LCM subscription matches `channel` literally.
std::string escapeLcmChannel(const std::string& channel);

}  // namespace tractor_coop
