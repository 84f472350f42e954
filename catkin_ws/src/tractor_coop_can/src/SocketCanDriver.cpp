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

namespace {
std::string errnoText(int err) { return std::string(std::strerror(err)) + " (errno " + std::to_string(err) + ")"; }
}  // namespace

SocketCanDriver::SocketCanDriver(std::string interface_name)
    : interface_(std::move(interface_name)), filters_(acceptAllFilters()) {
  // A name longer than IFNAMSIZ - 1 cannot exist, but that is reported by open() like any missing
  // interface (after the more basic check that the kernel has SocketCAN at all).
  if (interface_.empty()) failInput("SocketCAN interface", "''", "must not be empty");
  for (char c : interface_) {
    if (c == '/' || c == ':' || c <= ' ' || c > '~') {
      failInput("SocketCAN interface", "'" + interface_ + "'", "not a valid network interface name");
    }
  }
}

SocketCanDriver::~SocketCanDriver() { shutdown(); }

void SocketCanDriver::open() {
  if (state_ == DriverState::kOpen) return;
  shutdown();
  const std::string where = "SocketCAN interface '" + interface_ + "': ";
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
  if (interface_.size() >= IFNAMSIZ) {
    shutdown();
    state_ = DriverState::kError;
    throw CanDriverError(where + "no such interface (network interface names have at most " +
                         std::to_string(IFNAMSIZ - 1) + " characters)");
  }
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, interface_.c_str(), IFNAMSIZ - 1);
  if (::ioctl(fd_, SIOCGIFINDEX, &ifr) < 0) {
    const int err = errno;
    shutdown();
    state_ = DriverState::kError;
    throw CanDriverError(where + "no such interface (ioctl SIOCGIFINDEX: " + errnoText(err) +
                         "); create it, e.g. 'ip link add dev " + interface_ + " type vcan'");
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
    throw CanDriverError("SocketCAN interface '" + interface_ + "': setsockopt(CAN_RAW_FILTER) failed: " + errnoText(errno));
  }
}

void SocketCanDriver::setFilters(const std::vector<can_filter>& filters) {
  filters_ = filters;
  applyFilters();
}

void SocketCanDriver::send(const can_frame& frame) {
  requireSendable("frame for SocketCAN interface '" + interface_ + "'", frame);
  if (state_ != DriverState::kOpen) {
    throw CanDriverError("SocketCAN interface '" + interface_ + "': send while " + driverStateName(state_));
  }
  // The kernel queue is short (txqueuelen); wait briefly for room rather than failing at once.
  pollfd pfd{fd_, POLLOUT, 0};
  if (::poll(&pfd, 1, 100) <= 0) {
    throw CanDriverError("SocketCAN interface '" + interface_ + "': transmit queue full for 100 ms");
  }
  const ssize_t n = ::write(fd_, &frame, sizeof(frame));
  if (n != static_cast<ssize_t>(sizeof(frame))) {
    const int err = errno;
    if (err == ENETDOWN) state_ = DriverState::kError;
    throw CanDriverError("SocketCAN interface '" + interface_ + "': write failed: " + errnoText(err));
  }
}

bool SocketCanDriver::receive(can_frame& frame, std::chrono::milliseconds timeout) {
  if (state_ != DriverState::kOpen) {
    throw CanDriverError("SocketCAN interface '" + interface_ + "': receive while " + driverStateName(state_));
  }
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    pollfd pfd{fd_, POLLIN, 0};
    const int ready = ::poll(&pfd, 1, left.count() > 0 ? static_cast<int>(left.count()) : 0);
    if (ready < 0 && errno == EINTR) continue;
    if (ready < 0) throw CanDriverError("SocketCAN interface '" + interface_ + "': poll failed: " + errnoText(errno));
    if (ready == 0) return false;
    can_frame f{};
    const ssize_t n = ::read(fd_, &f, sizeof(f));
    if (n != static_cast<ssize_t>(sizeof(f))) {
      state_ = DriverState::kError;
      throw CanDriverError("SocketCAN interface '" + interface_ + "': read failed: " + errnoText(errno));
    }
    if (f.can_id & CAN_ERR_FLAG) {
      if (f.can_id & CAN_ERR_BUSOFF) state_ = DriverState::kError;
      if (f.can_id & CAN_ERR_RESTARTED) state_ = DriverState::kOpen;
      if (state_ != DriverState::kOpen) {
        throw CanDriverError("SocketCAN interface '" + interface_ + "': bus-off");
      }
      continue;  // error frames are not handed to the application
    }
    frame = f;
    return true;
  }
}

void SocketCanDriver::shutdown() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  state_ = DriverState::kClosed;
}

}  // namespace can
}  // namespace tractor_coop
