// The camera hand-off queue: bounded, never blocks the producer, FIFO, works across threads.
#include "mocap/platform/slot_queue.h"

#include <thread>

#include <gtest/gtest.h>

namespace mocap::platform {
namespace {

TEST(SlotQueue, RefusesWhenFullInsteadOfBlocking) {
  SlotQueue q(3);
  EXPECT_TRUE(q.try_push(0));
  EXPECT_TRUE(q.try_push(1));
  EXPECT_TRUE(q.try_push(2));
  EXPECT_FALSE(q.try_push(3));
  int s = -1;
  ASSERT_TRUE(q.pop(s, 0));
  EXPECT_EQ(s, 0);
  EXPECT_TRUE(q.try_push(3));
  EXPECT_EQ(q.size(), 3);
}

TEST(SlotQueue, PopTimesOutWhenEmpty) {
  SlotQueue q(2);
  int s = -1;
  EXPECT_FALSE(q.pop(s, 1'000'000));
}

TEST(SlotQueue, DeliversEverySlotInOrderAcrossThreads) {
  SlotQueue q(4);
  constexpr int kItems = 3000;
  std::thread producer([&] {
    for (int i = 0; i < kItems;)
      if (q.try_push(i)) ++i;
  });
  int expected = 0;
  while (expected < kItems) {
    int s = -1;
    if (q.pop(s, 100'000'000)) {
      ASSERT_EQ(s, expected);
      ++expected;
    }
  }
  producer.join();
  EXPECT_EQ(q.size(), 0);
}

}  // namespace
}  // namespace mocap::platform
