// Scripted buttons and recorded LEDs in simulated time.
#include "mocap/platform/sim_gpio.h"

#include <algorithm>

namespace mocap::platform {

SimGpio::SimGpio(const Clock& clock, std::vector<ButtonEdge> script, std::size_t log_capacity,
                 std::function<void(const LedChange&)> on_led)
    : clock_(clock), script_(std::move(script)), on_led_(std::move(on_led)) {
  std::stable_sort(script_.begin(), script_.end(),
                   [](const ButtonEdge& a, const ButtonEdge& b) { return a.t_ns < b.t_ns; });
  log_.reserve(log_capacity);
}

Result<int> SimGpio::read_edges(std::span<ButtonEdge> out) {
  const std::int64_t now = clock_.now_ns();
  int n = 0;
  while (next_ < script_.size() && script_[next_].t_ns <= now &&
         static_cast<std::size_t>(n) < out.size())
    out[static_cast<std::size_t>(n++)] = script_[next_++];
  return n;
}

Status SimGpio::set_led(Led led, bool on) {
  bool& state = state_[static_cast<int>(led)];
  if (state == on) return Ok{};
  state = on;
  const LedChange change{led, on, clock_.now_ns()};
  if (log_.size() < log_.capacity())
    log_.push_back(change);
  else
    ++dropped_log_;
  if (on_led_) on_led_(change);
  return Ok{};
}

}  // namespace mocap::platform
