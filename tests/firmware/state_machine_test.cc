// The state table, row by row.
#include "mocap/firmware/state_machine.h"

#include <gtest/gtest.h>

namespace mocap::firmware {
namespace {

constexpr std::int64_t kS = 1'000'000'000;

BoxStateMachine ready_box() {
  BoxStateMachine m(3 * kS);
  m.camera_started();
  return m;
}

TEST(BoxStateMachine, StartsAndFaultsWithoutACamera) {
  BoxStateMachine ok(3 * kS);
  EXPECT_EQ(ok.state(), BoxState::starting);
  ok.camera_started();
  EXPECT_EQ(ok.state(), BoxState::ready);
  BoxStateMachine none(3 * kS);
  none.camera_lost();
  EXPECT_EQ(none.state(), BoxState::fault);
  EXPECT_EQ(none.fault(), FaultCause::camera);
  EXPECT_EQ(none.record_pressed(0), Action::ignore_press);  // nothing to record
}

TEST(BoxStateMachine, RecordTogglesTakesAndMarkOnlyMarksWhileRecording) {
  auto m = ready_box();
  EXPECT_EQ(m.mark_pressed(0), Action::ignore_press);
  EXPECT_EQ(m.record_pressed(1), Action::start_take);
  EXPECT_EQ(m.state(), BoxState::recording);
  m.record_released(2);
  EXPECT_EQ(m.mark_pressed(3), Action::add_mark);
  EXPECT_EQ(m.record_pressed(4), Action::stop_take);
  EXPECT_EQ(m.state(), BoxState::finishing);
  m.record_released(5);
  EXPECT_EQ(m.mark_pressed(6), Action::ignore_press);
  EXPECT_EQ(m.record_pressed(7), Action::start_take);  // the next take while the last one closes
  m.record_released(8);
  EXPECT_EQ(m.record_pressed(9), Action::stop_take);
  m.take_closed();
  EXPECT_EQ(m.state(), BoxState::ready);
}

TEST(BoxStateMachine, HoldingRecordForThreeSecondsShutsDown) {
  auto m = ready_box();
  EXPECT_EQ(m.record_pressed(0), Action::start_take);
  EXPECT_EQ(m.tick(3 * kS - 1), Action::none);
  EXPECT_EQ(m.tick(3 * kS), Action::stop_take);  // the take is finished first
  EXPECT_EQ(m.state(), BoxState::shutting_down);
  auto idle = ready_box();
  idle.record_pressed(0);
  idle.record_released(kS);  // a short press does not shut down
  EXPECT_EQ(idle.tick(10 * kS), Action::none);
}

TEST(BoxStateMachine, CameraLossAndDiskErrorStopTheTake) {
  auto m = ready_box();
  m.record_pressed(0);
  EXPECT_EQ(m.camera_lost(), Action::stop_take);
  EXPECT_EQ(m.state(), BoxState::fault);
  auto d = ready_box();
  d.record_pressed(0);
  EXPECT_EQ(d.disk_error(), Action::stop_take);
  EXPECT_EQ(d.fault(), FaultCause::disk);
  d.record_released(1);
  EXPECT_EQ(d.record_pressed(2), Action::start_take);  // retry: space may have been freed
}

TEST(BoxStateMachine, SignalFinishesTheTake) {
  auto m = ready_box();
  m.record_pressed(0);
  EXPECT_EQ(m.shutdown_requested(), Action::stop_take);
  EXPECT_EQ(m.shutdown_requested(), Action::none);
  auto idle = ready_box();
  EXPECT_EQ(idle.shutdown_requested(), Action::shutdown);
}

}  // namespace
}  // namespace mocap::firmware
