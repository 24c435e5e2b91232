// What the three LEDs show, as a pure function of the box's state and recent events:
//   READY  fast blink (5 Hz): starting; solid: ready and the dancer is tracked; slow blink (1 Hz):
//          ready but no dancer in view; off: camera fault, shutting down.
//   REC    solid: recording; fast blink (5 Hz): calibrating (first second of a take) or
//          finishing (writing the take); a 150 ms gap: a MARK was added; a 150 ms flash while
//          not recording: MARK ignored.
//   FAULT  solid: camera lost or disk trouble (the take was stopped and kept); blinking (2 Hz)
//          for 2 s after dropped frames or while the camera is stalled.
// All off: the box has shut down (safe to unplug).
#pragma once

#include <array>
#include <climits>
#include <cstdint>

#include "mocap/firmware/state_machine.h"
#include "mocap/platform/gpio.h"

namespace mocap::firmware {

struct LedInputs {
  BoxState state = BoxState::starting;
  FaultCause fault = FaultCause::none;
  bool dancer_found = false;
  bool calibrating = false;
  // Each flash lasts up to its end time, from kLedFlashNs (kWarningNs) before it.
  std::int64_t mark_blink_until_ns = INT64_MIN / 2;
  std::int64_t ignored_blink_until_ns = INT64_MIN / 2;
  std::int64_t warning_until_ns = INT64_MIN / 2;  // dropped frames or a stalled camera
};

inline constexpr std::int64_t kLedFlashNs = 150'000'000;
inline constexpr std::int64_t kWarningNs = 2'000'000'000;

// LED states indexed by platform::Led.
std::array<bool, platform::kLedCount> led_pattern(const LedInputs& in, std::int64_t now_ns);

}  // namespace mocap::firmware
