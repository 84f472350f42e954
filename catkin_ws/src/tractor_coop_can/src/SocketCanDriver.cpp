#include "tractor_coop_can/SocketCanDriver.hpp"

#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "tractor_coop_can/CanFrame.hpp"
#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {
namespace can {

const char* driverStateName(DriverState state) {
  switch (state) {
    case DriverState::kClosed: return "closed";
    case DriverState::kOpen: return "open";
    case DriverState::kError: return "error";
  }
  return "unknown";
}

SocketCanDriver::SocketCanDriver(std::string interface_name)
    : DescriptorCanDriver(std::move(interface_name)) {
  // A name longer than IFNAMSIZ - 1 cannot exist, but that is reported by open() like any missing
  // interface (after the more basic check that the kernel has SocketCAN at all).
  if (name_.empty()) failInput("SocketCAN interface", "''", "must not be empty");
  for (char c : name_) {
    if (c == '/' || c == ':' || c <= ' ' || c > '~') {
      failInput("SocketCAN interface", "'" + name_ + "'", "not a valid network interface name");
    }
  }
}

SocketCanDriver::~SocketCanDriver() { shutdown(); }

void SocketCanDriver::open() {
  if (state_ == DriverState::kOpen) return;
  shutdown();
  const std::string where = "SocketCAN interface '" + name_ + "': ";
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) {
    const int err = errno;
    std::string hint;
    if (err == EAFNOSUPPORT) {
      hint = "; this kernel has no AF_CAN (SocketCAN) support: load the can and can_raw modules, or use the "
             "loopback bus (LoopbackCanDriver) for simulation";
    }
    state_ = DriverState::kError;
    throw CanDriverError(where + "socket(PF_CAN, SOCK_RAW, CAN_RAW) failed: " + errnoText(err) + hint);
  }
  if (name_.size() >= IFNAMSIZ) {
    shutdown();
    state_ = DriverState::kError;
    throw CanDriverError(where + "no such interface (network interface names have at most " +
                         std::to_string(IFNAMSIZ - 1) + " characters)");
  }
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, name_.c_str(), IFNAMSIZ - 1);
  if (::ioctl(fd_, SIOCGIFINDEX, &ifr) < 0) {
    const int err = errno;
    shutdown();
    state_ = DriverState::kError;
    throw CanDriverError(where + "no such interface (ioctl SIOCGIFINDEX: " + errnoText(err) +
                         "); create it, e.g. 'ip link add dev " + name_ + " type vcan'");
  }
  // Error frames let state() report bus-off and controller problems.
  can_err_mask_t err_mask = CAN_ERR_BUSOFF | CAN_ERR_CRTL | CAN_ERR_RESTARTED;
  ::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof(err_mask));
  applyFilters();
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) < 0) {
    const int err = errno;
    shutdown();
    state_ = DriverState::kError;
    throw CanDriverError(where + "bind failed: " + errnoText(err));
  }
  state_ = DriverState::kOpen;
}

void SocketCanDriver::applyFilters() {
  if (fd_ < 0) return;
  const socklen_t size = static_cast<socklen_t>(filters_.size() * sizeof(can_filter));
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, filters_.empty() ? nullptr : filters_.data(), size) < 0) {
    throw CanDriverError("SocketCAN interface '" + name_ + "': setsockopt(CAN_RAW_FILTER) failed: " + errnoText(errno));
  }
}

void SocketCanDriver::setFilters(const std::vector<can_filter>& filters) {
  filters_ = filters;
  applyFilters();
}

void SocketCanDriver::send(const can_frame& frame) {
  requireSendable("frame for SocketCAN interface '" + name_ + "'", frame);
  if (state_ != DriverState::kOpen) {
    throw CanDriverError("SocketCAN interface '" + name_ + "': send while " + driverStateName(state_));
  }
  // The kernel queue is short (txqueuelen); wait briefly for room rather than failing at once.
  pollfd pfd{fd_, POLLOUT, 0};
  if (::poll(&pfd, 1, 100) <= 0) {
    throw CanDriverError("SocketCAN interface '" + name_ + "': transmit queue full for 100 ms");
  }
  const ssize_t n = ::write(fd_, &frame, sizeof(frame));
  if (n != static_cast<ssize_t>(sizeof(frame))) {
    const int err = errno;
    if (err == ENETDOWN) state_ = DriverState::kError;
    throw CanDriverError("SocketCAN interface '" + name_ + "': write failed: " + errnoText(err));
  }
}

bool SocketCanDriver::receive(can_frame& frame, std::chrono::milliseconds timeout) {
  if (state_ != DriverState::kOpen) {
    throw CanDriverError("SocketCAN interface '" + name_ + "': receive while " + driverStateName(state_));
  }
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const int ready = waitReadable(deadline);
    if (ready < 0) throw CanDriverError("SocketCAN interface '" + name_ + "': poll failed: " + errnoText(errno));
    if (ready == 0) return false;
    can_frame f{};
    const ssize_t n = ::read(fd_, &f, sizeof(f));
    if (n != static_cast<ssize_t>(sizeof(f))) {
      state_ = DriverState::kError;
      throw CanDriverError("SocketCAN interface '" + name_ + "': read failed: " + errnoText(errno));
    }
    if (f.can_id & CAN_ERR_FLAG) {
      if (f.can_id & CAN_ERR_BUSOFF) state_ = DriverState::kError;
      if (f.can_id & CAN_ERR_RESTARTED) state_ = DriverState::kOpen;
      if (state_ != DriverState::kOpen) {
        throw CanDriverError("SocketCAN interface '" + name_ + "': bus-off");
      }
      continue;  // error frames are not handed to the application
    }
    frame = f;
    return true;
  }
}

void SocketCanDriver::shutdown() { closeDescriptor(); }

}  // namespace can
}  // namespace tractor_coop
