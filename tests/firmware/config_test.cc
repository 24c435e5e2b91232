// The config file: defaults for every key, errors naming the key, unknown keys refused.
#include "mocap/firmware/config.h"

#include <string>

#include <gtest/gtest.h>

#include "box_test_support.h"

namespace mocap::firmware {
namespace {

TEST(Config, EmptyObjectGivesTheDefaults) {
  auto c = parse_config("{}", "test.conf");
  ASSERT_TRUE(c.ok()) << c.error();
  EXPECT_EQ(c->camera.fps, 30);
  EXPECT_EQ(c->gpio.chip, "gpiochip0");
  EXPECT_EQ(c->gpio.record_line, 17);
  EXPECT_EQ(c->body, BodyKind::full);
  EXPECT_TRUE(c->take.review_video);
  EXPECT_FALSE(c->decoder.follow_floor);
  EXPECT_FALSE(c->decoder.follow_face);
  EXPECT_EQ(c->tracker, TrackerKind::network);
  EXPECT_EQ(c->keypoints.model, "lite");
  EXPECT_EQ(c->keypoints.interval, 1);
  EXPECT_EQ(c->keypoints.threads, 0);
  EXPECT_TRUE(c->keypoints.heatmap_refinement);
  EXPECT_TRUE(c->keypoints.depth_cues);
}

TEST(Config, TheTrackerAndThePoseNetworksKeys) {
  auto c = parse_config(R"({"tracker": "skin", "keypoints": {"model": "full", "threads": 2,
                            "interval": 2, "heatmap_refinement": false, "depth_cues": false,
                            "depth_weight": 8, "presence_threshold": 0.6,
                            "models_dir": "/opt/models"}})",
                        "test.conf");
  ASSERT_TRUE(c.ok()) << c.error();
  EXPECT_EQ(c->tracker, TrackerKind::skin);
  EXPECT_EQ(c->keypoints.model, "full");
  EXPECT_EQ(keypoint_threads(c->keypoints), 2);
  EXPECT_EQ(c->keypoints.interval, 2);
  EXPECT_FALSE(c->keypoints.heatmap_refinement);
  EXPECT_FALSE(c->keypoints.depth_cues);
  EXPECT_EQ(c->keypoints.depth_weight, 8);
  EXPECT_EQ(c->keypoints.models_dir, "/opt/models");
  // 0 threads: one per core, at most 4.
  KeypointsConfig k;
  EXPECT_GE(keypoint_threads(k), 1);
  EXPECT_LE(keypoint_threads(k), 4);
}

TEST(Config, TheWebServerKeys) {
  auto d = parse_config("{}", "test.conf");
  ASSERT_TRUE(d.ok()) << d.error();
  EXPECT_TRUE(d->web.enabled);
  EXPECT_EQ(d->web.bind, "0.0.0.0");
  EXPECT_EQ(d->web.port, 80);
  EXPECT_EQ(d->web.password_file, "/var/lib/mocapbox/web-password");
  EXPECT_EQ(d->web.first_boot_password_file, "/boot/firmware/mocapbox-password.txt");
  auto c = parse_config(R"({"web": {"enabled": false, "bind": "::1", "port": 0,
                            "password_file": "/etc/pw", "first_boot_password_file": ""}})",
                        "test.conf");
  ASSERT_TRUE(c.ok()) << c.error();
  EXPECT_FALSE(c->web.enabled);
  EXPECT_EQ(c->web.bind, "::1");
  EXPECT_EQ(c->web.port, 0);
  EXPECT_EQ(c->web.password_file, "/etc/pw");
  EXPECT_EQ(c->web.first_boot_password_file, "");
  EXPECT_EQ(config_to_json(*c)["web"]["port"], 0);
}

TEST(Config, TheShippedDefaultConfigParsesAndRoundTrips) {
  auto c = load_config(std::string(MOCAP_FIRMWARE_DIR) + "/mocapbox.conf");
  ASSERT_TRUE(c.ok()) << c.error();
  EXPECT_FALSE(c->take.review_video);  // the board: no MJPG encoding by default
  auto again = parse_config(config_to_json(*c).dump(), "round trip");
  ASSERT_TRUE(again.ok()) << again.error();
  EXPECT_EQ(config_to_json(*again), config_to_json(*c));
}

struct BadCase {
  const char* text;
  const char* message;
};

class ConfigErrors : public ::testing::TestWithParam<BadCase> {};

TEST_P(ConfigErrors, NameTheKey) {
  auto c = parse_config(GetParam().text, "box.conf");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().find(GetParam().message), std::string::npos) << c.error();
  EXPECT_EQ(c.error().rfind("box.conf: ", 0), 0u) << c.error();
}

INSTANTIATE_TEST_SUITE_P(
    Table, ConfigErrors,
    ::testing::Values(
        BadCase{R"({"camera": {"fsp": 30}})", "unknown key \"camera.fsp\""},
        BadCase{R"({"colour": 1})", "unknown key \"colour\""},
        BadCase{R"({"camera": {"fps": 45}})", "camera.fps: must be 30 or 60"},
        BadCase{R"({"camera": {"fps": "30"}})", "camera.fps: must be a whole number"},
        BadCase{R"({"gpio": {"record_line": -1}})", "gpio.record_line: must be between"},
        BadCase{R"({"gpio": {"mark_line": 17}})", "gpio: the five lines must all be different"},
        BadCase{R"({"body": "legs"})", "body: must be upper or full"},
        BadCase{R"({"decoder": {"cost": "magic"}})", "decoder.cost: must be"},
        BadCase{R"({"decoder": {"follow_floor": 1}})",
                "decoder.follow_floor: must be true or false"},
        BadCase{R"({"take": {"flush_interval_s": 5}})", "take.flush_interval_s: must be between"},
        BadCase{R"({"take": 3})", "take: must be an object"},
        BadCase{R"({"tracker": "colour"})", "tracker: must be network or skin (got \"colour\")"},
        BadCase{R"({"keypoints": {"model": "heavy"}})", "keypoints.model: must be lite or full"},
        BadCase{R"({"keypoints": {"interval": 0}})", "keypoints.interval: must be between 1 and 4"},
        BadCase{R"({"keypoints": {"threads": -1}})", "keypoints.threads: must be between"},
        BadCase{R"({"keypoints": {"modle": "lite"}})", "unknown key \"keypoints.modle\""},
        BadCase{R"({"web": {"enabled": "yes"}})", "web.enabled: must be true or false"},
        BadCase{R"({"web": {"bind": "box.local"}})",
                "web.bind: must be an IPv4 or IPv6 address, e.g. 0.0.0.0 (got \"box.local\")"},
        BadCase{R"({"web": {"bind": 80}})", "web.bind: must be a string"},
        BadCase{R"({"web": {"port": 70000}})", "web.port: must be between 0 and 65535"},
        BadCase{R"({"web": {"port": 80.5}})", "web.port: must be a whole number"},
        BadCase{R"({"web": {"password_file": ""}})", "web.password_file: must not be empty"},
        BadCase{R"({"web": {"password_file": "/p", "first_boot_password_file": "/p"}})",
                "web.first_boot_password_file: must not be the password file"},
        BadCase{R"({"web": {"https": true}})", "unknown key \"web.https\""},
        BadCase{R"({"web": true})", "web: must be an object"},
        BadCase{R"([1, 2])", "expected a JSON object"},
        BadCase{R"({"camera": )", "not valid JSON"}),
    // Named by position: the default names print the pointers' bytes, which change from one
    // process to the next with address randomisation (CTest lists the tests in one process and
    // runs each in another).
    [](const ::testing::TestParamInfo<BadCase>& param) {
      return "case" + std::to_string(param.index);
    });

TEST(Config, MissingFileIsNamed) {
  auto c = load_config("/no/such/mocapbox.conf");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().find("/no/such/mocapbox.conf"), std::string::npos);
}

}  // namespace
}  // namespace mocap::firmware
