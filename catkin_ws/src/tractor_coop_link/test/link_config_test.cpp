#include <gtest/gtest.h>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_link/LinkConfig.hpp"

using namespace tractor_coop;

namespace {

std::string errorOf(const std::string& yaml) {
  try {
    readLinkConfig(YamlReader(YAML::Load(yaml), "").child("link"));
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(LinkConfig, ShippedConfigLoadsWithItsDocumentedValues) {
  const LinkConfig c =
      readLinkConfig(YamlReader::fromFile(TRACTOR_COOP_LINK_DIR "/config/link.yaml").child("link"));
  EXPECT_EQ(c.options.self_id, "rt1");
  EXPECT_EQ(c.options.peer_id, "rt2");
  EXPECT_EQ(c.lcm_url, "udpm://239.255.76.67:7667?ttl=0");
  EXPECT_EQ(c.key_file, "/etc/tractor_coop/pair.key");
  EXPECT_DOUBLE_EQ(c.options.heartbeat_period_s, 0.1);
  EXPECT_DOUBLE_EQ(c.options.watchdog.timeout_s, 0.5);
  EXPECT_DOUBLE_EQ(c.options.watchdog.resume_after_s, 1.0);
  EXPECT_EQ(c.options.replay.window, 0);
}

TEST(LinkConfig, MissingKeysKeepDefaultsButKeyFileIsRequired) {
  const LinkConfig c = readLinkConfig(
      YamlReader(YAML::Load("link: {key_file: /k, self_id: rt2, peer_id: rt1, watchdog: "
                            "{resume_after_s: 3}}"),
                 "")
          .child("link"));
  EXPECT_EQ(c.options.self_id, "rt2");
  EXPECT_DOUBLE_EQ(c.options.watchdog.timeout_s, 0.5);
  EXPECT_DOUBLE_EQ(c.options.watchdog.resume_after_s, 3.0);
  EXPECT_NE(errorOf("link: {self_id: rt1}").find("link.key_file"), std::string::npos);
}

TEST(LinkConfig, ErrorsNameTheParameter) {
  EXPECT_NE(errorOf("link: {key_file: /k, watchdog: {timeout_s: 0.1}}")
                .find("link.watchdog.timeout_s = 0.1"),
            std::string::npos);
  EXPECT_NE(errorOf("link: {key_file: /k, watchdog: {timeout: 1}}").find("timeout"),
            std::string::npos);
  EXPECT_NE(errorOf("link: {key_file: /k, lcm_url: 'tcp://x'}").find("link.lcm_url = tcp://x"),
            std::string::npos);
  EXPECT_NE(errorOf("link: {key_file: /k, peer_id: 'r t'}").find("link.peer_id"),
            std::string::npos);
  EXPECT_NE(errorOf("link: {key_file: /k, self_id: rt9}").find("link.self_id = rt9: must be rt1 or rt2"),
            std::string::npos);
  EXPECT_NE(errorOf("link: {key_file: /k, peer_id: rt3}").find("link.peer_id = rt3"), std::string::npos);
  EXPECT_NE(errorOf("link: {key_file: /k, replay: {window: 99}}").find("replay.window = 99"),
            std::string::npos);
}
