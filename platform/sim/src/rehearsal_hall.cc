// The rehearsal hall: warm plaster wall, skirting board, and honey-coloured floor boards seen in
// perspective, with grain. Procedural, so nothing is shipped but the seed.
#include "rehearsal_hall.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "hash.h"

namespace mocap::sim::detail {

namespace {
// Uniform in [-1, 1] for an integer lattice point.
double lattice(std::uint64_t seed, std::int64_t i, std::int64_t j) {
  const std::uint64_t h = mix(seed ^ mix(static_cast<std::uint64_t>(i) * 0x632be59bd9b4e019ULL ^
                                         static_cast<std::uint64_t>(j)));
  return 2 * unit_interval(h) - 1;
}
// Smooth value noise in [-1, 1], cells of `cell` pixels.
double value_noise(std::uint64_t seed, double x, double y, double cell) {
  const double fx = x / cell, fy = y / cell;
  const auto ix = static_cast<std::int64_t>(std::floor(fx));
  const auto iy = static_cast<std::int64_t>(std::floor(fy));
  double tx = fx - static_cast<double>(ix), ty = fy - static_cast<double>(iy);
  tx = tx * tx * (3 - 2 * tx);
  ty = ty * ty * (3 - 2 * ty);
  const double a = lattice(seed, ix, iy), b = lattice(seed, ix + 1, iy);
  const double c = lattice(seed, ix, iy + 1), d = lattice(seed, ix + 1, iy + 1);
  return (a + (b - a) * tx) * (1 - ty) + (c + (d - c) * tx) * ty;
}
cv::Vec3b scaled(const cv::Vec3b& c, double f, double add = 0) {
  cv::Vec3b out;
  for (int k = 0; k < 3; ++k) out[k] = cv::saturate_cast<std::uint8_t>(c[k] * f + add);
  return out;
}
}  // namespace

cv::Mat paint_rehearsal_hall(int width, int height, const Appearance& look) {
  cv::Mat img(height, width, CV_8UC3);
  const std::uint64_t seed = mix(look.background_seed);
  const double w = width, h = height;
  // The wall meets the floor 70% of the way down; the camera looks level, so the boards, which
  // run away from the camera, converge on the horizon at mid-height.
  const int floor_row = static_cast<int>(std::lround(0.70 * h));
  const int skirting = std::max(2, static_cast<int>(std::lround(0.022 * h)));
  const double vx = 0.5 * w, vy = 0.5 * h;
  const double board_ds = 0.27;  // board width in px per px below the horizon
  for (int row = 0; row < height; ++row) {
    auto* px = img.ptr<cv::Vec3b>(row);
    for (int col = 0; col < width; ++col) {
      const double x = col, y = row;
      if (!look.textured_background) {
        px[col] = row < floor_row ? look.wall : look.floor;
        continue;
      }
      if (row < floor_row - skirting) {
        // Plaster: mottling at two scales, lit a little more towards the middle of the wall.
        const double mottle = 7 * value_noise(seed, x, y, 0.08 * h) +
                              3 * value_noise(seed + 1, x, y, 0.02 * h) +
                              1.5 * value_noise(seed + 2, x, y, 3.0);
        const double light = 0.9 + 0.1 * std::sin(3.14159 * (0.3 + 0.7 * y / floor_row));
        px[col] = scaled(look.wall, light, mottle);
      } else if (row < floor_row) {
        px[col] = scaled(look.floor, 0.45, 4 * value_noise(seed + 3, x, y, 4.0));
      } else {
        const double below = y - vy;                   // > 0 on the floor
        const double s = (x - vx) / below / board_ds;  // board coordinate, 1 per board
        const double board = std::floor(s);
        const double across = s - board;  // 0..1 across the board
        const double dist = h / below;    // grows with distance from the camera
        // Boards come in lengths; each board's joints are staggered.
        const auto b = static_cast<std::int64_t>(board);
        const double stagger = 0.5 * (lattice(seed + 4, b, 0) + 1);
        const double piece = std::floor(dist / 1.1 + stagger);
        const auto p = static_cast<std::int64_t>(piece);
        const double tone = 1 + 0.09 * lattice(seed + 5, b, p);
        const double grain =
            5 * std::sin(2 * 3.14159 *
                         (3 * across + 0.8 * value_noise(seed + 6, s * 8, dist * 25, 1.0))) +
            3 * value_noise(seed + 7, s * 40, dist * 6, 1.0);
        double f = tone * (0.92 + 0.08 * y / h);
        // Dark seams between boards and at board ends, about a pixel wide.
        const double board_px = board_ds * below;
        const double edge_px = std::min(across, 1 - across) * board_px;
        const double end_px = std::abs(dist / 1.1 + stagger - std::round(dist / 1.1 + stagger)) *
                              1.1 * below * below / h;
        if (edge_px < 0.6 || end_px < 0.6) f *= 0.55;
        px[col] = scaled(look.floor, f, grain);
      }
    }
  }
  return img;
}

void blur3x3(const cv::Mat& src, cv::Mat& dst, const cv::Rect& region) {
  const int w = src.cols, h = src.rows;
  for (int row = region.y; row < region.y + region.height; ++row) {
    const auto* up = src.ptr<std::uint8_t>(std::max(row - 1, 0));
    const auto* mid = src.ptr<std::uint8_t>(row);
    const auto* down = src.ptr<std::uint8_t>(std::min(row + 1, h - 1));
    auto* out = dst.ptr<std::uint8_t>(row);
    for (int col = region.x; col < region.x + region.width; ++col) {
      const int l = 3 * std::max(col - 1, 0), c = 3 * col, r = 3 * std::min(col + 1, w - 1);
      for (int k = 0; k < 3; ++k) {
        const int v = up[l + k] + 2 * up[c + k] + up[r + k] +
                      2 * (mid[l + k] + 2 * mid[c + k] + mid[r + k]) + down[l + k] +
                      2 * down[c + k] + down[r + k];
        out[c + k] = static_cast<std::uint8_t>((v + 8) >> 4);
      }
    }
  }
}

}  // namespace mocap::sim::detail
