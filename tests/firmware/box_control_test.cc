// The hand-off between the frame loop and the web server: taps counted per button, whole status
// snapshots across threads, and the page's JSON of each state.
#include "mocap/firmware/box_control.h"

#include <cstdio>
#include <thread>

#include <gtest/gtest.h>

namespace mocap::firmware {
namespace {

using platform::Button;

TEST(BoxControl, CountsTapsPerButtonUntilTheLoopTakesThem) {
  BoxControl c;
  EXPECT_EQ(c.take_presses(Button::record), 0);
  c.press(Button::record);
  c.press(Button::mark);
  c.press(Button::mark);
  EXPECT_EQ(c.take_presses(Button::record), 1);
  EXPECT_EQ(c.take_presses(Button::mark), 2);
  EXPECT_EQ(c.take_presses(Button::mark), 0);
  c.press(Button::mark);
  EXPECT_EQ(c.take_presses(Button::mark), 1);
  EXPECT_EQ(c.take_presses(Button::record), 0);
}

TEST(BoxControl, TapsFromManyThreadsAreAllCounted) {
  BoxControl c;
  std::vector<std::thread> phones;
  for (int p = 0; p < 4; ++p)
    phones.emplace_back([&c] {
      for (int i = 0; i < 1000; ++i) c.press(Button::mark);
    });
  int taken = 0;
  for (int i = 0; i < 100; ++i) taken += c.take_presses(Button::mark);
  for (auto& t : phones) t.join();
  taken += c.take_presses(Button::mark);
  EXPECT_EQ(taken, 4000);
}

// Every field of a published status says the same number, so a torn copy would show.
BoxStatus numbered(std::int64_t i) {
  BoxStatus s;
  s.state = i % 2 ? BoxState::recording : BoxState::ready;
  s.recording_s = static_cast<double>(i);
  s.marks = i;
  s.published = i;
  std::snprintf(s.take.data(), s.take.size(), "take-%lld", static_cast<long long>(i));
  std::snprintf(s.fault_reason.data(), s.fault_reason.size(), "%lld", static_cast<long long>(i));
  return s;
}

TEST(BoxControl, AReaderAlwaysCopiesOneWholePublishedStatus) {
  BoxControl c;
  EXPECT_EQ(c.status().published, 0);  // nothing published yet: the defaults
  EXPECT_EQ(c.status().state, BoxState::starting);
  std::atomic<bool> done{false};
  int torn = 0, seen = 0;
  std::thread reader([&] {
    while (!done.load()) {
      const BoxStatus s = c.status();
      if (s.published == 0) continue;
      ++seen;
      const BoxStatus want = numbered(s.published);
      torn += s.marks != want.marks || s.recording_s != want.recording_s || s.state != want.state ||
              std::string(s.take.data()) != want.take.data() ||
              std::string(s.fault_reason.data()) != want.fault_reason.data();
    }
  });
  for (std::int64_t i = 1; i <= 20000; ++i) c.publish(numbered(i));
  c.publish(numbered(20001));  // the last one lands unless a copy is under way
  done.store(true);
  reader.join();
  EXPECT_EQ(torn, 0);
  EXPECT_GT(c.status().published, 0);
  (void)seen;
}

TEST(BoxControl, ThePagesJsonHasEachStatesFields) {
  BoxStatus s;
  s.state = BoxState::ready;
  s.marks = 0;
  nlohmann::json j = status_json(s);
  EXPECT_EQ(j["state"], "ready");
  EXPECT_EQ(j["marks"], 0);
  EXPECT_FALSE(j.contains("take"));
  EXPECT_FALSE(j.contains("recording_s"));
  EXPECT_FALSE(j.contains("fault"));

  s.state = BoxState::recording;
  s.recording_s = 12.5;
  s.marks = 3;
  std::snprintf(s.take.data(), s.take.size(), "take-20261224-180000");
  j = status_json(s);
  EXPECT_EQ(j["state"], "recording");
  EXPECT_EQ(j["take"], "take-20261224-180000");
  EXPECT_DOUBLE_EQ(j["recording_s"].get<double>(), 12.5);
  EXPECT_EQ(j["marks"], 3);

  s.state = BoxState::fault;
  s.fault = FaultCause::camera;
  std::snprintf(s.fault_reason.data(), s.fault_reason.size(), "camera lost: unplugged");
  j = status_json(s);
  EXPECT_EQ(j["fault"], "camera lost: unplugged");
  EXPECT_EQ(j["fault_cause"], "camera");
  EXPECT_FALSE(j.contains("take"));
}

}  // namespace
}  // namespace mocap::firmware
