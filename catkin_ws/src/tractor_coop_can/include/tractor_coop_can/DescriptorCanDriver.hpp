#pragma once

#include <atomic>
#include <chrono>
#include <string>
#include <vector>

#include "tractor_coop_can/CanDriver.hpp"

namespace tractor_coop {
namespace can {

/// strerror(err) with the number: "No such device (errno 19)", for CanDriverError messages.
std::string errnoText(int err);

/// What the two socket drivers (SocketCanDriver, LoopbackCanDriver) share: the interface or bus
/// name, one socket descriptor, the life-cycle state (readable from any thread), the receive
/// filters (accept all until setFilters) and the poll wait of receive().
class DescriptorCanDriver : public CanDriver {
 public:
  DescriptorCanDriver(const DescriptorCanDriver&) = delete;
  DescriptorCanDriver& operator=(const DescriptorCanDriver&) = delete;

  DriverState state() const override { return state_; }
  std::string name() const override { return name_; }

 protected:
  /// `name`: the interface or bus name (the derived constructor validates it). Closed, accept all.
  explicit DescriptorCanDriver(std::string name);

  /// Waits until the descriptor is readable or `deadline` has passed, retrying on EINTR:
  /// > 0 readable, 0 timed out, < 0 poll failed (errno says why).
  int waitReadable(std::chrono::steady_clock::time_point deadline) const;
  /// Closes the descriptor (if open) and sets the state to closed.
  void closeDescriptor();

  std::string name_;
  int fd_ = -1;
  std::atomic<DriverState> state_{DriverState::kClosed};
  std::vector<can_filter> filters_;
};

}  // namespace can
}  // namespace tractor_coop
