// The box makes review.mp4 for phones after a take closes (take.browser_video), and at start-up
// for closed takes without one; a simulated run has them when it returns.
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/videoio.hpp>

#include "box_test_support.h"
#include "emulation.h"
#include "mocap/firmware/box.h"
#include "mocap/firmware/review_video.h"
#include "mocap/firmware/sim_box.h"
#include "mocap/firmware/take_files.h"

namespace mocap::firmware {
namespace {

using namespace testing;
using nlohmann::json;
namespace fs = std::filesystem;

struct SimRun {
  int status = -1;
  std::string log;
};

SimRun run_in_process(const fs::path& dir, const json& scenario_json, const BoxConfig& config,
                      std::function<void(std::int64_t)> after_frame = {}) {
  write_text(dir / "s.json", scenario_json.dump());
  SimRunOptions o;
  o.scenario_path = (dir / "s.json").string();
  o.out_dir = (dir / "takes").string();
  SimRun r;
  o.hooks.log = [&r](const char* line) { r.log += line; };  // the frame loop's thread only
  o.hooks.after_frame = std::move(after_frame);
  r.status = run_sim_box(config, o);
  return r;
}

int frames_of(const fs::path& video) {
  cv::VideoCapture in(video.string(), cv::CAP_FFMPEG);
  int n = 0;
  cv::Mat frame;
  while (in.isOpened() && in.read(frame) && !frame.empty()) ++n;
  return n;
}

json one_take(double start, double stop) {
  json events = json::array();
  click(events, start, "record");
  click(events, stop, "record");
  return events;
}

TEST(BoxReviewVideo, ATakeHasItsReviewMp4WhenTheSimulatedRunReturns) {
  const auto dir = scratch_dir();
  BoxConfig config;
  config.take.review_video = true;
  const SimRun r = run_in_process(dir, scenario(3.5, one_take(0.5, 2.5)), config);
  ASSERT_EQ(r.status, 0) << r.log;
  const auto t = takes(dir);
  ASSERT_EQ(t.size(), 1u) << r.log;
  const int avi_frames = frames_of(t[0] / kReviewVideo);
  EXPECT_GT(avi_frames, 50);
  EXPECT_EQ(frames_of(t[0] / kBrowserVideo), avi_frames);
  EXPECT_FALSE(fs::exists(t[0] / kBrowserVideoTemp));
  EXPECT_NE(r.log.find("review video ready: " + t[0].string()), std::string::npos) << r.log;
}

TEST(BoxReviewVideo, BackToBackTakesEachGetTheirOwnVideo) {
  if (test::kUnderEmulation) GTEST_SKIP() << test::kTooSlowUnderEmulation;
  const auto dir = scratch_dir();
  BoxConfig config;
  config.take.review_video = true;
  json events = one_take(0.5, 1.5);
  // The next take 0.2 s after the stop. In lockstep the writer has closed the first by then, so
  // this checks the pairing of closes and folders, not the race on the board where it has not.
  click(events, 1.7, "record");
  click(events, 2.7, "record");
  const SimRun r = run_in_process(dir, scenario(3.5, events), config);
  ASSERT_EQ(r.status, 0) << r.log;
  const auto t = takes(dir);
  ASSERT_EQ(t.size(), 2u) << r.log;
  for (const auto& take : t) {
    EXPECT_TRUE(fs::exists(take / kBrowserVideo)) << take;
    EXPECT_NE(r.log.find("take closed: " + take.string() + "\n"), std::string::npos) << r.log;
  }
}

TEST(BoxReviewVideo, BrowserVideoOffMakesNone) {
  const auto dir = scratch_dir();
  BoxConfig config;
  config.take.review_video = true;
  config.take.browser_video = false;
  const SimRun r = run_in_process(dir, scenario(2.5, one_take(0.5, 1.5)), config);
  ASSERT_EQ(r.status, 0) << r.log;
  const auto t = takes(dir);
  ASSERT_EQ(t.size(), 1u) << r.log;
  EXPECT_TRUE(fs::exists(t[0] / kReviewVideo));
  EXPECT_FALSE(fs::exists(t[0] / kBrowserVideo));
  EXPECT_EQ(r.log.find("review video"), std::string::npos) << r.log;
}

TEST(BoxReviewVideo, AClosedTakeWithoutItsMp4GetsOneAtTheNextStart) {
  if (test::kUnderEmulation) GTEST_SKIP() << test::kTooSlowUnderEmulation;
  const auto dir = scratch_dir();
  BoxConfig config;
  config.take.review_video = true;
  config.take.browser_video = false;  // as if the power went before the video was made
  ASSERT_EQ(run_in_process(dir, scenario(2.5, one_take(0.5, 1.5)), config).status, 0);
  const auto t = takes(dir);
  ASSERT_EQ(t.size(), 1u);
  write_text(t[0] / kBrowserVideoTemp, "left by an encode that was cut off");
  ASSERT_FALSE(fs::exists(t[0] / kBrowserVideo));

  config.take.browser_video = true;
  const SimRun r = run_in_process(dir, scenario(1.0, json::array()), config);  // no take this time
  ASSERT_EQ(r.status, 0) << r.log;
  EXPECT_EQ(frames_of(t[0] / kBrowserVideo), frames_of(t[0] / kReviewVideo));
  EXPECT_FALSE(fs::exists(t[0] / kBrowserVideoTemp));
  EXPECT_NE(r.log.find("review video ready: " + t[0].string()), std::string::npos) << r.log;
}

TEST(BoxReviewVideo, ASignalDoesNotWaitForTheVideoAndLeavesNoTemporary) {
  if (test::kUnderEmulation) GTEST_SKIP() << test::kTooSlowUnderEmulation;
  const auto dir = scratch_dir();
  BoxConfig config;
  config.take.review_video = true;
  // The take closes at 1.5 s; the signal comes 10 frames later, while its video may be made.
  const SimRun r =
      run_in_process(dir, scenario(30, one_take(0.5, 1.5)), config, [](std::int64_t frame) {
        if (frame == 55) Box::request_stop();
      });
  ASSERT_EQ(r.status, 0) << r.log;
  const auto t = takes(dir);
  ASSERT_EQ(t.size(), 1u) << r.log;
  EXPECT_TRUE(json::parse(read_text(t[0] / kTakeJson))["complete"].get<bool>());
  EXPECT_FALSE(fs::exists(t[0] / kBrowserVideoTemp)) << r.log;
  // Either it was made in the frames before the signal, or it is left for the next start.
  EXPECT_EQ(fs::exists(t[0] / kBrowserVideo),
            r.log.find("review video ready: ") != std::string::npos)
      << r.log;
}

TEST(BoxReviewVideo, BrowserVideoMustBeABoolean) {
  const auto c = parse_config(R"({"take": {"browser_video": "yes"}})", "box.conf");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().find("take.browser_video: must be true or false"), std::string::npos)
      << c.error();
  const auto on = parse_config("{}", "box.conf");
  ASSERT_TRUE(on.ok());
  EXPECT_TRUE(on->take.browser_video);
}

}  // namespace
}  // namespace mocap::firmware
