// Each stage of the tracker on drawn frames with known truth: the skin and belt masks, blobs and
// their ellipses, the parts' labels, the joints (ellipse ends, shoulders), and bad input.
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "tracking_fixtures.h"

namespace mocap::tracking {
namespace {

using test::image_of;

// Truth of one colour class at cell resolution: the dancer drawn with only that class white.
cv::Mat class_truth(const Joints3& pose, bool skin) {
  cv::Mat img(480, 640, CV_8UC3, cv::Scalar(0, 0, 0));
  eval::DancerLook look;
  look.noise = 0;
  look.skin = skin ? cv::Scalar(255, 255, 255) : cv::Scalar(0, 0, 0);
  look.costume = cv::Scalar(0, 0, 0);
  look.gold = skin ? cv::Scalar(0, 0, 0) : cv::Scalar(255, 255, 255);
  eval::draw_dancer(img, pose, look);
  cv::Mat grey, cells;
  cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  cv::resize(grey, cells, {320, 240}, 0, 0, cv::INTER_AREA);
  return cells > 127;
}

struct MaskScore {
  double precision, recall;
};
MaskScore score(const std::vector<std::uint8_t>& mask, const cv::Mat& truth) {
  double tp = 0, fp = 0, fn = 0;
  for (int y = 0; y < truth.rows; ++y)
    for (int x = 0; x < truth.cols; ++x) {
      const bool m = mask[static_cast<std::size_t>(y * truth.cols + x)] != 0;
      const bool t = truth.at<std::uint8_t>(y, x) != 0;
      tp += m && t, fp += m && !t, fn += !m && t;
    }
  return {tp / std::max(1.0, tp + fp), tp / std::max(1.0, tp + fn)};
}

TEST(CellMasks, SkinAndBeltMatchTheDrawnTruth) {
  const auto skin = test::shipped_skin_model();
  test::DrawnScene scene;
  const Joints3 pose = test::standing_pose();
  auto tracker = test::make_tracker(BodyKind::full, scene.background, skin);
  TrackedFrame out;
  ASSERT_TRUE(tracker->track(test::bgr_view(scene.draw(pose)), out).ok());
  const MaskScore s = score(tracker->masks().skin, class_truth(pose, true));
  EXPECT_GT(s.precision, 0.95);
  EXPECT_GT(s.recall, 0.90);
  const MaskScore g = score(tracker->masks().gold, class_truth(pose, false));
  EXPECT_GT(g.precision, 0.95);
  EXPECT_GT(g.recall, 0.85);
}

TEST(CellMasks, I420GivesTheSameMasksAsBgr) {
  const auto skin = test::shipped_skin_model();
  test::DrawnScene scene;
  const cv::Mat& frame = scene.draw(test::standing_pose());
  cv::Mat yuv, bg_yuv;
  cv::cvtColor(frame, yuv, cv::COLOR_BGR2YUV_I420);
  cv::cvtColor(scene.background, bg_yuv, cv::COLOR_BGR2YUV_I420);
  TrackerConfig c;
  c.joints = test::drawn_joint_model();
  c.reference_luma = 0;
  auto a = Tracker::create(c, skin);
  auto b = Tracker::create(c, skin);
  ASSERT_TRUE((*a)->learn_background(test::bgr_view(scene.background)).ok());
  ASSERT_TRUE((*b)->learn_background(i420_view(bg_yuv.data, 640, 480)).ok());
  TrackedFrame ra, rb;
  ASSERT_TRUE((*a)->track(test::bgr_view(frame), ra).ok());
  ASSERT_TRUE((*b)->track(i420_view(yuv.data, 640, 480), rb).ok());
  int same = 0, skin_cells = 0;
  const auto& ma = (*a)->masks().skin;
  const auto& mb = (*b)->masks().skin;
  for (std::size_t i = 0; i < ma.size(); ++i) {
    skin_cells += ma[i];
    same += ma[i] && mb[i];
  }
  ASSERT_GT(skin_cells, 500);
  EXPECT_GT(static_cast<double>(same) / skin_cells, 0.93);  // LUT bins differ slightly
  for (int j = 0; j < kUpperJointCount; ++j)
    EXPECT_LT((ra.joints.joints[static_cast<std::size_t>(j)] -
               rb.joints.joints[static_cast<std::size_t>(j)])
                  .norm(),
              3.0f)
        << joint_name(static_cast<Joint>(j));
}

TEST(Morphology, OpeningDropsSpecksAndClosingFillsPinholes) {
  const int w = 20, h = 20;
  std::vector<std::uint8_t> m(w * h, 0), a(w * h), b(w * h), t(w * h);
  for (int y = 5; y < 15; ++y)
    for (int x = 5; x < 15; ++x) m[static_cast<std::size_t>(y * w + x)] = 1;
  m[10 * w + 10] = 0;  // pinhole
  m[2 * w + 2] = 1;    // speck
  erode3x3(m.data(), a.data(), t.data(), w, h);
  dilate3x3(a.data(), b.data(), t.data(), w, h);  // open
  EXPECT_EQ(b[2 * w + 2], 0);
  dilate3x3(m.data(), a.data(), t.data(), w, h);
  erode3x3(a.data(), b.data(), t.data(), w, h);  // close
  EXPECT_EQ(b[10 * w + 10], 1);
  EXPECT_EQ(b[5 * w + 5], 1);
  EXPECT_EQ(b[4 * w + 10], 0);
}

TEST(Blobs, LabelsComponentsWithTheirMomentsLargestFirst) {
  cv::Mat m(100, 160, CV_8UC1, cv::Scalar(0));
  cv::circle(m, {40, 50}, 20, 1, cv::FILLED);
  cv::ellipse(m, {{115, 50}, {60, 16}, 30}, 1, cv::FILLED);  // rotated 30 degrees
  cv::rectangle(m, {0, 0, 2, 2}, 1, cv::FILLED);             // 4 cells: below min size
  // A U shape: one component although its arms first appear as two runs.
  cv::rectangle(m, {70, 80, 3, 15}, 1, cv::FILLED);
  cv::rectangle(m, {80, 80, 3, 15}, 1, cv::FILLED);
  cv::rectangle(m, {70, 95, 13, 3}, 1, cv::FILLED);
  BlobLabeller labeller(4000, 16);
  labeller.label(m.data, m.cols, m.rows, 10);
  ASSERT_EQ(labeller.blob_count(), 3);
  EXPECT_FALSE(labeller.overflowed());
  const Ellipse disc = ellipse_of(labeller.blob(0).moments);
  EXPECT_NEAR(disc.centre.x(), 2 * 40 + 0.5f, 0.3f);  // cell coordinates doubled
  EXPECT_NEAR(disc.centre.y(), 2 * 50 + 0.5f, 0.3f);
  EXPECT_NEAR(labeller.blob(0).moments.n, cv::countNonZero(m(cv::Rect(15, 25, 50, 50))), 0.5);
  const Ellipse el = ellipse_of(labeller.blob(1).moments);
  EXPECT_NEAR(std::atan2(el.axis.y(), el.axis.x()) * 180 / M_PI, el.axis.x() > 0 ? 30.0 : -150.0,
              2.0);
  // A uniform ellipse of semi-axes (a, b) has variance a^2 / 4 along a: here a = 30 cells = 60 px.
  EXPECT_NEAR(std::sqrt(el.major) * 2, 60.0f, 2.0f);
  EXPECT_EQ(labeller.blob(2).min_x, 70);
  EXPECT_EQ(labeller.blob(2).max_y, 97);
}

TEST(Blobs, TooManyRunsIsReportedNotOverrun) {
  cv::Mat m(50, 50, CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < 50; y += 2)
    for (int x = 0; x < 50; x += 2) m.at<std::uint8_t>(y, x) = 1;
  BlobLabeller labeller(100, 8);
  labeller.label(m.data, 50, 50, 1);
  EXPECT_TRUE(labeller.overflowed());
  EXPECT_LE(labeller.run_count(), 100);
  EXPECT_LE(labeller.blob_count(), 8);
}

TEST(Parts, LabelsHeadHandsBeltAndFeetByWhereTheyAre) {
  const auto skin = test::shipped_skin_model();
  test::DrawnScene scene;
  const Joints3 pose = test::standing_pose();
  auto tracker = test::make_tracker(BodyKind::full, scene.background, skin);
  TrackedFrame out;
  ASSERT_TRUE(tracker->track(test::bgr_view(scene.draw(pose)), out).ok());
  ASSERT_TRUE(out.all_parts_found);
  const auto& parts = tracker->parts();
  const auto near = [&](Part p, Joint a, Joint b, float tol) {
    const Eigen::Vector2f mid = 0.5f * (image_of(pose, a) + image_of(pose, b));
    EXPECT_LT((parts.part(p).ellipse.centre - mid).norm(), tol) << part_name(p);
  };
  near(Part::head, Joint::head, Joint::head, 12);
  near(Part::left_hand, Joint::left_elbow, Joint::left_wrist, 25);  // the hand lies beyond
  near(Part::right_hand, Joint::right_elbow, Joint::right_wrist, 25);
  near(Part::belt, Joint::left_hip, Joint::right_hip, 15);
  near(Part::left_foot, Joint::left_ankle, Joint::left_ankle, 15);
  near(Part::right_foot, Joint::right_ankle, Joint::right_ankle, 15);
  EXPECT_GT(parts.part(Part::left_hand).ellipse.centre.x(),
            parts.part(Part::right_hand).ellipse.centre.x());
}

TEST(Joints, EllipseEndsAndShoulderHeuristicLandNearTheTruth) {
  const auto skin = test::shipped_skin_model();
  test::DrawnScene scene;
  const Joints3 pose = test::standing_pose();
  auto tracker = test::make_tracker(BodyKind::full, scene.background, skin);
  TrackedFrame out;
  ASSERT_TRUE(tracker->track(test::bgr_view(scene.draw(pose)), out).ok());
  // Default (anthropometric) offsets: within a body part's width.
  for (Joint j :
       {Joint::head, Joint::neck, Joint::left_shoulder, Joint::right_shoulder, Joint::left_elbow,
        Joint::right_elbow, Joint::left_wrist, Joint::right_wrist, Joint::waist})
    EXPECT_LT((out.joints.joints[index(j)] - image_of(pose, j)).norm(), 16.0f) << joint_name(j);
  // Calibrated on this pose, a moved pose is tracked to a few pixels.
  Joints2 truth;
  for (int k = 0; k < kJointCount; ++k)
    truth[static_cast<std::size_t>(k)] = image_of(pose, static_cast<Joint>(k));
  ASSERT_TRUE(tracker->calibrate(truth));
  Joints3 moved = pose;
  for (auto& p : moved) p += Eigen::Vector3f(12, -6, 0);  // 12 px right, 6 px down
  test::put(moved, Joint::left_wrist, 440, 250, 10);      // and the left forearm raised a bit
  ASSERT_TRUE(tracker->track(test::bgr_view(scene.draw(moved, 1)), out).ok());
  for (int k = 0; k < kUpperJointCount; ++k)
    EXPECT_LT(
        (out.joints.joints[static_cast<std::size_t>(k)] - image_of(moved, static_cast<Joint>(k)))
            .norm(),
        7.0f)
        << joint_name(static_cast<Joint>(k));
  for (int k = 0; k < kUpperJointCount; ++k)
    EXPECT_EQ(out.joints.flags[static_cast<std::size_t>(k)], JointFlag::seen);
}

TEST(Tracker, RejectsBadInputClearly) {
  const auto skin = test::shipped_skin_model();
  auto tracker = Tracker::create(TrackerConfig{}, skin);
  ASSERT_TRUE(tracker.ok());
  TrackedFrame out;
  const auto error_of = [&](const ImageView& v) {
    auto s = (*tracker)->track(v, out);
    return s.ok() ? std::string("ok") : s.error();
  };
  EXPECT_NE(error_of(ImageView{}).find("empty"), std::string::npos);
  cv::Mat small(240, 320, CV_8UC3, cv::Scalar(0));
  EXPECT_NE(error_of(test::bgr_view(small)).find("size 320x240"), std::string::npos);
  cv::Mat frame(480, 640, CV_8UC3, cv::Scalar(0));
  ImageView v = test::bgr_view(frame);
  v.format = static_cast<PixelFormat>(9);
  EXPECT_NE(error_of(v).find("unsupported pixel format"), std::string::npos);
  v = test::bgr_view(frame);
  v.strides[0] = 100;
  EXPECT_NE(error_of(v).find("stride"), std::string::npos);
  ImageView y = i420_view(frame.data, 640, 480);
  y.planes[2] = nullptr;
  EXPECT_NE(error_of(y).find("U or V"), std::string::npos);
  EXPECT_FALSE(Tracker::create(TrackerConfig{641, 480}, skin).ok());
}

}  // namespace
}  // namespace mocap::tracking
