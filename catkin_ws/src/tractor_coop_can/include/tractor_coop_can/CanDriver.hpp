#pragma once

#include <linux/can.h>

#include <chrono>
#include <stdexcept>
#include <string>
#include <vector>

namespace tractor_coop {
namespace can {

/// A failure of the CAN link itself (no such interface, no AF_CAN in the kernel, socket error).
/// The message names the interface or bus and the system error.
class CanDriverError : public std::runtime_error {
 public:
  explicit CanDriverError(const std::string& what) : std::runtime_error(what) {}
};

/// Life cycle of a driver: closed until open() succeeds, open while usable, error after a
/// failure it cannot recover from (bus-off, socket error), closed again after shutdown().
enum class DriverState { kClosed, kOpen, kError };

/// Short name of a state ("open").
const char* driverStateName(DriverState state);

/// A CAN interface seen by the application, after ros_canopen's socketcan_interface: the bridge
/// and node code take a CanDriver, so tests and simulation pass a loopback bus instead of
/// hardware. Classic CAN frames (struct can_frame, CAN_EFF_FLAG for 29-bit ids).
/// Threads: one thread may send while another receives (e.g. a FrameListener); open, setFilters
/// and shutdown must not run concurrently with send or receive.
class CanDriver {
 public:
  virtual ~CanDriver() = default;

  /// Opens the interface; throws CanDriverError naming it when that is impossible.
  virtual void open() = 0;

  /// Sends one frame. Throws InvalidInput for a frame that is not sendable (id wider than its
  /// format, DLC > 8, error frame: see frameSendProblem) and CanDriverError if not open or the
  /// send fails.
  virtual void send(const can_frame& frame) = 0;

  /// Waits up to `timeout` for the next frame that passes the filters; false on timeout.
  /// Throws CanDriverError if not open.
  virtual bool receive(can_frame& frame, std::chrono::milliseconds timeout) = 0;

  /// Replaces the receive filter set (SocketCAN semantics, see passesFilters). Default: accept all.
  virtual void setFilters(const std::vector<can_filter>& filters) = 0;

  /// Closed, open or error (see DriverState); safe to call from any thread.
  virtual DriverState state() const = 0;

  /// Closes the interface; idempotent.
  virtual void shutdown() = 0;

  /// The interface or bus name, for messages and logs ("can0", "rt1_can").
  virtual std::string name() const = 0;
};

}  // namespace can
}  // namespace tractor_coop
