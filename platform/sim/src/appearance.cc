// Skin palette lookup, costume colours and the part label names.
#include "mocap/sim/appearance.h"

#include <array>
#include <charconv>
#include <string>

#include "mocap/sim/part_label.h"
#include "skin_palette_data.h"  // generated from data/sim/skin_palette.json at configure time

namespace mocap::sim {

std::span<const SkinTone> skin_palette() { return detail::kSkinPalette; }

Result<cv::Vec3b> skin_tone(std::string_view name) {
  const auto palette = skin_palette();
  for (const auto& [tone_name, index] : detail::kSkinNames)
    if (name == tone_name) return palette[index].bgr;
  int index = -1;
  const auto [end, ec] = std::from_chars(name.data(), name.data() + name.size(), index);
  if (ec == std::errc() && end == name.data() + name.size() && index >= 0 &&
      index < static_cast<int>(palette.size()))
    return palette[index].bgr;
  return Error{"unknown skin tone '" + std::string(name) + "': use light, medium, dark or 0.." +
               std::to_string(palette.size() - 1) + " (0 = lightest)"};
}

Result<cv::Vec3b> costume_colour(std::string_view name) {
  struct Named {
    std::string_view name;
    cv::Vec3b bgr;
  };
  static const std::array<Named, 8> kColours{{
      {"magenta", {110, 30, 170}},
      {"maroon", {40, 20, 120}},
      {"red", {35, 30, 200}},
      {"green", {60, 140, 30}},
      {"blue", {160, 70, 30}},
      {"purple", {120, 30, 90}},
      {"orange", {20, 110, 230}},
      {"yellow", {30, 200, 225}},
  }};
  for (const auto& c : kColours)
    if (name == c.name) return c.bgr;
  if (name.size() == 7 && name[0] == '#') {
    unsigned rgb = 0;
    const auto [end, ec] = std::from_chars(name.data() + 1, name.data() + 7, rgb, 16);
    if (ec == std::errc() && end == name.data() + 7)
      return cv::Vec3b(static_cast<std::uint8_t>(rgb & 0xff),
                       static_cast<std::uint8_t>((rgb >> 8) & 0xff),
                       static_cast<std::uint8_t>(rgb >> 16));
  }
  std::string names;
  for (const auto& c : kColours) names += std::string(c.name) + ", ";
  return Error{"unknown costume colour '" + std::string(name) + "': use " + names + "or #RRGGBB"};
}

Status validate(const Appearance& a) {
  if (!(a.light_level > 0 && a.light_level <= 4))
    return Error{"light level " + std::to_string(a.light_level) + " is outside (0, 4]"};
  return Ok{};
}

std::string_view part_label_name(PartLabel l) {
  switch (l) {
    case PartLabel::background: return "background";
    case PartLabel::skin_head: return "skin_head";
    case PartLabel::skin_forearm_left: return "skin_forearm_left";
    case PartLabel::skin_forearm_right: return "skin_forearm_right";
    case PartLabel::skin_hand_left: return "skin_hand_left";
    case PartLabel::skin_hand_right: return "skin_hand_right";
    case PartLabel::skin_foot_left: return "skin_foot_left";
    case PartLabel::skin_foot_right: return "skin_foot_right";
    case PartLabel::costume: return "costume";
    case PartLabel::belt: return "belt";
  }
  return "unknown";
}

}  // namespace mocap::sim
