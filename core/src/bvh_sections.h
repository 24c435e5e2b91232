// The two sections of a BVH file, parsed by parse_bvh (bvh.h) in turn. Internal.
#pragma once

#include <cstddef>
#include <string_view>
#include <vector>

#include "mocap/core/bvh.h"
#include "mocap/core/result.h"

namespace mocap::bvh {

// Parses HIERARCHY ... MOTION into clip.joints and clip.channel_count. On success returns the
// index of the first line after MOTION.
Result<std::size_t> parse_hierarchy(const std::vector<std::string_view>& lines, BvhClip& clip);

// Reads "Frames:", "Frame Time:" and the motion lines that follow, from line `i` (the first
// after MOTION) on, into clip.frames, clip.frame_time and clip.values.
Status parse_motion(const std::vector<std::string_view>& lines, std::size_t i, BvhClip& clip);

}  // namespace mocap::bvh
