// Names of the body model's joints, links and body kinds, as they appear in files and reports.
#include "mocap/core/body_model.h"

namespace mocap {
namespace {

// In Joint order; these strings are part of the interface (CSV columns, JSON keys, --map files).
constexpr std::array<std::string_view, kJointCount> kJointNames{
    "head",        "neck",       "left_shoulder", "right_shoulder", "left_elbow",
    "right_elbow", "left_wrist", "right_wrist",   "waist",          "left_hip",
    "right_hip",   "left_knee",  "right_knee",    "left_ankle",     "right_ankle",
};

}  // namespace

std::string_view joint_name(Joint j) {
  const std::size_t i = index(j);
  return i < kJointNames.size() ? kJointNames[i] : "?";
}

std::optional<Joint> joint_from_name(std::string_view name) {
  for (int i = 0; i < kJointCount; ++i) {
    if (kJointNames[static_cast<std::size_t>(i)] == name) return static_cast<Joint>(i);
  }
  return std::nullopt;
}

std::optional<BodyKind> body_from_name(std::string_view name) {
  if (name == "upper") return BodyKind::upper;
  if (name == "full") return BodyKind::full;
  return std::nullopt;
}

std::string_view body_name(BodyKind body) { return body == BodyKind::upper ? "upper" : "full"; }

std::string link_name(int link) {
  if (link < 0 || link >= kMaxLinks) return "?";
  const Link& l = kLinks[static_cast<std::size_t>(link)];
  std::string out(joint_name(l.parent));
  out += '-';
  out += joint_name(l.child);
  return out;
}

std::optional<int> link_from_name(std::string_view name) {
  for (int l = 0; l < kMaxLinks; ++l)
    if (link_name(l) == name) return l;
  return std::nullopt;
}

}  // namespace mocap
