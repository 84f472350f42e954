#pragma once

#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "tractor_coop_link/LinkTransport.hpp"

namespace tractor_coop {

class LoopbackTransport;

/// An in-memory stand-in for the LCM multicast group: every packet published by any attached
/// transport is queued for every attached transport subscribed to its channel (the sender too,
/// as with multicast loopback). Keeps a history so tests can capture and replay packets.
class LoopbackBus : public std::enable_shared_from_this<LoopbackBus> {
 public:
  struct Packet {
    std::string channel;
    std::vector<std::uint8_t> bytes;
  };

  /// Puts raw bytes on the bus as if some host had sent them (rogue packets in tests).
  void inject(const std::string& channel, const std::vector<std::uint8_t>& bytes);
  /// Everything published or injected so far, in order.
  std::vector<Packet> history() const;

 private:
  friend class LoopbackTransport;
  void attach(LoopbackTransport* t);
  void detach(LoopbackTransport* t);

  mutable std::mutex mutex_;
  std::vector<LoopbackTransport*> members_;
  std::vector<Packet> history_;
};

/// LinkTransport over a LoopbackBus. handle() delivers the queued packets in order.
class LoopbackTransport : public LinkTransport {
 public:
  explicit LoopbackTransport(std::shared_ptr<LoopbackBus> bus);
  ~LoopbackTransport() override;
  LoopbackTransport(const LoopbackTransport&) = delete;
  LoopbackTransport& operator=(const LoopbackTransport&) = delete;

  void publish(const std::string& channel, const std::vector<std::uint8_t>& bytes) override;
  void subscribe(const std::string& channel, Handler handler) override;
  int handle(double timeout_s) override;

  /// false: packets arriving for this transport are lost (a radio that cannot hear), e.g. to
  /// test a link that works one way only.
  void setReceiving(bool receiving);

 private:
  friend class LoopbackBus;
  void enqueue(const LoopbackBus::Packet& p);  // called by the bus, under the bus lock

  std::shared_ptr<LoopbackBus> bus_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::multimap<std::string, Handler> handlers_;
  std::deque<LoopbackBus::Packet> queue_;
  bool receiving_ = true;
};

}  // namespace tractor_coop
