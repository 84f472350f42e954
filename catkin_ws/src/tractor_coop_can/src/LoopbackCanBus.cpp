#include "tractor_coop_can/LoopbackCanBus.hpp"

#include <dirent.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/time.h>
#include <sys/un.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>

#include "tractor_coop_can/CanFrame.hpp"
#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {
namespace can {

namespace {

std::atomic<unsigned> g_member_counter{0};

bool validBusName(const std::string& name) {
  if (name.empty() || name.size() > 64 || name[0] == '.') return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

// mkdir -p for the bus directory; existing directories are fine.
void makeDirectories(const std::string& path, const std::string& bus) {
  std::string partial;
  std::size_t pos = 0;
  while (pos != std::string::npos) {
    pos = path.find('/', pos + 1);
    partial = path.substr(0, pos);
    if (partial.empty()) continue;
    if (::mkdir(partial.c_str(), 0777) < 0 && errno != EEXIST) {
      throw CanDriverError("loopback CAN bus '" + bus + "': cannot create directory '" + partial + "': " + errnoText(errno));
    }
  }
}

bool fillAddress(sockaddr_un& addr, const std::string& path) {
  if (path.size() >= sizeof(addr.sun_path)) return false;
  std::memset(&addr, 0, sizeof(addr));
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  return true;
}

}  // namespace

LoopbackCanDriver::LoopbackCanDriver(std::string bus_name, LoopbackOptions options)
    : DescriptorCanDriver(std::move(bus_name)), options_(std::move(options)) {
  if (!validBusName(name_)) {
    failInput("loopback CAN bus name", "'" + name_ + "'", "must be 1..64 characters of [A-Za-z0-9_.-], not starting with '.'");
  }
  if (options_.directory.empty() || options_.directory[0] != '/') {
    failInput("loopback CAN bus directory", "'" + options_.directory + "'", "must be an absolute path");
  }
  if (options_.send_timeout_ms < 0 || options_.send_timeout_ms > 10000) {
    failInput("loopback CAN send_timeout_ms", std::to_string(options_.send_timeout_ms), "must be 0..10000");
  }
}

LoopbackCanDriver::~LoopbackCanDriver() { shutdown(); }

std::string LoopbackCanDriver::busDirectory() const { return options_.directory + "/" + name_; }

void LoopbackCanDriver::open() {
  if (state_ == DriverState::kOpen) return;
  shutdown();
  const std::string dir = busDirectory();
  makeDirectories(dir, name_);
  fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    state_ = DriverState::kError;
    throw CanDriverError("loopback CAN bus '" + name_ + "': socket(AF_UNIX, SOCK_DGRAM) failed: " + errnoText(errno));
  }
  timeval tv{};
  tv.tv_sec = options_.send_timeout_ms / 1000;
  tv.tv_usec = (options_.send_timeout_ms % 1000) * 1000;
  ::setsockopt(fd_, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof(tv));
  if (options_.listen) {
    own_name_ = "m" + std::to_string(::getpid()) + "_" + std::to_string(g_member_counter++) + ".sock";
    own_path_ = dir + "/" + own_name_;
    sockaddr_un addr{};
    if (!fillAddress(addr, own_path_)) {
      shutdown();
      state_ = DriverState::kError;
      throw CanDriverError("loopback CAN bus '" + name_ + "': socket path '" + own_path_ + "' longer than " +
                           std::to_string(sizeof(addr.sun_path) - 1) + " bytes; choose a shorter directory");
    }
    ::unlink(own_path_.c_str());  // a file left by an earlier process with the same pid
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) < 0) {
      const int err = errno;
      own_path_.clear();
      shutdown();
      state_ = DriverState::kError;
      throw CanDriverError("loopback CAN bus '" + name_ + "': cannot join in '" + dir + "': bind: " + errnoText(err));
    }
  }
  state_ = DriverState::kOpen;
}

void LoopbackCanDriver::send(const can_frame& frame) {
  requireSendable("frame for loopback CAN bus '" + name_ + "'", frame);
  if (state_ != DriverState::kOpen) {
    throw CanDriverError("loopback CAN bus '" + name_ + "': send while " + driverStateName(state_));
  }
  can_frame wire{};  // zero padding so every member sees identical bytes
  wire.can_id = frame.can_id;
  wire.can_dlc = frame.can_dlc;
  std::memcpy(wire.data, frame.data, frame.can_dlc);

  const std::string dir = busDirectory();
  DIR* d = ::opendir(dir.c_str());
  if (!d) {
    state_ = DriverState::kError;
    throw CanDriverError("loopback CAN bus '" + name_ + "': cannot list members in '" + dir + "': " + errnoText(errno));
  }
  while (dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name.size() < 6 || name.compare(name.size() - 5, 5, ".sock") != 0 || name == own_name_) continue;
    const std::string path = dir + "/" + name;
    sockaddr_un addr{};
    if (!fillAddress(addr, path)) continue;
    // A member whose queue stayed full once is not waited for again until it takes a frame.
    // A zero timeout never waits (SO_SNDTIMEO 0 would mean wait forever).
    const bool congested = congested_.count(name) != 0;
    const bool no_wait = congested || options_.send_timeout_ms == 0;
    const ssize_t n = ::sendto(fd_, &wire, sizeof(wire), no_wait ? MSG_DONTWAIT : 0,
                               reinterpret_cast<sockaddr*>(&addr), sizeof(addr));
    if (n == static_cast<ssize_t>(sizeof(wire))) {
      if (congested) congested_.erase(name);
      continue;
    }
    const int err = errno;
    if (err == ECONNREFUSED) {
      ::unlink(path.c_str());  // nobody bound: a member that died without leaving
      congested_.erase(name);
    } else if (err == EAGAIN || err == EWOULDBLOCK) {
      ++dropped_;
      congested_.insert(name);
    } else if (err != ENOENT) {
      ++dropped_;  // e.g. EACCES: another user's member; the frame is lost for it only
    }
  }
  ::closedir(d);
}

bool LoopbackCanDriver::receive(can_frame& frame, std::chrono::milliseconds timeout) {
  if (state_ != DriverState::kOpen) {
    throw CanDriverError("loopback CAN bus '" + name_ + "': receive while " + driverStateName(state_));
  }
  if (!options_.listen) {
    throw CanDriverError("loopback CAN bus '" + name_ + "': receive on a send-only member (listen = false)");
  }
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const int ready = waitReadable(deadline);
    if (ready < 0) {
      state_ = DriverState::kError;
      throw CanDriverError("loopback CAN bus '" + name_ + "': poll failed: " + errnoText(errno));
    }
    if (ready == 0) return false;
    can_frame f{};
    const ssize_t n = ::recv(fd_, &f, sizeof(f), MSG_DONTWAIT | MSG_TRUNC);
    if (n < 0) {
      if (errno == EAGAIN || errno == EINTR) continue;
      state_ = DriverState::kError;
      throw CanDriverError("loopback CAN bus '" + name_ + "': recv failed: " + errnoText(errno));
    }
    if (n != static_cast<ssize_t>(sizeof(f)) || !frameSendProblem(f).empty()) {
      ++malformed_;
      continue;
    }
    if (!passesFilters(f, filters_)) continue;
    frame = f;
    return true;
  }
}

void LoopbackCanDriver::setFilters(const std::vector<can_filter>& filters) { filters_ = filters; }

void LoopbackCanDriver::shutdown() {
  closeDescriptor();
  if (!own_path_.empty()) ::unlink(own_path_.c_str());
  own_path_.clear();
  own_name_.clear();
  congested_.clear();
}

}  // namespace can
}  // namespace tractor_coop
