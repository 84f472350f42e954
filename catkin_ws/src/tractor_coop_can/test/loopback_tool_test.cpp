// The loopback_can tool: `dump` prints candump -l lines of a loopback bus, `send` injects frames.
// The test waits for dump's "# listening" line (stderr, merged here; data, not a sleep) before sending.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "tractor_coop_can/CandumpLogger.hpp"
#include "tractor_coop_can/CanFrame.hpp"
#include "tractor_coop_can/LoopbackCanBus.hpp"

using namespace tractor_coop::can;

TEST(LoopbackCanTool, DumpPrintsWhatSendInjects) {
  char tmpl[] = "/tmp/tcoop_can_tool_XXXXXX";
  ASSERT_NE(::mkdtemp(tmpl), nullptr);
  const std::string dir = tmpl;
  const std::string tool = LOOPBACK_CAN_TOOL;
  std::FILE* dump = ::popen((tool + " dump rt1_can -n 3 -d " + dir + " 2>&1").c_str(), "r");
  ASSERT_NE(dump, nullptr);
  char line[256];
  ASSERT_NE(std::fgets(line, sizeof(line), dump), nullptr);
  EXPECT_STREQ(line, "# listening on rt1_can\n");
  const std::string send =
      tool + " send rt1_can 0CADF080#807DFDFFFFFFFFFF 123#DEAD 18FEF100# -d " + dir;
  ASSERT_EQ(std::system(send.c_str()), 0);
  const char* expected[] = {"0CADF080#807DFDFFFFFFFFFF", "123#DEAD", "18FEF100#"};
  for (const char* frame : expected) {
    ASSERT_NE(std::fgets(line, sizeof(line), dump), nullptr);
    std::string text(line);
    ASSERT_FALSE(text.empty());
    text.pop_back();  // newline
    const CandumpRecord r = parseCandumpLine(text);
    EXPECT_EQ(r.interface, "rt1_can");
    EXPECT_EQ(formatFrame(r.frame), frame);
  }
  const int status = ::pclose(dump);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  // A malformed frame is an error with a non-zero exit status.
  EXPECT_NE(std::system((tool + " send rt1_can 12#00 -d " + dir + " 2>/dev/null").c_str()), 0);
  EXPECT_EQ(std::system(("rm -rf '" + dir + "'").c_str()), 0);
}
