// The camera interface: frames in preallocated slots, handed from the capture thread to the
// processing thread, timestamps and sequence numbers from the sensor, dropped frames counted.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "mocap/core/result.h"

namespace mocap::platform {

enum class PixelFormat : std::uint8_t {
  bgr24,   // one plane, 3 bytes per pixel, B G R
  yuv420,  // three planes: Y (full size), U and V (half width, half height)
};
std::string_view pixel_format_name(PixelFormat format);

// One captured frame, borrowed from the camera until release(). Plane pointers point into the
// camera's own (mapped, preallocated) memory: no copy is made.
struct FrameView {
  PixelFormat format = PixelFormat::bgr24;
  int width = 0;
  int height = 0;
  std::array<const std::uint8_t*, 3> planes{};
  std::array<int, 3> strides{};   // bytes per row of each plane
  std::int64_t sequence = 0;      // the camera's frame counter; a gap means dropped frames
  std::int64_t timestamp_ns = 0;  // sensor timestamp, CLOCK_MONOTONIC
  int slot = -1;                  // the preallocated buffer it lives in
};

enum class FrameWait : std::uint8_t {
  frame,    // `out` holds a frame; give it back with release()
  timeout,  // nothing within the timeout (a stalled camera looks like this)
  lost,     // the camera is gone (unplugged, failed); error() says why
};

struct CameraStats {
  std::int64_t delivered = 0;  // frames handed to the processing thread
  std::int64_t dropped = 0;    // frames the sensor produced that never reached it
};

class Camera {
 public:
  virtual ~Camera() = default;
  // Starts capturing. Errors name the camera and what failed.
  virtual Status start() = 0;
  virtual void stop() = 0;
  // After a loss: lets go of the camera, opens it again and starts it (the box tries this every
  // camera.retry_interval_s). Errors as start(). May allocate (not in the frame loop's steady
  // state).
  virtual Status reopen() {
    stop();
    return start();
  }
  // Waits up to `timeout_ns` for the next frame. Called from the processing thread only;
  // allocates nothing.
  virtual FrameWait next_frame(FrameView& out, std::int64_t timeout_ns) = 0;
  // Gives a frame's slot back to the camera (requeues its buffer). Allocates nothing.
  virtual void release(const FrameView& frame) = 0;
  virtual CameraStats stats() const = 0;
  // Why the camera was lost, or "".
  virtual std::string error() const = 0;
  // Name for logs and take.json ("libcamera:/base/soc/i2c0mux/...", "sim", "file:x.avi").
  virtual std::string name() const = 0;
};

}  // namespace mocap::platform
