// Borrowed camera frames: views of packed and I420 buffers, and their checks (see image_view.h).
#include "mocap/core/tracking/image_view.h"

#include <string>

namespace mocap::tracking {

std::string_view format_name(PixelFormat format) {
  switch (format) {
    case PixelFormat::bgr: return "bgr";
    case PixelFormat::rgb: return "rgb";
    case PixelFormat::i420: return "i420";
  }
  return "unknown";
}

ImageView packed_view(PixelFormat format, const std::uint8_t* data, int width, int height,
                      int stride) {
  ImageView v;
  v.format = format;
  v.width = width;
  v.height = height;
  v.planes[0] = data;
  v.strides[0] = stride > 0 ? stride : 3 * width;
  return v;
}

ImageView i420_view(const std::uint8_t* data, int width, int height) {
  ImageView v;
  v.format = PixelFormat::i420;
  v.width = width;
  v.height = height;
  v.planes[0] = data;
  v.strides[0] = width;
  if (data != nullptr) {
    v.planes[1] = data + static_cast<std::ptrdiff_t>(width) * height;
    v.planes[2] = v.planes[1] + static_cast<std::ptrdiff_t>(width / 2) * (height / 2);
  }
  v.strides[1] = v.strides[2] = width / 2;
  return v;
}

Status check_view(const ImageView& view, int expected_width, int expected_height) {
  const auto size = [](int w, int h) { return std::to_string(w) + "x" + std::to_string(h); };
  if (view.width <= 0 || view.height <= 0 || view.planes[0] == nullptr)
    return Error{"frame: empty (no pixels)"};
  if (view.width != expected_width || view.height != expected_height)
    return Error{"frame: size " + size(view.width, view.height) + ", the tracker was set up for " +
                 size(expected_width, expected_height)};
  switch (view.format) {
    case PixelFormat::bgr:
    case PixelFormat::rgb:
      if (view.strides[0] < 3 * view.width)
        return Error{"frame: row stride " + std::to_string(view.strides[0]) +
                     " bytes is less than 3 x width"};
      return Ok{};
    case PixelFormat::i420:
      if (view.planes[1] == nullptr || view.planes[2] == nullptr)
        return Error{"frame: I420 without its U or V plane"};
      if (view.strides[0] < view.width || view.strides[1] < view.width / 2 ||
          view.strides[2] < view.width / 2)
        return Error{"frame: I420 plane stride less than the plane's width"};
      return Ok{};
  }
  return Error{"frame: unsupported pixel format " + std::to_string(static_cast<int>(view.format))};
}

}  // namespace mocap::tracking
