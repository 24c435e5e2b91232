// The box end to end on its default joints source, the tracker: a short simulated take whose
// joints come from the rendered frames (not the camera's truth).
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "box_test_support.h"

namespace mocap::firmware {
namespace {

using namespace testing;
using nlohmann::json;

// Per row of a joints CSV: the largest joint confidence (columns ending in _c).
std::vector<double> max_confidence_per_row(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<bool> is_conf;
  {
    std::stringstream header(line);
    std::string name;
    while (std::getline(header, name, ','))
      is_conf.push_back(name.size() > 2 && name.substr(name.size() - 2) == "_c");
  }
  std::vector<double> out;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string cell;
    double best = 0;
    for (std::size_t c = 0; std::getline(row, cell, ','); ++c)
      if (c < is_conf.size() && is_conf[c]) best = std::max(best, std::stod(cell));
    out.push_back(best);
  }
  return out;
}

TEST(BoxTracker, DefaultSourceIsTheTrackerAndItsTakeHasConfidentJoints) {
  const auto dir = scratch_dir();
  json events = json::array();
  click(events, 0.5, "record");
  click(events, 1.5, "mark");
  click(events, 2.5, "record");
  json s = scenario(3, events);
  s.erase("joints");  // the default
  const auto r = run_scenario(dir, s, config_arg(dir, {{"take", {{"review_video", false}}}}));
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("joints from tracker"), std::string::npos) << r.out;
  const auto t = takes(dir);
  ASSERT_EQ(t.size(), 1u) << r.out;
  const json j = take_json(t[0]);
  EXPECT_EQ(j["joints_source"], "tracker");
  EXPECT_NE(j["pose_prior"].get<std::string>().find("cmu_pose_prior.bin"), std::string::npos);
  EXPECT_EQ(j["frames"], 60);
  EXPECT_EQ(j["markers"], json::parse(R"([{"frame": 30, "t": 1.0}])"));
  for (const char* file : {"joints2d.csv", "joints3d.csv"}) {
    const auto conf = max_confidence_per_row(t[0] / file);
    ASSERT_EQ(conf.size(), 60u) << file;
    int confident = 0;
    for (double c : conf) confident += c > 0.2;
    EXPECT_GE(confident, 50) << file;  // the dancer is in view the whole take
  }
}

TEST(BoxTracker, AMissingPriorIsAClearStartUpError) {
  const auto dir = scratch_dir();
  const auto r = run_scenario(dir, scenario(1, json::array()),
                              config_arg(dir, {{"prior", (dir / "no.bin").string()}}));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no.bin: cannot read the pose prior"), std::string::npos) << r.err;
}

TEST(BoxTracker, ACorruptPriorIsAClearStartUpError) {
  const auto dir = scratch_dir();
  write_text(dir / "bad.bin", "not a prior");
  const auto r = run_scenario(dir, scenario(1, json::array()),
                              config_arg(dir, {{"prior", (dir / "bad.bin").string()}}));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("bad.bin: pose prior:"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace mocap::firmware
