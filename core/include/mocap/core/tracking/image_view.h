// A borrowed camera frame: format, size, strides and plane pointers. The tracker reads frames in
// the camera's own layout (packed BGR/RGB or planar YUV420), so no frame is ever converted or
// copied whole.
#pragma once

#include <cstdint>
#include <string_view>

#include "mocap/core/result.h"

namespace mocap::tracking {

enum class PixelFormat : std::uint8_t {
  bgr,   // packed 8-bit B, G, R (OpenCV's default)
  rgb,   // packed 8-bit R, G, B
  i420,  // planar YUV 4:2:0: full-size Y, then half-size U (Cb) and V (Cr); BT.601 full range
};
std::string_view format_name(PixelFormat format);

struct ImageView {
  PixelFormat format = PixelFormat::bgr;
  int width = 0;
  int height = 0;
  // Packed formats use plane 0 only; I420 uses Y, U, V. Strides are in bytes.
  const std::uint8_t* planes[3] = {nullptr, nullptr, nullptr};
  int strides[3] = {0, 0, 0};
};

// A packed BGR or RGB frame (stride 0 means tightly packed).
ImageView packed_view(PixelFormat format, const std::uint8_t* data, int width, int height,
                      int stride = 0);
// An I420 frame in one buffer: Y (width x height), then U and V (width/2 x height/2), tightly
// packed, as cv::cvtColor(..., COLOR_BGR2YUV_I420) and most cameras write it.
ImageView i420_view(const std::uint8_t* data, int width, int height);

// Checks a frame against the size the tracker was set up for: null planes, wrong size, odd size,
// strides too small, unknown format all give an error naming what is wrong.
Status check_view(const ImageView& view, int expected_width, int expected_height);

}  // namespace mocap::tracking
