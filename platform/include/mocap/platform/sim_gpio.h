// Simulated buttons and LEDs: plays a script of button edges as simulated time passes and records
// every LED change with its time, for tests and `mocapbox --platform sim`.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "mocap/platform/clock.h"
#include "mocap/platform/gpio.h"

namespace mocap::platform {

struct LedChange {
  Led led = Led::ready;
  bool on = false;
  std::int64_t t_ns = 0;
};

class SimGpio final : public Gpio {
 public:
  // `script`: raw edges in any order (sorted here). LED changes are kept up to `log_capacity`;
  // later ones are counted in dropped_log_entries() (never silently lost). `on_led` (optional)
  // is called on every change, on the caller's thread. Allocates here only.
  SimGpio(const Clock& clock, std::vector<ButtonEdge> script, std::size_t log_capacity,
          std::function<void(const LedChange&)> on_led = {});

  // The scripted edges with t <= clock.now_ns() that were not read yet.
  Result<int> read_edges(std::span<ButtonEdge> out) override;
  // Records the change (only real changes: setting an LED to its current state is not one).
  Status set_led(Led led, bool on) override;
  std::string name() const override { return "sim"; }

  const std::vector<LedChange>& led_log() const { return log_; }
  std::int64_t dropped_log_entries() const { return dropped_log_; }
  bool led(Led l) const { return state_[static_cast<int>(l)]; }

 private:
  const Clock& clock_;
  std::vector<ButtonEdge> script_;
  std::size_t next_ = 0;
  std::vector<LedChange> log_;
  std::int64_t dropped_log_ = 0;
  bool state_[kLedCount] = {};
  std::function<void(const LedChange&)> on_led_;
};

}  // namespace mocap::platform
