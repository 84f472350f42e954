#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "tractor_coop_can/CanDriver.hpp"

namespace tractor_coop {
namespace can {

/// Driver for a Linux SocketCAN interface (can0, vcan0): a raw PF_CAN socket bound to the
/// interface, kernel receive filters, error frames for bus-off detection. On a kernel without
/// AF_CAN open() throws CanDriverError naming the interface and saying so.
class SocketCanDriver : public CanDriver {
 public:
  /// `interface_name`: not empty, no '/', ':' or whitespace (else InvalidInput naming it). A name
  /// longer than 15 characters cannot exist; open() reports it as a missing interface.
  explicit SocketCanDriver(std::string interface_name);
  ~SocketCanDriver() override;
  SocketCanDriver(const SocketCanDriver&) = delete;
  SocketCanDriver& operator=(const SocketCanDriver&) = delete;

  void open() override;
  void send(const can_frame& frame) override;
  bool receive(can_frame& frame, std::chrono::milliseconds timeout) override;
  void setFilters(const std::vector<can_filter>& filters) override;
  DriverState state() const override { return state_; }
  void shutdown() override;
  std::string name() const override { return interface_; }

 private:
  void applyFilters();
  std::string interface_;
  int fd_ = -1;
  std::atomic<DriverState> state_{DriverState::kClosed};  // read from any thread
  std::vector<can_filter> filters_;
};

}  // namespace can
}  // namespace tractor_coop
