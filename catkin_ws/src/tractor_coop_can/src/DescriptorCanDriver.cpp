#include "tractor_coop_can/DescriptorCanDriver.hpp"

#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

#include "tractor_coop_can/CanFrame.hpp"

namespace tractor_coop {
namespace can {

std::string errnoText(int err) { return std::string(std::strerror(err)) + " (errno " + std::to_string(err) + ")"; }

DescriptorCanDriver::DescriptorCanDriver(std::string name) : name_(std::move(name)), filters_(acceptAllFilters()) {}

int DescriptorCanDriver::waitReadable(std::chrono::steady_clock::time_point deadline) const {
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    pollfd pfd{fd_, POLLIN, 0};
    const int ready = ::poll(&pfd, 1, left.count() > 0 ? static_cast<int>(left.count()) : 0);
    if (ready < 0 && errno == EINTR) continue;
    return ready;
  }
}

void DescriptorCanDriver::closeDescriptor() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  state_ = DriverState::kClosed;
}

}  // namespace can
}  // namespace tractor_coop
