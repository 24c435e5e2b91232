// Occlusion: a hand that vanishes behind the torso is predicted, flagged and found again; a hand
// crossing the face is split from it (a merged pair of blobs); both give depth cues.
#include <gtest/gtest.h>

#include "mocap/eval/track_eval.h"
#include "tracking_fixtures.h"

namespace mocap::tracking {
namespace {

using test::image_of;

// The right forearm swung across the body at depth z over `frames` frames: from its place at
// the side (t = 0) to over the torso's middle (t = 1).
Joints3 right_arm_across(float t, float z) {
  Joints3 p = test::standing_pose();
  const float u_e = 245 + t * 50, u_w = 220 + t * 80;
  test::put(p, Joint::right_elbow, u_e, 215, z);
  test::put(p, Joint::right_wrist, u_w, 250 - 20 * t, z);
  return p;
}

TEST(Occlusion, HandBehindTheTorsoIsPredictedThenFoundAgain) {
  const auto skin = test::shipped_skin_model();
  test::DrawnScene scene;
  auto tracker = test::make_tracker(BodyKind::upper, scene.background, skin);
  TrackedFrame out;
  int frame = 0;
  const auto run = [&](const Joints3& pose) {
    EXPECT_TRUE(tracker->track(test::bgr_view(scene.draw(pose, frame++)), out).ok());
    return tracker->parts().part(Part::right_hand).status;
  };
  // Swing in behind the body (z < 0: the costume hides it), hold, swing back out.
  for (int i = 0; i <= 4; ++i) run(right_arm_across(0.25f * static_cast<float>(i), -60));
  EXPECT_NE(tracker->parts().part(Part::right_hand).status, PartStatus::found);
  for (int i = 0; i < 3; ++i) run(right_arm_across(1, -60));
  EXPECT_EQ(run(right_arm_across(1, -60)), PartStatus::predicted);
  EXPECT_EQ(out.joints.flags[index(Joint::right_wrist)], JointFlag::predicted);
  EXPECT_LT(out.joints.confidence[index(Joint::right_wrist)], 0.5f);
  EXPECT_EQ(out.joints.flags[index(Joint::left_wrist)], JointFlag::seen);
  // The cue says the torso is in front of the right forearm, and so it is.
  bool torso_in_front = false;
  const Joints3 hidden = right_arm_across(1, -60);
  for (int c = 0; c < out.evidence.cue_count; ++c) {
    const OcclusionCue& cue = out.evidence.cues[static_cast<std::size_t>(c)];
    if (cue.front == link::torso && cue.back == link::right_forearm) {
      torso_in_front = true;
      EXPECT_TRUE(eval::cue_matches_truth(cue, hidden));
    }
  }
  EXPECT_TRUE(torso_in_front);
  for (int i = 4; i >= 0; --i) run(right_arm_across(0.25f * static_cast<float>(i), -60));
  EXPECT_EQ(run(right_arm_across(0, -60)), PartStatus::found);
  EXPECT_EQ(out.joints.flags[index(Joint::right_wrist)], JointFlag::seen);
  EXPECT_LT((out.joints.joints[index(Joint::right_wrist)] -
             image_of(test::standing_pose(), Joint::right_wrist))
                .norm(),
            16.0f);
}

// The left hand raised across the face, in front of it (z > head's) or behind it.
Joints3 left_hand_at_face(float t, float z) {
  Joints3 p = test::standing_pose();
  test::put(p, Joint::left_elbow, 395 - 40 * t, 215 - 60 * t, z);
  test::put(p, Joint::left_wrist, 420 - 85 * t, 270 - 150 * t, z);
  return p;
}

TEST(Occlusion, HandAcrossTheFaceIsSplitFromIt) {
  // In front of the face the two skin blobs merge; the cells are split between the parts by
  // their predicted ellipses, so the head stays on the face and the hand on the hand. (Which of
  // two skin parts is in front is a weak cue: track-eval measures its accuracy.)
  const auto skin = test::shipped_skin_model();
  for (const float z : {80.0f, -80.0f}) {
    test::DrawnScene scene;
    auto tracker = test::make_tracker(BodyKind::upper, scene.background, skin);
    TrackedFrame out;
    int merged_frames = 0;
    for (int i = 0; i <= 10; ++i) {
      const Joints3 pose = left_hand_at_face(0.1f * static_cast<float>(i), z);
      ASSERT_TRUE(tracker->track(test::bgr_view(scene.draw(pose, i)), out).ok());
      merged_frames += tracker->parts().part(Part::head).merged;
      EXPECT_LT(
          (tracker->parts().part(Part::head).ellipse.centre - image_of(pose, Joint::head)).norm(),
          20.0f)
          << "frame " << i << " z " << z;
      EXPECT_NE(tracker->parts().part(Part::head).status, PartStatus::lost);
    }
    if (z > 0) {
      EXPECT_GT(merged_frames, 2);
      EXPECT_EQ(tracker->parts().part(Part::left_hand).status, PartStatus::found);
      const Joints3 last = left_hand_at_face(1, z);
      EXPECT_LT(
          (out.joints.joints[index(Joint::left_wrist)] - image_of(last, Joint::left_wrist)).norm(),
          20.0f);
    }
  }
}

}  // namespace
}  // namespace mocap::tracking
