// Candump log format: exact line text, parsing, and can-utils' log2long reading a produced log.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "tractor_coop_can/CanFrame.hpp"
#include "tractor_coop_can/CandumpLogger.hpp"
#include "tractor_coop_can/IsoMessages.hpp"
#include "tractor_coop_can/LoopbackCanBus.hpp"
#include "tractor_coop_core/common/Validate.hpp"

using namespace tractor_coop::can;
using namespace std::chrono_literals;
using tractor_coop::InvalidInput;

namespace {

std::chrono::system_clock::time_point at(long long sec, long long usec) {
  return std::chrono::system_clock::time_point(std::chrono::seconds(sec) + std::chrono::microseconds(usec));
}

std::string tempPath(const char* stem) {
  char tmpl[64];
  std::snprintf(tmpl, sizeof(tmpl), "/tmp/%s_XXXXXX", stem);
  const int fd = ::mkstemp(tmpl);
  if (fd >= 0) ::close(fd);
  return tmpl;
}

// Runs a shell command, returns its stdout; *rc gets the exit status.
std::string run(const std::string& cmd, int* rc) {
  std::FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) {
    *rc = -1;
    return "";
  }
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof(buf), p)) out += buf;
  const int status = ::pclose(p);
  *rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

}  // namespace

TEST(Candump, LineFormatIsCandumpMinusL) {
  const can_frame gsc = encodeFrame(GuidanceSystemCommand{0.0, CurvatureCommandStatus::kIntendedToSteer}, {0x80, 0xF0, {}});
  EXPECT_EQ(formatCandumpLine(at(1700000000, 123456), "can0", gsc), "(1700000000.123456) can0 0CADF080#807DFDFFFFFFFFFF");
  // Seconds are padded to 10 digits, microseconds to 6, as candump's "(%010ld.%06ld)".
  EXPECT_EQ(formatCandumpLine(at(5, 7), "vcan1", makeStandardFrame(0x123, {0x01})), "(0000000005.000007) vcan1 123#01");
}

TEST(Candump, ParsesItsOwnLinesBack) {
  const can_frame f = makeExtendedFrame(0x18FE48F0, {0xD2, 0x04, 0x15, 0xCD, 0x5B, 0x07, 0xFF, 0x35});
  const CandumpRecord r = parseCandumpLine(formatCandumpLine(at(1700000001, 5), "rt1_can", f));
  EXPECT_EQ(r.seconds, 1700000001);
  EXPECT_EQ(r.microseconds, 5);
  EXPECT_EQ(r.interface, "rt1_can");
  EXPECT_TRUE(sameFrame(r.frame, f));
  EXPECT_THROW(parseCandumpLine("1700000000.1 can0 123#00"), InvalidInput);
  EXPECT_THROW(parseCandumpLine("(1700000000.1) can0 123#00"), InvalidInput);  // 1 digit of microseconds
  EXPECT_THROW(parseCandumpLine("(1700000000.000001) can0"), InvalidInput);
  EXPECT_THROW(CandumpLogger("/tmp/x.log", "bad name"), InvalidInput);
}

TEST(Candump, Log2longReadsEveryLineOfAProducedLog) {
  const std::string path = tempPath("tcoop_candump");
  std::vector<can_frame> frames = {
      encodeFrame(GuidanceSystemCommand{0.1, CurvatureCommandStatus::kIntendedToSteer}, {0x80, 0xF0, {}}),
      encodeFrame(MachineSelectedSpeedCommand{2.5, 3.0, MachineDirection::kForward}, {0x80, kGlobalAddress, {}}),
      encodeFrame(WheelBasedSpeedDistance{}, {0xF0, kGlobalAddress, {}}),
      encodeFrame(TractorFunctionCommand{}, {0x80, kGlobalAddress, 6}),
      makeStandardFrame(0x123, {0xDE, 0xAD}),
      makeExtendedFrame(0x18FEF100, {}),
  };
  {
    CandumpLogger logger(path, "can0");
    for (std::size_t i = 0; i < frames.size(); ++i) logger.log(frames[i], at(1700000000 + i, 100 * i));
    logger.flush();
    EXPECT_EQ(logger.linesWritten(), frames.size());
  }
  int rc = 0;
  const std::string out = run("/usr/bin/log2long < '" + path + "'", &rc);
  EXPECT_EQ(rc, 0) << "log2long failed on:\n" << out;  // log2long exits 1 at the first bad line
  const auto got = lines(out);
  ASSERT_EQ(got.size(), frames.size()) << out;
  // log2long prints "(time)  can0  0CADF080   [8]  F0 7B FD ..." for each line it parsed.
  EXPECT_NE(got[0].find("(1700000000.000000)"), std::string::npos) << got[0];
  EXPECT_NE(got[0].find("0CADF080"), std::string::npos) << got[0];
  EXPECT_NE(got[0].find("[8]  F0 7B FD FF FF FF FF FF"), std::string::npos) << got[0];
  EXPECT_NE(got[1].find("0CFD4380"), std::string::npos) << got[1];
  EXPECT_NE(got[3].find("18FF2080"), std::string::npos) << got[3];
  EXPECT_NE(got[4].find("123   [2]  DE AD"), std::string::npos) << got[4];
  EXPECT_NE(got[5].find("18FEF100   [0]"), std::string::npos) << got[5];
  // The same file read back by our parser gives the same frames.
  std::ifstream in(path);
  std::size_t i = 0;
  for (std::string l; std::getline(in, l); ++i) {
    ASSERT_LT(i, frames.size());
    EXPECT_TRUE(sameFrame(parseCandumpLine(l).frame, frames[i])) << l;
  }
  EXPECT_EQ(i, frames.size());
  std::remove(path.c_str());
}

TEST(Candump, Log2longRejectsAMalformedLine) {
  // The check above can fail: log2long stops with exit status 1 at a line it cannot parse.
  const std::string path = tempPath("tcoop_candump_bad");
  {
    std::ofstream out(path);
    out << "(1700000000.000000) can0 123#00\nnot a candump line\n";
  }
  int rc = 0;
  run("/usr/bin/log2long < '" + path + "' 2>&1", &rc);
  EXPECT_NE(rc, 0);
  std::remove(path.c_str());
}

TEST(Candump, LogsABusSessionFromTheLoopbackBus) {
  char tmpl[] = "/tmp/tcoop_can_log_XXXXXX";
  ASSERT_NE(::mkdtemp(tmpl), nullptr);
  LoopbackOptions o;
  o.directory = tmpl;
  LoopbackCanDriver navigator("rt1_can", o), recorder("rt1_can", o);
  navigator.open();
  recorder.open();
  const std::string path = std::string(tmpl) + "/session.log";
  CandumpLogger logger(path, "rt1_can");
  for (int i = 0; i < 10; ++i) {
    navigator.send(encodeFrame(GuidanceSystemCommand{0.01 * i, CurvatureCommandStatus::kIntendedToSteer}, {0x80, 0xF0, {}}));
    can_frame f{};
    ASSERT_TRUE(recorder.receive(f, 5s));
    logger.log(f);
  }
  logger.flush();
  int rc = 0;
  const auto got = lines(run("/usr/bin/log2long < '" + path + "'", &rc));
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(got.size(), 10u);
  for (const auto& l : got) EXPECT_NE(l.find("rt1_can  0CADF080   [8]"), std::string::npos) << l;
  navigator.shutdown();
  recorder.shutdown();
  const std::string cmd = std::string("rm -rf '") + tmpl + "'";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
}
