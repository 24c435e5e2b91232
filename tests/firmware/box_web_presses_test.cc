// RECORD and MARK from the web side (BoxControl) drive the box as its buttons do: a tap starts a
// take, another stops it (never a shutdown hold, however long between them), a MARK lands in
// markers.csv, and the published state follows.
#include <gtest/gtest.h>

#include "box_test_support.h"
#include "mocap/firmware/box_control.h"
#include "mocap/firmware/sim_box.h"

namespace mocap::firmware {
namespace {

using namespace testing;
using nlohmann::json;

struct WebPressRun {
  std::vector<std::string> log;
  BoxStatus while_recording;
  BoxStatus after;
};

// Taps at the given frames (after that frame is processed, as a web thread would between two).
WebPressRun run_with_taps(const std::filesystem::path& dir,
                          std::vector<std::pair<std::int64_t, platform::Button>> taps,
                          std::int64_t look_at_frame, double duration = 8) {
  write_text(dir / "s.json", scenario(duration, json::array()).dump());
  BoxConfig config;
  config.take.review_video = false;
  config.web.enabled = false;  // the control alone; the server has tests of its own
  BoxControl control;
  SimRunOptions o;
  o.scenario_path = (dir / "s.json").string();
  o.out_dir = (dir / "takes").string();
  o.control = &control;
  WebPressRun run;
  o.hooks.log = [&run](const char* line) { run.log.emplace_back(line); };
  o.hooks.after_frame = [&](std::int64_t frame) {
    for (const auto& [at, button] : taps)
      if (frame == at) control.press(button);
    if (frame == look_at_frame) run.while_recording = control.status();
  };
  EXPECT_EQ(run_sim_box(config, o), 0);
  run.after = control.status();
  return run;
}

bool logged(const WebPressRun& run, const std::string& text) {
  return std::any_of(run.log.begin(), run.log.end(),
                     [&](const std::string& l) { return l.find(text) != std::string::npos; });
}

std::size_t first_line_with(const WebPressRun& run, const std::string& text) {
  for (std::size_t i = 0; i < run.log.size(); ++i)
    if (run.log[i].find(text) != std::string::npos) return i;
  return run.log.size();
}

TEST(BoxWebPresses, ATapStartsATakeAnotherStopsItAndAMarkLandsInMarkersCsv) {
  const auto dir = scratch_dir();
  // 30 fps: taps after frames 15 and 120 (3.5 s apart, longer than the 3 s hold-to-shutdown), a
  // MARK after frame 45.
  const auto run = run_with_taps(dir,
                                 {{15, platform::Button::record},
                                  {45, platform::Button::mark},
                                  {120, platform::Button::record}},
                                 60, 4.5);
  const auto t = takes(dir);
  ASSERT_EQ(t.size(), 1u);
  const json j = take_json(t[0]);
  EXPECT_TRUE(j["complete"].get<bool>());
  EXPECT_EQ(j["stop_reason"], "web_record");  // not a shutdown, nor the scenario's end
  // The taps are taken at the next loop, with the next frame: frames 15..119 of the run.
  EXPECT_EQ(j["frames"], 105);
  ASSERT_EQ(j["markers"].size(), 1u);
  EXPECT_EQ(j["markers"][0]["frame"], 30);  // run frame 45, the take's 30th
  EXPECT_NE(read_text(t[0] / "markers.csv").find("\n30,"), std::string::npos);
  EXPECT_TRUE(logged(run, "web: record pressed"));
  EXPECT_TRUE(logged(run, "web: mark pressed"));
  EXPECT_TRUE(logged(run, "mark 1"));
  // No hold-to-shutdown: the box shuts down only when the scenario ends.
  EXPECT_EQ(first_line_with(run, "shutting"), first_line_with(run, "scenario over") + 1);

  // What the page saw while run frame 59 was processed: published after frame 58.
  const BoxStatus& r = run.while_recording;
  EXPECT_EQ(r.state, BoxState::recording);
  EXPECT_TRUE(r.recording);
  EXPECT_EQ(std::string(r.take.data()), t[0].filename().string());
  EXPECT_EQ(r.marks, 1);
  EXPECT_NEAR(r.recording_s, 43.0 / 30, 0.5 / 30);
  // At the end: shutting down, nothing recording.
  EXPECT_EQ(run.after.state, BoxState::shutting_down);
  EXPECT_FALSE(run.after.recording);
  EXPECT_GT(run.after.published, 130);  // every loop publishes
}

TEST(BoxWebPresses, ManyRecordTapsInOneLoopCountAsOne) {
  const auto dir = scratch_dir();
  const auto run =
      run_with_taps(dir, {{30, platform::Button::record}, {30, platform::Button::record}}, 60, 3);
  const auto t = takes(dir);
  ASSERT_EQ(t.size(), 1u);  // two taps between two frames: one take started, not started+stopped
  EXPECT_EQ(take_json(t[0])["stop_reason"], "scenario_end");
  EXPECT_TRUE(logged(run, "web: record pressed (2 taps at once: one counts)"));
}

TEST(BoxWebPresses, ATapWhileTheBoxIsStartingStartsNothingLater) {
  const auto dir = scratch_dir();
  write_text(dir / "s.json", scenario(1, json::array()).dump());
  BoxConfig config;
  config.take.review_video = false;
  config.web.enabled = false;
  BoxControl control;
  SimRunOptions o;
  o.scenario_path = (dir / "s.json").string();
  o.out_dir = (dir / "takes").string();
  o.control = &control;
  o.hooks.log = [](const char*) {};
  o.before_run = [&control](Box&) { control.press(platform::Button::record); };  // loading
  ASSERT_EQ(run_sim_box(config, o), 0);
  EXPECT_TRUE(takes(dir).empty());
}

TEST(BoxWebPresses, AMarkWhileReadyIsIgnoredAsTheButtonsIs) {
  const auto dir = scratch_dir();
  const auto run = run_with_taps(dir, {{30, platform::Button::mark}}, 60, 2);
  EXPECT_TRUE(takes(dir).empty());
  EXPECT_TRUE(logged(run, "mark ignored (not recording)"));
  EXPECT_EQ(run.while_recording.state, BoxState::ready);
}

}  // namespace
}  // namespace mocap::firmware
