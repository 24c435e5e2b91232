// The config file: defaults for every key, errors naming the key, unknown keys refused.
#include "mocap/firmware/config.h"

#include <gtest/gtest.h>

#include <string>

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
