// Steady and simulated clocks.
#include "mocap/platform/clock.h"

#include <atomic>
#include <chrono>

namespace mocap::platform {

std::int64_t SteadyClock::now_ns() const {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::int64_t SimClock::now_ns() const {
  return std::atomic_ref<const std::int64_t>(now_).load(std::memory_order_acquire);
}

void SimClock::advance_to(std::int64_t t_ns) {
  if (t_ns > now_) std::atomic_ref<std::int64_t>(now_).store(t_ns, std::memory_order_release);
}

}  // namespace mocap::platform
