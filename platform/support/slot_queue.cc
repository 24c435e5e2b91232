// Bounded SPSC queue of slot indices (see slot_queue.h).
#include "mocap/platform/slot_queue.h"

#include <chrono>

namespace mocap::platform {

SlotQueue::SlotQueue(int capacity) : ring_(static_cast<std::size_t>(capacity > 0 ? capacity : 1)) {}

bool SlotQueue::try_push(int slot) {
  const std::uint32_t tail = tail_.load(std::memory_order_relaxed);
  const std::uint32_t head = head_.load(std::memory_order_acquire);
  if (tail - head >= ring_.size()) return false;
  ring_[tail % ring_.size()] = slot;
  tail_.store(tail + 1, std::memory_order_release);
  items_.release();  // never blocks
  return true;
}

bool SlotQueue::pop(int& slot, std::int64_t timeout_ns) {
  if (!items_.try_acquire_for(std::chrono::nanoseconds(timeout_ns > 0 ? timeout_ns : 0)))
    return false;
  const std::uint32_t head = head_.load(std::memory_order_relaxed);
  slot = ring_[head % ring_.size()];
  head_.store(head + 1, std::memory_order_release);
  return true;
}

int SlotQueue::size() const {
  return static_cast<int>(tail_.load(std::memory_order_acquire) -
                          head_.load(std::memory_order_acquire));
}

}  // namespace mocap::platform
