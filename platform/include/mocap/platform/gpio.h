// Buttons and LEDs: the RECORD and MARK buttons as edge events, the READY, REC and FAULT LEDs as
// outputs.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "mocap/core/result.h"

namespace mocap::platform {

enum class Button : std::uint8_t { record, mark };
inline constexpr int kButtonCount = 2;
enum class Led : std::uint8_t { ready, rec, fault };
inline constexpr int kLedCount = 3;
std::string_view button_name(Button b);
std::string_view led_name(Led led);

// One raw edge as the line saw it (bouncing included): pressed = the contact closed.
struct ButtonEdge {
  Button button = Button::record;
  bool pressed = false;
  std::int64_t t_ns = 0;  // CLOCK_MONOTONIC
};

class Gpio {
 public:
  virtual ~Gpio() = default;
  // Copies the edges that have arrived since the last call (at most out.size(), oldest first)
  // without waiting. Returns how many. Allocates nothing on success.
  virtual Result<int> read_edges(std::span<ButtonEdge> out) = 0;
  // Switches an LED. Allocates nothing on success.
  virtual Status set_led(Led led, bool on) = 0;
  virtual std::string name() const = 0;
};

}  // namespace mocap::platform
