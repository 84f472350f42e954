#include "tractor_coop_link/UdpmTransport.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <set>
#include <stdexcept>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {
namespace {

constexpr int kMaxDatagramsPerHandle = 1000;
constexpr int kDefaultRecvBufBytes = 2 << 20;  // 2 MiB, when the URL names no recv_buf_size

// Digits only, at most 9 of them (no sign, no overflow); -1 otherwise.
long parseSmallUnsigned(const std::string& s) {
  if (s.empty() || s.size() > 9) return -1;
  long v = 0;
  for (const char c : s) {
    if (c < '0' || c > '9') return -1;
    v = v * 10 + (c - '0');
  }
  return v;
}

std::string errnoText() { return std::strerror(errno); }

}  // namespace

UdpmAddress parseUdpmUrl(const std::string& name, const std::string& url) {
  const auto fail = [&](const std::string& why) { failInput(name, url, why); };
  const std::string scheme = "udpm://";
  if (url.rfind(scheme, 0) != 0) fail("must be udpm://GROUP:PORT?ttl=N (LCM's UDP multicast URL)");
  const std::string rest = url.substr(scheme.size());
  const std::size_t q = rest.find('?');
  const std::string hostport = rest.substr(0, q);
  const std::size_t colon = hostport.rfind(':');
  if (colon == std::string::npos) fail("must name the group and the port: udpm://GROUP:PORT?ttl=N");
  UdpmAddress a;
  a.group = hostport.substr(0, colon);
  in_addr addr{};
  if (::inet_pton(AF_INET, a.group.c_str(), &addr) != 1) fail("group \"" + a.group + "\" is not a dotted IPv4 address");
  if (!IN_MULTICAST(ntohl(addr.s_addr))) fail("group " + a.group + " is not IPv4 multicast (224.0.0.0/4)");
  const long port = parseSmallUnsigned(hostport.substr(colon + 1));
  if (port < 1 || port > 65535) fail("port must be 1..65535");
  a.port = static_cast<std::uint16_t>(port);
  std::set<std::string> seen;
  if (q != std::string::npos) {
    std::string opts = rest.substr(q + 1);
    std::size_t start = 0;
    while (start <= opts.size()) {
      const std::size_t amp = opts.find('&', start);
      const std::string kv = opts.substr(start, amp == std::string::npos ? std::string::npos : amp - start);
      const std::size_t eq = kv.find('=');
      if (eq == std::string::npos) fail("option \"" + kv + "\" must be key=value");
      const std::string key = kv.substr(0, eq);
      const long value = parseSmallUnsigned(kv.substr(eq + 1));
      if (!seen.insert(key).second) fail("option " + key + " is given twice");
      if (key == "ttl") {
        if (value < 0 || value > 255) fail("ttl must be 0..255");
        a.ttl = static_cast<int>(value);
      } else if (key == "recv_buf_size") {
        if (value < 0 || value > (64L << 20)) fail("recv_buf_size must be 0..67108864 bytes");
        a.recv_buf_size = static_cast<int>(value);
      } else {
        fail("unknown option \"" + key + "\" (known: ttl, recv_buf_size)");
      }
      if (amp == std::string::npos) break;
      start = amp + 1;
    }
  }
  return a;
}

UdpmTransport::UdpmTransport(const std::string& url, std::size_t max_payload_bytes)
    : address_(parseUdpmUrl("lcm_url", url)), url_(url), parser_(max_payload_bytes) {
  buffer_.resize(parser_.maxDatagramBytes() + 1);
  sockaddr_in group{};
  group.sin_family = AF_INET;
  group.sin_port = htons(address_.port);
  ::inet_pton(AF_INET, address_.group.c_str(), &group.sin_addr);

  const auto fail = [&](const std::string& step) {
    const std::string why = step + ": " + errnoText();
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    failInput("lcm_url", url_,
              why + " (check that a multicast route exists, e.g. 'ip route add 224.0.0.0/4 dev lo' "
                    "on a single host)");
  };
  // Same reachability test as LCM: a connect() fails at once when there is no route to the group.
  {
    const int probe = ::socket(AF_INET, SOCK_DGRAM, 0);
    if (probe < 0) fail("socket");
    const int rc = ::connect(probe, reinterpret_cast<const sockaddr*>(&group), sizeof(group));
    const int saved = errno;
    ::close(probe);
    errno = saved;
    if (rc != 0) fail("no route to the group");
  }
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) fail("socket");
  const int one = 1, zero = 0;
  // Several processes on one host share the group and port (both link ends, a recorder).
  if (::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one)) != 0) fail("SO_REUSEADDR");
  // A deep receive queue: under a datagram flood the kernel drops whatever arrives while the queue
  // is full, genuine heartbeats included. The kernel caps the request at net.core.rmem_max.
  const int rcvbuf = address_.recv_buf_size > 0 ? address_.recv_buf_size : kDefaultRecvBufBytes;
  if (::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof(rcvbuf)) != 0) fail("SO_RCVBUF");
  // Bound to the group address itself, and only the groups this socket joined: no unicast to the
  // port and no other group's traffic reaches the parser.
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&group), sizeof(group)) != 0) fail("bind");
  if (::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_ALL, &zero, sizeof(zero)) != 0) fail("IP_MULTICAST_ALL");
  ip_mreq mreq{};
  mreq.imr_multiaddr = group.sin_addr;
  mreq.imr_interface.s_addr = htonl(INADDR_ANY);
  if (::setsockopt(fd_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &mreq, sizeof(mreq)) != 0) fail("IP_ADD_MEMBERSHIP");
  const unsigned char ttl = static_cast<unsigned char>(address_.ttl);
  if (::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof(ttl)) != 0) fail("IP_MULTICAST_TTL");
  // The other end may run on this host (simulation, tests): multicast loops back.
  const unsigned char loop = 1;
  if (::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof(loop)) != 0) fail("IP_MULTICAST_LOOP");
  // LCM numbers datagrams from its own counter; start anywhere (receivers ignore it).
  next_seqno_ = 0;
}

UdpmTransport::~UdpmTransport() {
  if (fd_ >= 0) ::close(fd_);
}

void UdpmTransport::publish(const std::string& channel, const std::vector<std::uint8_t>& bytes) {
  if (bytes.size() > parser_.maxPayloadBytes()) {
    throw std::runtime_error("udpm publish on " + channel + ": " + std::to_string(bytes.size()) +
                             " bytes exceed the " + std::to_string(parser_.maxPayloadBytes()) +
                             "-byte cap");
  }
  {
    std::lock_guard<std::mutex> lock(parser_mutex_);
    if (parser_.findChannel(channel) < 0) parser_.addChannel(channel, false);
  }
  sockaddr_in group{};
  group.sin_family = AF_INET;
  group.sin_port = htons(address_.port);
  ::inet_pton(AF_INET, address_.group.c_str(), &group.sin_addr);
  std::lock_guard<std::mutex> lock(send_mutex_);
  const std::vector<std::uint8_t> datagram =
      encodeUdpmShort(next_seqno_, channel, bytes.data(), bytes.size());
  const ssize_t n = ::sendto(fd_, datagram.data(), datagram.size(), 0,
                             reinterpret_cast<const sockaddr*>(&group), sizeof(group));
  if (n != static_cast<ssize_t>(datagram.size())) {
    throw std::runtime_error("udpm publish on " + channel + " via " + url_ + " failed: " +
                             (n < 0 ? errnoText() : "short send"));
  }
  ++next_seqno_;  // wraps, as LCM's does
}

void UdpmTransport::subscribe(const std::string& channel, Handler handler) {
  std::lock_guard<std::mutex> lock(parser_mutex_);
  const int index = parser_.addChannel(channel, true);
  handlers_.emplace(index, std::move(handler));
}

void UdpmTransport::count(const UdpmParsed& p) {
  ++received_;
  switch (p.kind) {
    case UdpmParsed::Kind::Accepted:
      ++accepted_;
      break;
    case UdpmParsed::Kind::OwnEcho:
      ++own_echo_;
      break;
    case UdpmParsed::Kind::Dropped:
      ++dropped_[static_cast<int>(p.reason)];
      break;
  }
}

int UdpmTransport::handle(double timeout_s) {
  const int timeout_ms = timeout_s <= 0.0 ? 0 : static_cast<int>(std::ceil(timeout_s * 1000.0));
  pollfd pfd{fd_, POLLIN, 0};
  const int ready = ::poll(&pfd, 1, timeout_ms);
  if (ready < 0) {
    if (errno == EINTR) return 0;
    throw std::runtime_error("udpm poll on " + url_ + " failed: " + errnoText());
  }
  if (ready == 0) return 0;
  int delivered = 0;
  for (int i = 0; i < kMaxDatagramsPerHandle; ++i) {
    // MSG_TRUNC returns the datagram's real length, so a longer one is seen (and refused) as such.
    const ssize_t n = ::recv(fd_, buffer_.data(), buffer_.size(), MSG_DONTWAIT | MSG_TRUNC);
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) break;
      throw std::runtime_error("udpm receive on " + url_ + " failed: " + errnoText());
    }
    const std::size_t size = std::min(static_cast<std::size_t>(n), buffer_.size());
    UdpmParsed p;
    const std::string* channel = nullptr;
    {
      std::lock_guard<std::mutex> lock(parser_mutex_);  // publish() may register a channel meanwhile
      p = parser_.parse(buffer_.data(), size);
      if (p.kind == UdpmParsed::Kind::Accepted) channel = &parser_.channel(p.channel_index);
    }
    count(p);
    if (channel == nullptr) continue;
    // A registered name never changes or moves, and handlers_ is complete before this thread runs
    // (subscribe()'s contract), so neither needs the lock. Handlers run without it: they may publish.
    const auto range = handlers_.equal_range(p.channel_index);
    for (auto it = range.first; it != range.second; ++it) it->second(*channel, p.payload, p.payload_size);
    ++delivered;
  }
  return delivered;
}

DatagramCounters UdpmTransport::datagramCounters() const {
  DatagramCounters c;
  c.received = received_.load();
  c.accepted = accepted_.load();
  c.own_echo = own_echo_.load();
  for (int i = 0; i < kUdpmDropCount; ++i) c.dropped[i] = dropped_[i].load();
  return c;
}

}  // namespace tractor_coop
