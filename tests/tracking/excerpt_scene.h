// The simulated camera's subjects for rendered tracking tests: the CMU 05_02 excerpt
// (tests/fixtures, full body, no noise, 30 fps) and the empty hall (every joint far out of view).
#pragma once

#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "mocap/core/bvh.h"
#include "mocap/core/scene.h"
#include "mocap/core/skeleton_map.h"
#include "mocap/sim/pose_source.h"

namespace mocap::test {

// An empty Scene (no truth) when the fixture cannot be read, with the reason as a test failure.
inline Scene cmu_excerpt_scene() {
  std::ifstream in(std::string(MOCAP_FIXTURES_DIR) + "/cmu_05_02_excerpt.bvh");
  std::stringstream text;
  text << in.rdbuf();
  auto clip = parse_bvh(text.str());
  if (!clip.ok()) {
    ADD_FAILURE() << clip.error();
    return {};
  }
  auto map = map_skeleton(*clip, BodyKind::full);
  if (!map.ok()) {
    ADD_FAILURE() << map.error();
    return {};
  }
  SceneOptions so;
  so.body = BodyKind::full;
  so.noise_px = 0;
  auto scene = make_scene(model_positions(*clip, *map), clip->frame_time, so);
  if (!scene.ok()) {
    ADD_FAILURE() << scene.error();
    return {};
  }
  return std::move(scene).value();
}

inline sim::StillPose empty_hall() {
  Joints3 off = sim::zero_joints();
  for (auto& p : off) p = Eigen::Vector3f(-1e5f, 0, 0);
  return {off, 1.0};
}

}  // namespace mocap::test
