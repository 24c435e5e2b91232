// `mocap process VIDEO --out DIR`: the tracker and the box's take pipeline on a video that
// `mocap render` filmed (the calibration pose first, then the dance), the box's take layout,
// and clear errors for a missing or corrupt video.
#include <fstream>

#include <gtest/gtest.h>

#include "box_test_support.h"

namespace mocap::firmware {
namespace {

using namespace testing;
using nlohmann::json;

RunResult run_mocap(const std::filesystem::path& dir, const std::string& args) {
  const auto out = dir / "stdout.txt", err = dir / "stderr.txt";
  const int status = std::system(
      (std::string(MOCAP_CLI_COMMAND) + " " + args + " >" + out.string() + " 2>" + err.string())
          .c_str());
  RunResult r;
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  r.out = read_text(out);
  r.err = read_text(err);
  return r;
}

std::size_t lines(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

// On the skin tracker, whose joints on the simulated dancer are good to a few px also in the
// calibration pose: row N against frame N is a tight check of the alignment.
TEST(ProcessCommand, TracksARenderedVideoIntoATakeWithEveryFrame) {
  const auto dir = scratch_dir();
  const auto video = dir / "clip.avi", truth = dir / "clip.csv", hall = dir / "hall.png";
  // 1 s in the calibration pose, then 1 s of the dance.
  auto r = run_mocap(dir, "render --bvh " + std::string(MOCAP_FIXTURES_DIR) +
                              "/cmu_05_02.bvh --body full --calibrate --frames 60 --out " +
                              video.string() + " --truth " + truth.string() + " --empty-hall " +
                              hall.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_mocap(dir, "process " + video.string() + " --out " + (dir / "takes").string() +
                         " --tracker skin --background " + hall.string() + " --truth " +
                         truth.string() + " --second-pass");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("the take is calibrated: no second pass needed"), std::string::npos)
      << r.err;
  const auto t = takes(dir);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(r.out, t[0].string() + "\n");
  EXPECT_EQ(t[0].filename().string().rfind("take-", 0), 0u);
  for (const char* f : {"take.json", "joints2d.csv", "joints3d.csv", "markers.csv", "take.bvh",
                        "review.avi", "truth_eval.json"})
    EXPECT_TRUE(std::filesystem::exists(t[0] / f)) << f;
  const json j = take_json(t[0]);
  EXPECT_TRUE(j["complete"].get<bool>());
  EXPECT_EQ(j["joints_source"], "skin");
  EXPECT_EQ(j["stop_reason"], "end_of_video");
  EXPECT_EQ(j["frames"], 60);
  EXPECT_EQ(j["frames_3d"], 60);
  EXPECT_EQ(lines(t[0] / "joints2d.csv"), 61u);  // a header and one row per frame
  EXPECT_EQ(lines(t[0] / "joints3d.csv"), 61u);
  EXPECT_TRUE(j["calibration"]["calibrated"].get<bool>()) << j["calibration"].dump();
  EXPECT_FALSE(j.contains("second_pass"));
  // Row N against the video's frame N (all 15 joints; knees are interpolated, so not tiny).
  const json e = json::parse(read_text(t[0] / "truth_eval.json"));
  EXPECT_EQ(e["frames"], 60);
  EXPECT_LT(e["error_px_mean"].get<double>(), 8.0) << e.dump();
}

// The default tracker, the pose network, on a rendered dance (no calibration pose, where the
// network misplaces the simulated dancer's elbows and knees: docs/TRACKING.md).
TEST(ProcessCommand, ThePoseNetworkIsTheDefaultTracker) {
  const auto dir = scratch_dir();
  const auto video = dir / "clip.avi", truth = dir / "clip.csv";
  auto r = run_mocap(dir, "render --bvh " + std::string(MOCAP_FIXTURES_DIR) +
                              "/cmu_05_02.bvh --body full --frames 15 --out " + video.string() +
                              " --truth " + truth.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_mocap(dir, "process " + video.string() + " --out " + (dir / "takes").string() +
                         " --no-video --threads 1 --truth " + truth.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto t = takes(dir);
  ASSERT_EQ(t.size(), 1u);
  const json j = take_json(t[0]);
  EXPECT_EQ(j["joints_source"], "network");
  EXPECT_EQ(j["config"]["tracker"], "network");
  EXPECT_EQ(j["frames_3d"], 15);
  EXPECT_EQ(j["dancer_lost"]["frames"], 0) << j.dump();
  const json e = json::parse(read_text(t[0] / "truth_eval.json"));
  EXPECT_LT(e["error_px_mean"].get<double>(), 15.0) << e.dump();
}

// Without the calibration pose, --second-pass decodes the take again (firmware/take_redecode.h).
TEST(ProcessCommand, ASecondPassForAVideoWithoutTheCalibrationPose) {
  const auto dir = scratch_dir();
  const auto video = dir / "clip.avi";
  auto r = run_mocap(dir, "render --bvh " + std::string(MOCAP_FIXTURES_DIR) +
                              "/cmu_05_02.bvh --body full --frames 40 --out " + video.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_mocap(dir, "process " + video.string() + " --out " + (dir / "takes").string() +
                         " --tracker skin --no-video --second-pass");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("second pass: 40 frames decoded again"), std::string::npos) << r.err;
  const auto t = takes(dir);
  ASSERT_EQ(t.size(), 1u);
  const json j = take_json(t[0]);
  EXPECT_FALSE(j["calibration"]["calibrated"].get<bool>());
  ASSERT_TRUE(j.contains("second_pass")) << j.dump();
  EXPECT_EQ(j["second_pass"]["frames_3d"], 40);
  EXPECT_EQ(j["frames_3d"], 40);
  EXPECT_TRUE(j["complete"].get<bool>());
  EXPECT_EQ(lines(t[0] / "joints3d.csv"), 41u);
}

TEST(ProcessCommand, AMissingVideoIsAClearError) {
  const auto dir = scratch_dir();
  const auto r = run_mocap(
      dir, "process " + (dir / "none.avi").string() + " --out " + (dir / "takes").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("none.avi: no such video file"), std::string::npos) << r.err;
  EXPECT_TRUE(takes(dir).empty());
}

TEST(ProcessCommand, ACorruptVideoIsAClearError) {
  const auto dir = scratch_dir();
  write_text(dir / "bad.avi", std::string(4096, 'x'));
  const auto r = run_mocap(
      dir, "process " + (dir / "bad.avi").string() + " --out " + (dir / "takes").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "mocap: " + (dir / "bad.avi").string() + ": OpenCV cannot decode this file\n");
  EXPECT_TRUE(takes(dir).empty()) << r.err;
}

}  // namespace
}  // namespace mocap::firmware
