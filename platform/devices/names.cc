// Names of pixel formats, buttons and LEDs, as logs and config files spell them.
#include "mocap/platform/camera.h"
#include "mocap/platform/gpio.h"

namespace mocap::platform {

std::string_view pixel_format_name(PixelFormat format) {
  switch (format) {
    case PixelFormat::bgr24: return "BGR888";
    case PixelFormat::yuv420: return "YUV420";
  }
  return "?";
}

std::string_view button_name(Button b) { return b == Button::record ? "record" : "mark"; }

std::string_view led_name(Led led) {
  switch (led) {
    case Led::ready: return "READY";
    case Led::rec: return "REC";
    case Led::fault: return "FAULT";
  }
  return "?";
}

}  // namespace mocap::platform
