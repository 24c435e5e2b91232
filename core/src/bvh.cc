// BVH parsing: a bounded, line-aware tokenizer (bvh_tokens.cc), then the hierarchy
// (bvh_hierarchy.cc) and the motion (bvh_motion.cc); never throws. Forward kinematics:
// bvh_kinematics.cc.
#include "mocap/core/bvh.h"

#include "bvh_sections.h"
#include "bvh_tokens.h"

namespace mocap {

Result<BvhClip> parse_bvh(std::string_view text) {
  const std::vector<std::string_view> lines = bvh::split_lines(text);
  BvhClip clip;
  auto motion_start = bvh::parse_hierarchy(lines, clip);
  if (!motion_start) return Error{motion_start.error()};
  if (auto status = bvh::parse_motion(lines, *motion_start, clip); !status) {
    return Error{status.error()};
  }
  return clip;
}

}  // namespace mocap
