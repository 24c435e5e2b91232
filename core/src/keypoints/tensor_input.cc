// A frame's region sampled into a network's input tensor (see tensor_input.h).
#include "mocap/core/keypoints/tensor_input.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace mocap::keypoints {
namespace {

using tracking::ImageView;
using tracking::PixelFormat;

// A point's bilinear taps on a plane (pixel centres at i + 0.5): the top-left tap and the
// weights of (x0, y0), (x0 + 1, y0), (x0, y0 + 1), (x0 + 1, y0 + 1).
struct Taps {
  int x0, y0;
  float w[4];
};

inline Taps taps(float cx, float cy) {
  const float x = cx - 0.5f, y = cy - 0.5f;
  const float fx = std::floor(x), fy = std::floor(y);  // x, y >= 0 inside the frame: floor is cheap
  const float ax = x - fx, ay = y - fy;
  return {static_cast<int>(fx),
          static_cast<int>(fy),
          {(1 - ax) * (1 - ay), ax * (1 - ay), (1 - ax) * ay, ax * ay}};
}

// Near the frame's edge: each tap read on its own, those outside the frame black (weight 0).
inline float edge_tap(const std::uint8_t* plane, int stride, int channels, int width, int height,
                      int x, int y, int c) {
  if (x < 0 || y < 0 || x >= width || y >= height) return 0.0f;
  return plane[static_cast<std::ptrdiff_t>(y) * stride + static_cast<std::ptrdiff_t>(x) * channels +
               c];
}

inline float edge_sample(const std::uint8_t* plane, int stride, int channels, int width, int height,
                         const Taps& t, int c, float* weight) {
  float acc = 0, w = 0;
  for (int k = 0; k < 4; ++k) {
    const int x = t.x0 + (k & 1), y = t.y0 + (k >> 1);
    if (x < 0 || y < 0 || x >= width || y >= height) continue;
    acc += t.w[k] * edge_tap(plane, stride, channels, width, height, x, y, c);
    w += t.w[k];
  }
  if (weight) *weight = w;
  return acc;
}

// Packed 8-bit pixels, 3 channels; R, B: where red and blue go. Inside: every tap in the frame.
template <int R, int B, bool Inside>
inline void sample_packed(const ImageView& v, const Taps& t, float rgb[3]) {
  if constexpr (!Inside) {
    for (int c = 0; c < 3; ++c)
      rgb[c == 0 ? R : (c == 2 ? B : 1)] =
          edge_sample(v.planes[0], v.strides[0], 3, v.width, v.height, t, c, nullptr);
    return;
  }
  const std::uint8_t* p = v.planes[0] + static_cast<std::ptrdiff_t>(t.y0) * v.strides[0] + 3 * t.x0;
  const std::uint8_t* q = p + v.strides[0];
  for (int c = 0; c < 3; ++c)
    rgb[c == 0 ? R : (c == 2 ? B : 1)] =
        t.w[0] * p[c] + t.w[1] * p[3 + c] + t.w[2] * q[c] + t.w[3] * q[3 + c];
}

// I420: luma bilinear; chroma (half size) from its nearest sample, which the network does not
// need finer. BT.601 full range, as the tracker reads I420 (cell_masks.h).
template <bool Inside>
inline void sample_i420(const ImageView& v, const Taps& t, float cx, float cy, float rgb[3]) {
  float wsum = 1, y;
  if constexpr (Inside) {
    const std::uint8_t* p = v.planes[0] + static_cast<std::ptrdiff_t>(t.y0) * v.strides[0] + t.x0;
    const std::uint8_t* q = p + v.strides[0];
    y = t.w[0] * p[0] + t.w[1] * p[1] + t.w[2] * q[0] + t.w[3] * q[1];
  } else {
    y = edge_sample(v.planes[0], v.strides[0], 1, v.width, v.height, t, 0, &wsum);
  }
  const int ux = std::clamp(static_cast<int>(0.5f * cx), 0, v.width / 2 - 1);
  const int uy = std::clamp(static_cast<int>(0.5f * cy), 0, v.height / 2 - 1);
  // Chroma is centred on 128 where the image is; beyond the frame everything fades to black.
  const float u = wsum * (static_cast<float>(v.planes[1][uy * v.strides[1] + ux]) - 128.0f);
  const float vv = wsum * (static_cast<float>(v.planes[2][uy * v.strides[2] + ux]) - 128.0f);
  const float top = 255.0f * wsum;
  rgb[0] = std::clamp(y + 1.402f * vv, 0.0f, top);
  rgb[1] = std::clamp(y - 0.344136f * u - 0.714136f * vv, 0.0f, top);
  rgb[2] = std::clamp(y + 1.772f * u, 0.0f, top);
}

template <PixelFormat F, bool Inside>
inline void sample(const ImageView& image, float x, float y, float rgb[3]) {
  const Taps t = taps(x, y);
  if constexpr (F == PixelFormat::i420)
    sample_i420<Inside>(image, t, x, y, rgb);
  else if constexpr (F == PixelFormat::bgr)
    sample_packed<2, 0, Inside>(image, t, rgb);
  else
    sample_packed<0, 2, Inside>(image, t, rgb);
}

template <PixelFormat F>
void fill(const ImageView& image, const Eigen::Vector2f& origin, const Eigen::Vector2f& dx,
          const Eigen::Vector2f& dy, int n, ValueRange range, float* out) {
  const float scale = (range.hi - range.lo) / 255.0f;
  // A sample's four taps are all in the frame when its centre is at least half a pixel inside.
  const float x_max = static_cast<float>(image.width) - 0.5f,
              y_max = static_cast<float>(image.height) - 0.5f;
  for (int j = 0; j < n; ++j) {
    Eigen::Vector2f p = origin + (static_cast<float>(j) + 0.5f) * dy + 0.5f * dx;
    for (int i = 0; i < n; ++i, p += dx, out += 3) {
      float rgb[3];
      if (p.x() >= 0.5f && p.y() >= 0.5f && p.x() < x_max && p.y() < y_max)
        sample<F, true>(image, p.x(), p.y(), rgb);
      else
        sample<F, false>(image, p.x(), p.y(), rgb);
      out[0] = range.lo + scale * rgb[0];
      out[1] = range.lo + scale * rgb[1];
      out[2] = range.lo + scale * rgb[2];
    }
  }
}

}  // namespace

void region_to_tensor(const ImageView& image, const Region& region, int n, ValueRange range,
                      float* out) {
  // Tensor pixel (i, j)'s centre maps to image point origin + (i + 1/2) dx + (j + 1/2) dy.
  const Eigen::Rotation2Df rot(region.rotation);
  const float step = region.size / static_cast<float>(n);
  const Eigen::Vector2f dx = rot * Eigen::Vector2f(step, 0), dy = rot * Eigen::Vector2f(0, step);
  const Eigen::Vector2f origin = region.centre - 0.5f * static_cast<float>(n) * (dx + dy);
  switch (image.format) {
    case PixelFormat::bgr: return fill<PixelFormat::bgr>(image, origin, dx, dy, n, range, out);
    case PixelFormat::rgb: return fill<PixelFormat::rgb>(image, origin, dx, dy, n, range, out);
    case PixelFormat::i420: return fill<PixelFormat::i420>(image, origin, dx, dy, n, range, out);
  }
}

}  // namespace mocap::keypoints
