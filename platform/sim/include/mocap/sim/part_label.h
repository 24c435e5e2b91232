// What the simulated camera saw at each pixel: the ground-truth part label image's values.
#pragma once

#include <cstdint>
#include <string_view>

namespace mocap::sim {

// One byte per pixel of FrameTruth::labels. Values are stable (tests and CSVs may store them).
// Skin parts are split by body part and side so a tracker's skin blobs can be checked one by one;
// everything the dress covers (torso, upper arms, clavicles, legs) is `costume`.
enum class PartLabel : std::uint8_t {
  background = 0,         // wall and floor
  skin_head = 1,          // face and neck
  skin_forearm_left = 2,  // the subject's left (image right when facing the camera)
  skin_forearm_right = 3,
  skin_hand_left = 4,
  skin_hand_right = 5,
  skin_foot_left = 6,
  skin_foot_right = 7,
  costume = 8,  // silk dress: torso, clavicles, upper arms, legs
  belt = 9,     // golden belt at the waist
};
inline constexpr int kPartLabelCount = 10;

constexpr bool is_skin(PartLabel l) {
  return l != PartLabel::background && l != PartLabel::costume && l != PartLabel::belt;
}
std::string_view part_label_name(PartLabel l);  // "skin_hand_left", ...

}  // namespace mocap::sim
