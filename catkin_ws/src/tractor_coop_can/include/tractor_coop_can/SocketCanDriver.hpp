#pragma once

#include <string>
#include <vector>

#include "tractor_coop_can/DescriptorCanDriver.hpp"

namespace tractor_coop {
namespace can {

/// Driver for a Linux SocketCAN interface (can0, vcan0): a raw PF_CAN socket bound to the
/// interface, kernel receive filters, error frames for bus-off detection. On a kernel without
/// AF_CAN open() throws CanDriverError naming the interface and saying so.
class SocketCanDriver : public DescriptorCanDriver {
 public:
  /// `interface_name`: not empty, no '/', ':' or whitespace (else InvalidInput naming it). A name
  /// longer than 15 characters cannot exist; open() reports it as a missing interface.
  explicit SocketCanDriver(std::string interface_name);
  ~SocketCanDriver() override;

  void open() override;
  void send(const can_frame& frame) override;
  bool receive(can_frame& frame, std::chrono::milliseconds timeout) override;
  void setFilters(const std::vector<can_filter>& filters) override;
  void shutdown() override;

 private:
  void applyFilters();
};

}  // namespace can
}  // namespace tractor_coop
