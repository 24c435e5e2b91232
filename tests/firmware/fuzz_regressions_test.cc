// Inputs that the box's fuzz targets (fuzz/config_fuzz.cc, scenario_fuzz.cc, recovery_fuzz.cc)
// found mishandled, kept in tests/fixtures/fuzz/<target>/ (scripts/fuzz replays them too). Each
// was an uncaught exception, which ends the box at start-up; each test checks the clear error.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>

#include "mocap/firmware/config.h"

namespace mocap::firmware {
namespace {

std::string read_fixture(const std::string& name) {
  std::ifstream in(std::string(MOCAP_FIXTURES_DIR) + "/fuzz/" + name, std::ios::binary);
  EXPECT_TRUE(in.good()) << name;
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A number too large for a double ("metres_per_pixel": 0.1e30800425) made nlohmann-json throw
// out_of_range, not the parse_error parse_config caught: std::terminate at start-up.
TEST(FuzzRegressions, ConfigWithANumberTooLargeForADoubleIsRefusedAsInvalidJson) {
  const auto config = parse_config(read_fixture("config/number_overflow.json"), "box.conf");
  ASSERT_FALSE(config.ok());
  EXPECT_EQ(config.error().rfind("box.conf: not valid JSON: ", 0), 0U) << config.error();
  EXPECT_NE(config.error().find("number overflow"), std::string::npos) << config.error();
}

}  // namespace
}  // namespace mocap::firmware
