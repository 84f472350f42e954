#include "tractor_coop_link/LoopbackTransport.hpp"

#include <algorithm>
#include <chrono>

namespace tractor_coop {

void LoopbackBus::inject(const std::string& channel, const std::vector<std::uint8_t>& bytes) {
  std::lock_guard<std::mutex> lock(mutex_);
  Packet p{channel, bytes};
  history_.push_back(p);
  for (LoopbackTransport* t : members_) t->enqueue(p);
}

std::vector<LoopbackBus::Packet> LoopbackBus::history() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return history_;
}

void LoopbackBus::attach(LoopbackTransport* t) {
  std::lock_guard<std::mutex> lock(mutex_);
  members_.push_back(t);
}

void LoopbackBus::detach(LoopbackTransport* t) {
  std::lock_guard<std::mutex> lock(mutex_);
  members_.erase(std::remove(members_.begin(), members_.end(), t), members_.end());
}

LoopbackTransport::LoopbackTransport(std::shared_ptr<LoopbackBus> bus) : bus_(std::move(bus)) {
  bus_->attach(this);
}

LoopbackTransport::~LoopbackTransport() { bus_->detach(this); }

void LoopbackTransport::publish(const std::string& channel,
                                const std::vector<std::uint8_t>& bytes) {
  bus_->inject(channel, bytes);
}

void LoopbackTransport::subscribe(const std::string& channel, Handler handler) {
  std::lock_guard<std::mutex> lock(mutex_);
  handlers_.emplace(channel, std::move(handler));
}

void LoopbackTransport::enqueue(const LoopbackBus::Packet& p) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!receiving_ || handlers_.count(p.channel) == 0) return;  // the "network" drops it
    queue_.push_back(p);
  }
  cv_.notify_one();
}

void LoopbackTransport::setReceiving(bool receiving) {
  std::lock_guard<std::mutex> lock(mutex_);
  receiving_ = receiving;
}

int LoopbackTransport::handle(double timeout_s) {
  std::deque<LoopbackBus::Packet> batch;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    if (queue_.empty() && timeout_s > 0.0) {
      cv_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return !queue_.empty(); });
    }
    batch.swap(queue_);
  }
  int delivered = 0;
  for (const auto& p : batch) {
    std::vector<Handler> hs;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto range = handlers_.equal_range(p.channel);
      for (auto it = range.first; it != range.second; ++it) hs.push_back(it->second);
    }
    // Handlers run without the lock: they may publish, which queues into this transport.
    for (auto& h : hs) h(p.channel, p.bytes.data(), p.bytes.size());
    ++delivered;
  }
  return delivered;
}

}  // namespace tractor_coop
