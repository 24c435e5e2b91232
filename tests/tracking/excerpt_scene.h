// What rendered tracking tests film: the CMU 05_02 excerpt (tests/fixtures, full body, no
// noise, 30 fps) and the empty hall (every joint far out of view), through the simulated camera.
#pragma once

#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "mocap/core/bvh.h"
#include "mocap/core/scene.h"
#include "mocap/core/skeleton_map.h"
#include "mocap/sim/pose_source.h"
#include "mocap/sim/simulated_camera.h"

namespace mocap::test {

// The excerpt's BVH text (empty when the fixture cannot be read).
inline std::string cmu_excerpt_bvh() {
  std::ifstream in(std::string(MOCAP_FIXTURES_DIR) + "/cmu_05_02_excerpt.bvh");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// An empty Scene (no truth) when the fixture cannot be read, with the reason as a test failure.
inline Scene cmu_excerpt_scene() {
  auto clip = parse_bvh(cmu_excerpt_bvh());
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

// The simulated camera filming `subject` (borrowed: it must outlive the camera) at `fps`, its
// frame and truth buffers, and the empty hall as the same camera sees it. nullopt (with the
// reason as a test failure) when the camera refuses its options.
struct Filming {
  sim::SimulatedCamera camera;
  cv::Mat frame, background;
  sim::FrameTruth truth;
};
inline std::optional<Filming> film(const sim::PoseSource& subject, double fps) {
  sim::CameraOptions co;
  co.fps = fps;
  auto camera = sim::SimulatedCamera::create(co, subject);
  const sim::StillPose empty = empty_hall();
  auto empty_camera = sim::SimulatedCamera::create(co, empty);
  if (!camera.ok() || !empty_camera.ok()) {
    ADD_FAILURE() << (camera.ok() ? empty_camera.error() : camera.error());
    return std::nullopt;
  }
  Filming f{std::move(camera).value(), {}, {}, {}};
  f.frame = f.camera.allocate_frame();
  f.background = empty_camera->allocate_frame();
  f.truth = f.camera.allocate_truth();
  if (auto s = empty_camera->capture(f.background, f.truth); !s.ok()) {
    ADD_FAILURE() << s.error();
    return std::nullopt;
  }
  return f;
}

}  // namespace mocap::test
