// The per-pixel colour class tables, built once (see colour_lut.h).
#include "mocap/core/tracking/colour_lut.h"

#include <algorithm>
#include <cmath>

namespace mocap::tracking {
namespace {

std::uint8_t to_u8(float v) {
  return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
}

std::uint8_t classify(std::uint8_t r0, std::uint8_t g0, std::uint8_t b0, const SkinModel& skin,
                      const GoldColour& gold, float gain) {
  const float k = 1.0f / gain;
  const std::uint8_t r = to_u8(k * static_cast<float>(r0)), g = to_u8(k * static_cast<float>(g0)),
                     b = to_u8(k * static_cast<float>(b0));
  if (is_gold(r, g, b, gold)) return kGold;
  return skin.is_skin(r, g, b) ? kSkin : kOther;
}

}  // namespace

bool is_gold(std::uint8_t r, std::uint8_t g, std::uint8_t b, const GoldColour& gold) {
  const float R = static_cast<float>(r) / 255.0f, G = static_cast<float>(g) / 255.0f,
              B = static_cast<float>(b) / 255.0f;
  const float mx = std::max({R, G, B}), mn = std::min({R, G, B});
  if (mx < gold.min_value || mx <= 0) return false;
  const float s = (mx - mn) / mx;
  if (s < gold.min_saturation) return false;
  float h = 0;
  const float d = mx - mn;
  if (mx == R)
    h = 60.0f * std::fmod((G - B) / d + 6.0f, 6.0f);
  else if (mx == G)
    h = 60.0f * ((B - R) / d + 2.0f);
  else
    h = 60.0f * ((R - G) / d + 4.0f);
  return h >= gold.hue_min_deg && h <= gold.hue_max_deg;
}

ColourLut::ColourLut(const SkinModel& skin, const GoldColour& gold, float gain) {
  rebuild(skin, gold, gain);
}

void ColourLut::rebuild(const SkinModel& skin, const GoldColour& gold, float gain) {
  for (unsigned i = 0; i < rgb_.size(); ++i) {
    const auto r = static_cast<std::uint8_t>(((i >> 10) << 3) + 4);
    const auto g = static_cast<std::uint8_t>((((i >> 5) & 31u) << 3) + 4);
    const auto b = static_cast<std::uint8_t>(((i & 31u) << 3) + 4);
    rgb_[i] = classify(r, g, b, skin, gold, gain);
  }
  // YUV cell centres back to RGB (BT.601 full range), then the same classes.
  for (unsigned i = 0; i < yuv_.size(); ++i) {
    const auto y = static_cast<float>(((i >> 12) << 3) + 4);
    const float u = static_cast<float>((((i >> 6) & 63u) << 2) + 2) - 128.0f;
    const float v = static_cast<float>(((i & 63u) << 2) + 2) - 128.0f;
    yuv_[i] = classify(to_u8(y + 1.402f * v), to_u8(y - 0.344136f * u - 0.714136f * v),
                       to_u8(y + 1.772f * u), skin, gold, gain);
  }
}

}  // namespace mocap::tracking
