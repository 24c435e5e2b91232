// libFuzzer target: a BVH file from anywhere (mocap eval/bench/render --bvh, a scenario's "bvh").
// Bad input must give an error, never a crash, a hang, unbounded memory or undefined behaviour;
// a clip that parses must be safe to use the way the box uses it (skeleton mapping, forward
// kinematics on any frame).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "mocap/core/body_model.h"
#include "mocap/core/bvh.h"
#include "mocap/core/skeleton_map.h"

namespace {

// What parse_bvh promises of a clip it returns; a broken promise is a bug the fuzzer reports.
void check_invariants(const mocap::BvhClip& clip) {
  const auto joints = static_cast<int>(clip.joints.size());
  bool ok = joints > 0 && joints <= mocap::kMaxBvhJoints && clip.frames >= 0 &&
            clip.frame_time > 0.0 &&
            clip.values.size() == static_cast<std::size_t>(clip.frames) *
                                      static_cast<std::size_t>(clip.channel_count);
  int channels = 0;
  for (int j = 0; j < joints && ok; ++j) {
    const mocap::BvhJoint& joint = clip.joints[static_cast<std::size_t>(j)];
    ok = joint.parent < j && joint.parent >= -1 && joint.first_channel == channels &&
         joint.channels.size() <= 6 && (!joint.end_site || joint.channels.empty());
    channels += static_cast<int>(joint.channels.size());
  }
  if (!ok || channels != clip.channel_count) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);  // NOLINT
  auto clip = mocap::parse_bvh(text);
  if (!clip.ok()) {
    if (clip.error().empty()) std::abort();  // errors must say what is wrong
    return 0;
  }
  check_invariants(*clip);

  std::vector<Eigen::Vector3d> world;
  std::vector<Eigen::Matrix3d> rotations;
  if (clip->frames > 0) {
    mocap::forward_kinematics(*clip, 0, world, rotations);
    mocap::forward_kinematics(*clip, clip->frames - 1, world, rotations);
  }
  for (const auto body : {mocap::BodyKind::upper, mocap::BodyKind::full}) {
    auto map = mocap::map_skeleton(*clip, body);
    if (map.ok() && clip->frames > 0) {
      const mocap::Joints3 joints = mocap::pick_model_joints(*map, world, rotations);
      static_cast<void>(joints);
    }
  }
  return 0;
}
