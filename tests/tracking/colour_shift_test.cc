// The tracker against the small colour differences between decoders and cameras: the same
// rendered frames (CMU 05_02, full body, the box's calibration pose), shifted per channel by a
// few grey levels and dithered by one, as another decoder gives them (aarch64's FFmpeg: about
// +1 / +2 / 0 in B / G / R against x86-64's). Every part must be found within the first frames
// and the joints must stay near the truth whatever the shift.
#include <array>
#include <ostream>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "excerpt_scene.h"
#include "tracking_fixtures.h"

namespace mocap::tracking {
namespace {

struct Shift {
  int b, g, r;
};
// Names the test by its shift (B1G2R0) instead of its bytes.
void PrintTo(const Shift& s, std::ostream* os) { *os << 'B' << s.b << 'G' << s.g << 'R' << s.r; }

class ColourShift : public ::testing::TestWithParam<Shift> {};

TEST_P(ColourShift, EveryPartIsFoundAndTheJointsStayNearTheTruth) {
  const Shift shift = GetParam();
  const Scene scene = test::cmu_excerpt_scene();
  ASSERT_FALSE(scene.truth.empty());
  const sim::ClipPoses poses(scene.truth, scene.fps);
  const sim::CalibrationThenClip calibration_first(poses);  // as `mocap render --calibrate`
  auto filming = test::film(calibration_first, scene.fps);
  ASSERT_TRUE(filming);
  auto& [camera, frame, background, truth] = *filming;

  TrackerConfig config;  // default joint offsets, as the box before its calibration
  config.body = BodyKind::full;
  auto tracker = Tracker::create(config, test::shipped_skin_model());
  ASSERT_TRUE(tracker.ok());
  // The empty hall is learned as the box's decoder would give it, shifted too.
  cv::Mat dither(frame.size(), CV_16SC3), shifted;
  cv::RNG rng(7);
  const auto decode = [&](const cv::Mat& image) {
    rng.fill(dither, cv::RNG::UNIFORM, -1, 2);  // -1, 0 or +1
    image.convertTo(shifted, CV_16SC3);
    shifted += dither + cv::Scalar(shift.b, shift.g, shift.r);
    shifted.convertTo(shifted, CV_8UC3);  // saturates
    return test::bgr_view(shifted);
  };
  ASSERT_TRUE((*tracker)->learn_background(decode(background)).ok());

  // The calibration pose is held for 1 s: the box calibrates from these frames.
  const int frames = static_cast<int>(scene.fps);
  // A small part may need confirm_frames frames in place before it is taken.
  const int settle = config.parts.confirm_frames;
  int found = 0;
  std::array<int, kPartCount> first_lost;
  first_lost.fill(-1);
  double error = 0;
  int joints = 0;
  TrackedFrame out;
  for (int f = 0; f < frames; ++f) {
    ASSERT_TRUE(camera.capture(frame, truth).ok());
    ASSERT_TRUE((*tracker)->track(decode(frame), out).ok());
    if (f < settle) continue;
    found += out.all_parts_found;
    for (int j = 0; j < kJointCount; ++j) {
      const auto k = static_cast<std::size_t>(j);
      error += (out.joints.joints[k] - truth.joints2[k]).norm();
      ++joints;
    }
    for (Part p : {Part::left_foot, Part::right_foot})
      if ((*tracker)->parts().part(p).status == PartStatus::lost && first_lost[index(p)] < 0)
        first_lost[index(p)] = f;
  }
  for (Part p : {Part::left_foot, Part::right_foot})
    EXPECT_EQ(first_lost[index(p)], -1) << part_name(p) << " still lost at that frame";
  EXPECT_EQ(found, frames - settle) << "frames with every part found";
  EXPECT_LT(error / joints,
            8.0);  // measured 4.3-4.4 px at every shift (134 px before the fix: feet lost)
  std::printf("shift %+d %+d %+d: every part found in %d of %d frames, mean %.2f px\n", shift.b,
              shift.g, shift.r, found, frames - settle, error / joints);
}

INSTANTIATE_TEST_SUITE_P(Decoders, ColourShift,
                         ::testing::Values(Shift{0, 0, 0}, Shift{1, 2, 0}, Shift{-1, -2, 0},
                                           Shift{2, 2, 2}, Shift{-2, -2, -2}, Shift{0, 3, 0},
                                           Shift{0, -3, 0}, Shift{3, 0, -3}));

}  // namespace
}  // namespace mocap::tracking
