// Steady and simulated clocks.
#include "mocap/platform/clock.h"

#include <atomic>
#include <chrono>
#include <thread>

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
  if (paced_ && t_ns > now_)
    std::this_thread::sleep_until(std::chrono::steady_clock::time_point(
        std::chrono::nanoseconds(t_ns + steady_minus_sim_ns_)));
  if (t_ns > now_) std::atomic_ref<std::int64_t>(now_).store(t_ns, std::memory_order_release);
}

std::int64_t SimClock::wall_ns() const {
  return paced_ ? SteadyClock().now_ns() - steady_minus_sim_ns_ : now_ns();
}

void SimClock::pace_with_steady_clock() {
  steady_minus_sim_ns_ = SteadyClock().now_ns() - now_;
  paced_ = true;
}

}  // namespace mocap::platform
