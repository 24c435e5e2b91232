// Time for the box: the steady (monotonic) clock on the board, a simulated one in tests. Times are
// nanoseconds; the camera's and the GPIO's timestamps are on the same (CLOCK_MONOTONIC) timebase.
#pragma once

#include <cstdint>

namespace mocap::platform {

inline constexpr std::int64_t kNsPerSecond = 1'000'000'000;
inline constexpr std::int64_t kNsPerMs = 1'000'000;

class Clock {
 public:
  virtual ~Clock() = default;
  // Nanoseconds since an arbitrary start, never decreasing. Thread-safe; allocates nothing.
  virtual std::int64_t now_ns() const = 0;
};

// CLOCK_MONOTONIC through std::chrono::steady_clock.
class SteadyClock final : public Clock {
 public:
  std::int64_t now_ns() const override;
};

// Time moves only when the simulation moves it, so that a scenario runs as fast as the host can
// and gives the same result every run. Owned by one thread (the sim camera advances it); reads
// from other threads are atomic.
class SimClock final : public Clock {
 public:
  std::int64_t now_ns() const override;
  // Moves time forward to `t_ns`; earlier times are ignored (time never goes back). Paced: first
  // sleeps until the steady clock has moved as far since pace_with_steady_clock() (never ahead
  // of the wall clock; behind it when the caller is slower than real time).
  void advance_to(std::int64_t t_ns);
  // From now on simulated time follows the steady clock (a scenario played in real time).
  void pace_with_steady_clock();
  bool paced() const { return paced_; }
  // Paced: the simulated time the wall clock has reached (ahead of now_ns() when the caller is
  // behind real time). Unpaced: now_ns().
  std::int64_t wall_ns() const;

 private:
  std::int64_t now_ = 0;
  bool paced_ = false;
  std::int64_t steady_minus_sim_ns_ = 0;  // paced: the steady time of simulated time 0
};

inline double seconds(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }
inline std::int64_t to_ns(double s) {
  return static_cast<std::int64_t>(s * 1e9 + (s >= 0 ? 0.5 : -0.5));
}

}  // namespace mocap::platform
