// Per-pixel colour classes (skin, golden belt, other) through lookup tables built once at
// start-up: a 32^3 table indexed by quantized R, G, B and a 32 x 64 x 64 table indexed by
// quantized Y, U, V, so packed and YUV420 frames each cost one load per pixel.
#pragma once

#include <array>
#include <cstdint>

#include "mocap/core/tracking/skin_model.h"

namespace mocap::tracking {

enum ColourClass : std::uint8_t { kOther = 0, kSkin = 1, kGold = 2 };

// The belt's golden colour: a saturated yellow-orange, brighter than most skin. A hue window in
// HSV is enough (gold is far more saturated than skin at the same hue); it wins over skin.
struct GoldColour {
  float hue_min_deg = 32.0f;
  float hue_max_deg = 62.0f;
  float min_saturation = 0.45f;
  float min_value = 0.12f;  // low: the belt's shaded side in a dim hall is still gold
};
bool is_gold(std::uint8_t r, std::uint8_t g, std::uint8_t b, const GoldColour& gold);

class ColourLut {
 public:
  // `gain`: the scene's brightness relative to the light the models describe; each colour is
  // classified as it would look at gain 1 (colour / gain). Start-up cost only.
  ColourLut(const SkinModel& skin, const GoldColour& gold, float gain = 1.0f);
  void rebuild(const SkinModel& skin, const GoldColour& gold, float gain);

  std::uint8_t rgb(std::uint8_t r, std::uint8_t g, std::uint8_t b) const {
    return rgb_[(static_cast<unsigned>(r >> 3) << 10) | (static_cast<unsigned>(g >> 3) << 5) |
                (b >> 3)];
  }
  std::uint8_t yuv(std::uint8_t y, std::uint8_t u, std::uint8_t v) const {
    return yuv_[(static_cast<unsigned>(y >> 3) << 12) | (static_cast<unsigned>(u >> 2) << 6) |
                (v >> 2)];
  }

 private:
  std::array<std::uint8_t, 32 * 32 * 32> rgb_{};
  std::array<std::uint8_t, 32 * 64 * 64> yuv_{};
};

}  // namespace mocap::tracking
