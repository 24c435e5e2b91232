// The box end to end on its trackers: short simulated takes whose joints come from the rendered
// frames (not the camera's truth), the pose network by default; and the box's start-up data files
// (the priors, the pose networks) missing or damaged, which leave it in FAULT recording nothing.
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

// A take from 0.2 s to 0.7 s with a mark at 0.4 s, on the configured tracker (short: it runs
// under emulation too, where a frame through the pose network takes ~1.5 s).
void expect_a_confident_take(const json& config_extra, const std::string& source) {
  const auto dir = scratch_dir();
  json events = json::array();
  click(events, 0.2, "record");
  click(events, 0.4, "mark");
  click(events, 0.7, "record");
  json s = scenario(0.8, events);
  s.erase("joints");  // the box's tracker
  json extra = config_extra;
  extra["take"] = {{"review_video", false}};
  extra["keypoints"] = {{"threads", 1}};
  const auto r = run_scenario(dir, s, config_arg(dir, extra));
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("joints from " + source), std::string::npos) << r.out;
  const auto t = takes(dir);
  ASSERT_EQ(t.size(), 1u) << r.out;
  const json j = take_json(t[0]);
  EXPECT_EQ(j["joints_source"], source);
  EXPECT_NE(j["pose_prior"].get<std::string>().find("cmu_pose_prior.bin"), std::string::npos);
  EXPECT_EQ(j["frames"], 15);
  EXPECT_EQ(j["markers"], json::parse(R"([{"frame": 6, "t": 0.2}])"));
  EXPECT_EQ(j["dancer_lost"]["frames"], 0) << j["dancer_lost"].dump();
  for (const char* file : {"joints2d.csv", "joints3d.csv"}) {
    const auto conf = max_confidence_per_row(t[0] / file);
    ASSERT_EQ(conf.size(), 15u) << file;
    int confident = 0;
    for (double c : conf) confident += c > 0.2;
    EXPECT_GE(confident, 12) << file;  // the dancer is in view the whole take
  }
}

TEST(BoxTracker, TheDefaultSourceIsThePoseNetworkAndItsTakeHasConfidentJoints) {
  expect_a_confident_take(json::object(), "network");
}

TEST(BoxTracker, TheSkinTrackerIsTheConfigsOtherChoice) {
  expect_a_confident_take({{"tracker", "skin"}}, "skin");
}

// A scenario on the box's tracker that presses RECORD twice: the box must record nothing when it
// could not start.
RunResult run_with(const std::filesystem::path& dir, const json& config_extra) {
  json events = json::array();
  click(events, 0.5, "record");
  click(events, 1.5, "record");
  json s = scenario(2, events);
  s.erase("joints");  // the box's tracker, whose data files are under test
  return run_scenario(dir, s, config_arg(dir, config_extra));
}

void expect_setup_fault(const RunResult& r, const std::filesystem::path& dir,
                        const std::string& reason) {
  EXPECT_EQ(r.exit_code, 0) << r.err;  // it ran, showing FAULT, until the scenario ended
  EXPECT_NE(r.out.find("setup error: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(reason), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("state fault"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("LED FAULT on"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("record ignored (setup error)"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("take started"), std::string::npos) << r.out;
  EXPECT_TRUE(takes(dir).empty());
}

// The shipped models in a scratch folder, one of them replaced by `bytes`.
std::filesystem::path models_with(const std::filesystem::path& dir, const std::string& name,
                                  const std::string* bytes) {
  const auto models = dir / "models";
  std::filesystem::create_directories(models);
  for (const char* f : {"pose_detection.tflite", "pose_landmark_lite.tflite", "SHA256SUMS"})
    std::filesystem::copy_file(std::string(MOCAP_SOURCE_DATA_DIR) + "/models/" + f, models / f);
  if (bytes) {
    std::filesystem::remove(models / name);
    write_text(models / name, *bytes);
  }
  return models;
}

TEST(BoxTracker, ATruncatedPoseNetworkIsAFaultNamingTheFile) {
  const auto dir = scratch_dir();
  const std::string whole =
      read_text(std::string(MOCAP_SOURCE_DATA_DIR) + "/models/pose_landmark_lite.tflite");
  const std::string half = whole.substr(0, whole.size() / 2);
  const auto models = models_with(dir, "pose_landmark_lite.tflite", &half);
  const auto r = run_with(dir, {{"keypoints", {{"models_dir", models.string()}}}});
  expect_setup_fault(r, dir,
                     (models / "pose_landmark_lite.tflite").string() + ": checksum mismatch");
}

TEST(BoxTracker, ACorruptedPoseNetworkIsAFaultNamingTheFile) {
  const auto dir = scratch_dir();
  std::string bytes =
      read_text(std::string(MOCAP_SOURCE_DATA_DIR) + "/models/pose_detection.tflite");
  bytes[bytes.size() / 3] = static_cast<char>(bytes[bytes.size() / 3] ^ 0x40);  // one bit flipped
  const auto models = models_with(dir, "pose_detection.tflite", &bytes);
  const auto r = run_with(dir, {{"keypoints", {{"models_dir", models.string()}}}});
  expect_setup_fault(r, dir, (models / "pose_detection.tflite").string() + ": checksum mismatch");
}

TEST(BoxTracker, AMissingPoseNetworkIsAFaultNamingTheFile) {
  const auto dir = scratch_dir();
  const auto models = models_with(dir, "", nullptr);
  const auto r =
      run_with(dir, {{"keypoints", {{"models_dir", models.string()}, {"model", "full"}}}});
  expect_setup_fault(
      r, dir, (models / "pose_landmark_full.tflite").string() + ": cannot read the pose network");
}

TEST(BoxTracker, AMissingPriorIsAFaultNamingTheFile) {
  const auto dir = scratch_dir();
  const auto r = run_with(dir, {{"prior", (dir / "no.bin").string()}});
  expect_setup_fault(r, dir, "no.bin: cannot read the pose prior");
}

TEST(BoxTracker, ACorruptPriorIsAFaultNamingTheFile) {
  const auto dir = scratch_dir();
  write_text(dir / "bad.bin", "not a prior");
  const auto r = run_with(dir, {{"prior", (dir / "bad.bin").string()}});
  expect_setup_fault(r, dir, "bad.bin: pose prior:");
}

}  // namespace
}  // namespace mocap::firmware
