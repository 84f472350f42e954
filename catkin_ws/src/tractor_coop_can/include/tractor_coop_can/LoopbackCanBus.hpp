#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "tractor_coop_can/DescriptorCanDriver.hpp"

namespace tractor_coop {
namespace can {

/// Where loopback buses live and how sends behave.
struct LoopbackOptions {
  /// Parent directory of all buses; each bus is a subdirectory holding one socket per member.
  std::string directory = "/tmp/tractor_coop_can";
  /// How long a send may wait for one member whose receive queue is full before that member
  /// misses the frame (counted in framesDropped()); a stuck member cannot stall the bus longer,
  /// and is not waited for again until it takes a frame. 0 = never wait.
  int send_timeout_ms = 50;
  /// false: a send-only member (a tool that only injects frames) that has no socket in the bus
  /// directory, so nobody sends to it and receive() is an error.
  bool listen = true;
};

/// One member of a simulated CAN bus shared by processes on one host. Every member receives every
/// frame sent by any other member (not its own, like SocketCAN without CAN_RAW_RECV_OWN_MSGS),
/// each datagram being the 16 bytes of a struct can_frame. Mechanism (docs/can.md): the bus is
/// the directory <directory>/<bus name>/; each member binds an AF_UNIX datagram socket file in
/// it, so the directory listing is the member list; a send writes the frame to every other
/// socket file there and removes files nobody is bound to any more (crashed members). No root,
/// no network configuration, any number of buses at once (one directory each).
class LoopbackCanDriver : public DescriptorCanDriver {
 public:
  /// `bus_name`: 1..64 characters of [A-Za-z0-9_.-], not starting with '.'; else InvalidInput.
  explicit LoopbackCanDriver(std::string bus_name, LoopbackOptions options = {});
  ~LoopbackCanDriver() override;

  void open() override;
  void send(const can_frame& frame) override;
  bool receive(can_frame& frame, std::chrono::milliseconds timeout) override;
  void setFilters(const std::vector<can_filter>& filters) override;
  void shutdown() override;

  /// The bus directory (<directory>/<bus name>).
  std::string busDirectory() const;
  /// Frames another member missed because its queue stayed full (summed over members).
  std::uint64_t framesDropped() const { return dropped_; }
  /// Received datagrams that were not a 16-byte can_frame (ignored).
  std::uint64_t malformedDatagrams() const { return malformed_; }

 private:
  LoopbackOptions options_;
  std::string own_name_;  ///< socket file name in the bus directory ("" when not listening)
  std::string own_path_;
  std::set<std::string> congested_;  ///< members whose queue was full at the last send
  std::uint64_t dropped_ = 0;
  std::uint64_t malformed_ = 0;
};

}  // namespace can
}  // namespace tractor_coop
