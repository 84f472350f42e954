// Loopback bus and SocketCAN driver tests. Delivery on the loopback bus is synchronous (a unix
// datagram is in the receiver's queue when sendto returns), so "not received" is checked with a
// zero timeout after the positive cases, never with a sleep.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <mutex>

#include "tractor_coop_can/CanFrame.hpp"
#include "tractor_coop_can/FrameDecoder.hpp"
#include "tractor_coop_can/FrameListener.hpp"
#include "tractor_coop_can/IsoMessages.hpp"
#include "tractor_coop_can/LoopbackCanBus.hpp"
#include "tractor_coop_can/SocketCanDriver.hpp"
#include "tractor_coop_core/common/Validate.hpp"

using namespace tractor_coop::can;
using namespace std::chrono_literals;
using tractor_coop::InvalidInput;

namespace {

// A fresh bus parent directory per test, so tests never see each other's members.
class LoopbackTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/tcoop_can_test_XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override {
    const std::string cmd = "rm -rf '" + dir_ + "'";
    EXPECT_EQ(std::system(cmd.c_str()), 0);
  }
  LoopbackOptions options(int send_timeout_ms = 2000) const {
    LoopbackOptions o;
    o.directory = dir_;
    o.send_timeout_ms = send_timeout_ms;
    return o;
  }
  std::string dir_;
};

can_frame numbered(std::uint32_t id29, int n) {
  return makeExtendedFrame(id29, {static_cast<std::uint8_t>(n & 0xFF), static_cast<std::uint8_t>(n >> 8), 0xAA});
}

}  // namespace

// Here the kernel has no AF_CAN (socket() fails with EAFNOSUPPORT); on a kernel with SocketCAN
// the interface does not exist (SIOCGIFINDEX fails, or the name is too long to exist). The
// message names the interface either way.
void expectOpenFailsNaming(const std::string& interface) {
  SocketCanDriver driver(interface);
  EXPECT_EQ(driver.state(), DriverState::kClosed);
  try {
    driver.open();
    FAIL() << "open() of a nonexistent interface succeeded";
  } catch (const CanDriverError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'" + interface + "'"), std::string::npos) << what;
    const int fd = ::socket(PF_CAN, SOCK_RAW, 1 /* CAN_RAW */);
    const int err = errno;
    if (fd >= 0) ::close(fd);
    if (fd < 0 && err == EAFNOSUPPORT) {
      EXPECT_NE(what.find("no AF_CAN"), std::string::npos) << what;
    } else {
      EXPECT_NE(what.find("no such interface"), std::string::npos) << what;
    }
  }
  EXPECT_EQ(driver.state(), DriverState::kError);
  EXPECT_THROW(driver.send(makeExtendedFrame(0x0CADF080, {})), CanDriverError);
  can_frame f{};
  EXPECT_THROW(driver.receive(f, 0ms), CanDriverError);
}

TEST(SocketCanDriver, OpenFailsWithAnErrorNamingTheInterface) {
  expectOpenFailsNaming("tcoop_nonexistent0");  // 18 characters: can never exist
  expectOpenFailsNaming("tcoop_nonexist0");     // 15 characters: a valid name nobody created
}

TEST(SocketCanDriver, RejectsInvalidInterfaceNames) {
  EXPECT_THROW(SocketCanDriver(""), InvalidInput);
  EXPECT_THROW(SocketCanDriver("can 0"), InvalidInput);
  EXPECT_THROW(SocketCanDriver("can/0"), InvalidInput);
}

TEST_F(LoopbackTest, EveryOtherMemberReceivesEveryFrameButNotTheSender) {
  LoopbackCanDriver a("rt1_can", options()), b("rt1_can", options()), c("rt1_can", options());
  a.open();
  b.open();
  c.open();
  EXPECT_EQ(a.state(), DriverState::kOpen);
  const can_frame sent = encodeFrame(GuidanceSystemCommand{0.1, CurvatureCommandStatus::kIntendedToSteer}, {0x80, 0xF0, {}});
  a.send(sent);
  can_frame got{};
  ASSERT_TRUE(b.receive(got, 5s));
  EXPECT_TRUE(sameFrame(got, sent));
  EXPECT_EQ(std::memcmp(&got, &sent, sizeof(got)), 0);  // the very bytes of the struct can_frame
  ASSERT_TRUE(c.receive(got, 5s));
  EXPECT_TRUE(sameFrame(got, sent));
  EXPECT_FALSE(a.receive(got, 0ms));  // no echo to the sender
  // And the other way round.
  c.send(numbered(0x18FE48F0, 7));
  ASSERT_TRUE(a.receive(got, 5s));
  EXPECT_EQ(got.data[0], 7);
  ASSERT_TRUE(b.receive(got, 5s));
  EXPECT_EQ(got.data[0], 7);
  EXPECT_FALSE(c.receive(got, 0ms));
}

TEST_F(LoopbackTest, BusesAreIsolated) {
  LoopbackCanDriver rt1_a("rt1_can", options()), rt1_b("rt1_can", options());
  LoopbackCanDriver rt2_a("rt2_can", options()), rt2_b("rt2_can", options());
  for (auto* d : {&rt1_a, &rt1_b, &rt2_a, &rt2_b}) d->open();
  rt1_a.send(numbered(0x0CADF080, 1));
  rt2_a.send(numbered(0x0CADF080, 2));
  can_frame got{};
  ASSERT_TRUE(rt1_b.receive(got, 5s));
  EXPECT_EQ(got.data[0], 1);
  ASSERT_TRUE(rt2_b.receive(got, 5s));
  EXPECT_EQ(got.data[0], 2);
  EXPECT_FALSE(rt1_b.receive(got, 0ms));
  EXPECT_FALSE(rt2_b.receive(got, 0ms));
}

TEST_F(LoopbackTest, ReceiveFiltersWorkLikeSocketCan) {
  LoopbackCanDriver tx("bus", options()), rx("bus", options());
  tx.open();
  rx.open();
  // Only the Guidance System Command PGN, from any source, to any destination.
  rx.setFilters({{(0xAD00u << 8) | CAN_EFF_FLAG, 0x03FF0000u | CAN_EFF_FLAG}});
  tx.send(numbered(0x0CFE48F0, 1));  // WBSD: filtered out
  tx.send(numbered(0x0CADF080, 2));  // GSC
  can_frame got{};
  ASSERT_TRUE(rx.receive(got, 5s));
  EXPECT_EQ(got.can_id & CAN_EFF_MASK, 0x0CADF080u);
  EXPECT_EQ(got.data[0], 2);
  rx.setFilters({});  // an empty set passes nothing
  tx.send(numbered(0x0CADF080, 3));
  EXPECT_FALSE(rx.receive(got, 0ms));
}

TEST_F(LoopbackTest, InvalidFramesAreNotSent) {
  LoopbackCanDriver tx("bus", options()), rx("bus", options());
  tx.open();
  rx.open();
  can_frame f{};
  f.can_id = 0x800;  // 12-bit id without CAN_EFF_FLAG
  EXPECT_THROW(tx.send(f), InvalidInput);
  f.can_id = 0x7FF;
  f.can_dlc = 9;
  EXPECT_THROW(tx.send(f), InvalidInput);
  f.can_dlc = 0;
  f.can_id = CAN_ERR_FLAG | 0x40;
  EXPECT_THROW(tx.send(f), InvalidInput);
  can_frame got{};
  EXPECT_FALSE(rx.receive(got, 0ms));
}

TEST_F(LoopbackTest, RejectsBadNamesAndUseBeforeOpen) {
  EXPECT_THROW(LoopbackCanDriver("", options()), InvalidInput);
  EXPECT_THROW(LoopbackCanDriver("../etc", options()), InvalidInput);
  EXPECT_THROW(LoopbackCanDriver("a b", options()), InvalidInput);
  LoopbackOptions relative = options();
  relative.directory = "tmp/x";
  EXPECT_THROW(LoopbackCanDriver("bus", relative), InvalidInput);
  LoopbackCanDriver d("bus", options());
  EXPECT_THROW(d.send(numbered(0x0CADF080, 1)), CanDriverError);
  LoopbackOptions long_dir = options();
  long_dir.directory = dir_ + "/" + std::string(100, 'x');
  LoopbackCanDriver too_long("bus", long_dir);
  try {
    too_long.open();
    FAIL() << "socket path over 108 bytes accepted";
  } catch (const CanDriverError& e) {
    EXPECT_NE(std::string(e.what()).find("'bus'"), std::string::npos) << e.what();
  }
}

TEST_F(LoopbackTest, StaleMemberOfACrashedProcessIsRemoved) {
  LoopbackCanDriver tx("bus", options());
  tx.open();
  // A socket file nobody is bound to any more, as a killed process leaves it.
  const std::string stale = tx.busDirectory() + "/m999999_0.sock";
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, stale.c_str(), sizeof(addr.sun_path) - 1);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)), 0);
  ::close(fd);
  struct stat st {};
  ASSERT_EQ(::stat(stale.c_str(), &st), 0);
  tx.send(numbered(0x0CADF080, 1));
  EXPECT_NE(::stat(stale.c_str(), &st), 0);
  EXPECT_EQ(tx.framesDropped(), 0u);
}

TEST_F(LoopbackTest, MemberThatDoesNotReadMissesFramesButDoesNotBlockTheBus) {
  LoopbackCanDriver tx("bus", options(1)), slow("bus", options()), fast("bus", options());
  tx.open();
  slow.open();
  fast.open();
  const int n = 100;
  can_frame got{};
  int fast_received = 0;
  for (int i = 0; i < n; ++i) {
    tx.send(numbered(0x0CADF080, i));
    ASSERT_TRUE(fast.receive(got, 5s));  // the reading member gets every frame
    EXPECT_EQ(got.data[0], i & 0xFF);
    ++fast_received;
  }
  EXPECT_EQ(fast_received, n);
  int slow_received = 0;
  while (slow.receive(got, 0ms)) ++slow_received;
  EXPECT_GT(tx.framesDropped(), 0u);
  EXPECT_EQ(static_cast<std::uint64_t>(slow_received) + tx.framesDropped(), static_cast<std::uint64_t>(n));
}

TEST_F(LoopbackTest, TwoProcessesShareABus) {
  LoopbackCanDriver parent("can0-sim", options());
  parent.open();  // joined before the child exists, so the child's first frame reaches it
  const int n = 500;
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    // Child: no gtest macros; report through the exit code, skip the parent's destructors.
    int rc = 0;
    try {
      LoopbackCanDriver child("can0-sim", options());
      child.open();
      for (int i = 0; i < n; ++i) {
        child.send(encodeFrame(MachineSelectedSpeedCommand{i * 0.001, 5.0, MachineDirection::kForward}, {0x80, 0xFF, {}}));
      }
      child.shutdown();
    } catch (...) {
      rc = 3;
    }
    ::_exit(rc);
  }
  FrameDecoder decoder;
  can_frame got{};
  int received = 0;
  for (int i = 0; i < n; ++i) {
    if (!parent.receive(got, 10s)) break;  // poll with a timeout: no sleeps
    const DecodeResult r = decoder.decode(got);
    ASSERT_TRUE(r.ok()) << r.detail;
    EXPECT_NEAR(std::get<MachineSelectedSpeedCommand>(r.frame->message).speed_setpoint, i * 0.001, 1e-9);
    ++received;
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(received, n);
  EXPECT_FALSE(parent.receive(got, 0ms));
  EXPECT_EQ(decoder.counters().accepted, static_cast<std::uint64_t>(n));
}

TEST_F(LoopbackTest, ListenerDeliversFramesFromItsThread) {
  LoopbackCanDriver tx("bus", options()), rx("bus", options());
  tx.open();
  rx.open();
  std::mutex m;
  std::condition_variable cv;
  std::vector<int> seen;
  FrameListener listener(rx, [&](const can_frame& f) {
    std::lock_guard<std::mutex> lock(m);
    seen.push_back(f.data[0]);
    cv.notify_all();
  });
  for (int i = 0; i < 5; ++i) tx.send(numbered(0x0CADF080, i));
  std::unique_lock<std::mutex> lock(m);
  ASSERT_TRUE(cv.wait_for(lock, 10s, [&] { return seen.size() == 5; }));
  EXPECT_EQ(seen, (std::vector<int>{0, 1, 2, 3, 4}));
  lock.unlock();
  listener.stop();
  EXPECT_FALSE(listener.running());
}

TEST_F(LoopbackTest, SendOnlyMemberIsNotOnTheBus) {
  LoopbackOptions o = options();
  o.listen = false;
  LoopbackCanDriver injector("bus", o), rx("bus", options()), other("bus", options());
  injector.open();
  rx.open();
  other.open();
  injector.send(numbered(0x0CADF080, 9));
  can_frame got{};
  ASSERT_TRUE(rx.receive(got, 5s));
  EXPECT_EQ(got.data[0], 9);
  EXPECT_THROW(injector.receive(got, 0ms), CanDriverError);
  other.send(numbered(0x0CADF080, 10));  // reaches rx, not the injector
  ASSERT_TRUE(rx.receive(got, 5s));
  EXPECT_EQ(got.data[0], 10);
}
