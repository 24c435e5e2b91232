// Inputs the box's parsers mishandled, found by its fuzz targets (fuzz/config_fuzz.cc,
// scenario_fuzz.cc, recovery_fuzz.cc) or while writing them, kept in tests/fixtures/fuzz/<target>/
// (scripts/fuzz replays them too). Each was an uncaught exception, which ends the box at start-up;
// each test checks the clear error instead.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "mocap/firmware/config.h"
#include "mocap/firmware/recovery.h"
#include "mocap/firmware/scenario.h"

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

// Found by reading the code, not by the fuzzer (10 min, 375k runs, did not get there); confirmed
// with fuzz/scenario_fuzz on these files: json::value() throws type_error when the key holds
// another type, so a number for "button" or a list for "kind" ended mocapbox --scenario.
TEST(FuzzRegressions, ScenarioEventWithANumberForItsButtonIsRefusedByName) {
  const auto s = parse_scenario(read_fixture("scenario/button_not_a_string.json"), "s.json");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("s.json: events[0].button: must be"), std::string::npos) << s.error();
}

TEST(FuzzRegressions, ScenarioFaultWithAListForItsKindIsRefusedByName) {
  const auto s = parse_scenario(read_fixture("scenario/fault_kind_not_a_string.json"), "s.json");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("s.json: faults[0].kind: must be"), std::string::npos) << s.error();
}

// Found by reading the code, confirmed with fuzz/recovery_fuzz: a take.json whose "complete" was
// not a boolean threw type_error out of recover_takes, so the box died at every start (systemd
// restarts it, and it meets the same file). Such a file is not one the box wrote: it is reported
// and left alone, like a take.json that is not JSON.
TEST(FuzzRegressions, TakeJsonWhoseCompleteIsNotABooleanIsReportedAndLeftAlone) {
  const auto out = std::filesystem::path(::testing::TempDir()) / "fuzz-regression-takes";
  std::filesystem::remove_all(out);
  const auto take = out / "take-20240101-000000";
  std::filesystem::create_directories(take);
  const std::string text = read_fixture("recovery/complete_not_a_bool.json");
  std::ofstream(take / "take.json", std::ios::binary) << text;

  const auto recovered = recover_takes(out.string());
  ASSERT_EQ(recovered.size(), 1U);
  EXPECT_FALSE(recovered[0].ok);
  EXPECT_NE(recovered[0].error.find("\"complete\" is not true or false"), std::string::npos)
      << recovered[0].error;
  std::ifstream in(take / "take.json", std::ios::binary);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()),
            text);
  EXPECT_FALSE(std::filesystem::exists(take / "take.bvh"));
  std::filesystem::remove_all(out);
}

}  // namespace
}  // namespace mocap::firmware
