// How a lost part is found anew (parts.h): from a clear blob at once, or from a small one
// (above the noise floor) only once it has stayed in place for confirm_frames frames. Masks are
// drawn straight at cell resolution: face, hands, belt, the left foot, and a small right foot.
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "mocap/core/tracking/parts.h"

namespace mocap::tracking {
namespace {

class SmallFoot : public ::testing::Test {
 protected:
  // One frame with the right foot as a 5x5-cell patch (25 cells: under 3 x 12) at cell x.
  void step(int right_foot_x) {
    skin_mask_.setTo(0);
    gold_mask_.setTo(0);
    cv::circle(skin_mask_, {160, 50}, 15, 1, cv::FILLED);                  // face
    cv::rectangle(skin_mask_, cv::Rect(100, 120, 16, 16), 1, cv::FILLED);  // hands
    cv::rectangle(skin_mask_, cv::Rect(205, 120, 16, 16), 1, cv::FILLED);
    cv::rectangle(gold_mask_, cv::Rect(140, 138, 41, 9), 1, cv::FILLED);  // belt
    cv::rectangle(skin_mask_, cv::Rect(170, 220, 10, 6), 1, cv::FILLED);  // left foot
    cv::rectangle(skin_mask_, cv::Rect(right_foot_x, 222, 5, 5), 1, cv::FILLED);
    skin_.label(skin_mask_.data, kW, kH, options_.min_blob_cells);
    gold_.label(gold_mask_.data, kW, kH, options_.min_blob_cells);
    parts_.update(skin_, gold_, nullptr, evidence_);
  }
  PartStatus right_foot() const { return parts_.part(Part::right_foot).status; }

  static constexpr int kW = 320, kH = 240;
  PartOptions options_ = [] {
    PartOptions o;
    o.body = BodyKind::full;
    return o;
  }();
  cv::Mat skin_mask_ = cv::Mat(kH, kW, CV_8U), gold_mask_ = cv::Mat(kH, kW, CV_8U);
  BlobLabeller skin_{4096, 64}, gold_{4096, 64};
  PartTracker parts_{options_};
  ImageEvidence evidence_;
};

TEST_F(SmallFoot, IsTakenOnceItHasStayedInPlace) {
  ASSERT_GE(options_.confirm_frames, 2);
  step(140);
  EXPECT_EQ(parts_.part(Part::left_foot).status, PartStatus::found);  // a clear blob: at once
  EXPECT_EQ(right_foot(), PartStatus::lost);  // too small to take on one frame's word
  for (int f = 1; f < options_.confirm_frames; ++f) step(140 + (f % 2));  // jitters by a cell
  EXPECT_EQ(right_foot(), PartStatus::found);
  EXPECT_NEAR(parts_.part(Part::right_foot).ellipse.centre.x(), 2 * 142 + 0.5f, 3.0f);
}

TEST_F(SmallFoot, ThatJumpsAboutEveryFrameIsNotTaken) {
  // 10 cells = 20 px a frame, beyond motion_px: a different blob each frame (noise).
  for (int f = 0; f < 6; ++f) {
    step(f % 2 ? 130 : 140);
    EXPECT_EQ(right_foot(), PartStatus::lost) << "frame " << f;
  }
}

}  // namespace
}  // namespace mocap::tracking
