// `mocap track-eval --init lengths`: the box's take, the calibration pose filmed before the clip.
#include <string>

#include <gtest/gtest.h>

#include "excerpt_scene.h"
#include "mocap/core/body_model.h"
#include "mocap/eval/track_eval.h"
#include "tracking_fixtures.h"

namespace mocap {
namespace {

TEST(TrackEval, LengthsInitCalibratesOnThePoseAndScoresTheClipOnly) {
  const auto skin = test::shipped_skin_model();
  eval::TrackEvalOptions o;
  o.init = eval::InitMode::lengths;
  o.max_frames = 40;
  auto r = eval::run_track_eval(test::cmu_excerpt_bvh(), skin, o);
  ASSERT_TRUE(r.ok()) << r.error();
  const auto& c = (*r)["calibration"];
  EXPECT_TRUE(c["calibrated"].get<bool>());
  EXPECT_EQ(c["window_frames"], 30);  // the box's window: 1 s at 30 fps
  EXPECT_EQ(c["lead_frames"], 45);    // the pose held 1 s, 0.5 s into the clip's first pose
  // The 45 frames before the clip are decoded but not scored.
  EXPECT_EQ((*r)["frames"], 40);
  EXPECT_EQ((*r)["without_evidence"]["frames"], 40);
  EXPECT_EQ((*r)["with_evidence"]["frames"], 40);
  // The forearm and the torso as the box measures them on the simulated dancer (docs/BOX.md).
  for (const int l : {link::left_forearm, link::torso}) {
    const auto& e = c["link_lengths_px"][link_name(l)];
    EXPECT_NEAR(e["calibrated"].get<float>(), e["true"].get<float>(),
                0.05f * e["true"].get<float>())
        << link_name(l);
  }
}

TEST(TrackEval, LengthsInitNeedsTheSimulatedCamera) {
  const auto skin = test::shipped_skin_model();
  eval::TrackEvalOptions o;
  o.init = eval::InitMode::lengths;
  o.drawn = true;
  auto r = eval::run_track_eval(test::cmu_excerpt_bvh(), skin, o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("simulated camera"), std::string::npos) << r.error();
}

}  // namespace
}  // namespace mocap
