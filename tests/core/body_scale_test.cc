#include "mocap/core/body_scale.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

namespace mocap {
namespace {

constexpr float kHorizon = 240, kReference = 440;
constexpr float kNoFace = std::numeric_limits<float>::quiet_NaN();

BodyScaleConfig config(int half_window, float quantile = 0.5f) {
  BodyScaleConfig c;
  c.principal_point = Eigen::Vector2f(320, kHorizon);
  c.reference = kReference;
  c.half_window = half_window;
  c.quantile = quantile;
  return c;
}

// A frame whose lower ankle is at `row` (the other one `lift` px higher).
Joints2 frame_with_ankles(float row, float lift = 30) {
  Joints2 j;
  j.fill(Eigen::Vector2f(320, 300));
  j[index(Joint::left_ankle)] = Eigen::Vector2f(300, row);
  j[index(Joint::right_ankle)] = Eigen::Vector2f(340, row - lift);
  return j;
}

// Every frame's scale, in order (push, then flush).
std::vector<float> scales_of(const std::vector<float>& rows, const BodyScaleConfig& c) {
  BodyScale floor(c);
  std::vector<float> out;
  float s = 0;
  for (float row : rows)
    if (floor.push(frame_with_ankles(row), kNoFace, s)) out.push_back(s);
  while (floor.flush(s)) out.push_back(s);
  return out;
}

TEST(BodyScale, FollowsADancerWalkingTowardTheCamera) {
  // The floor's row below the horizon grows as 1 / Z: from the reference distance to 2/3 of it.
  std::vector<float> rows, truth;
  for (int f = 0; f < 90; ++f) {
    const float s = 1.0f + 0.5f * static_cast<float>(f) / 89.0f;
    truth.push_back(s);
    rows.push_back(kHorizon + s * (kReference - kHorizon));
  }
  const std::vector<float> got = scales_of(rows, config(5));
  ASSERT_EQ(got.size(), rows.size());
  // A median of a steady walk is its middle: exact away from the ends.
  for (std::size_t f = 5; f + 5 < got.size(); ++f) EXPECT_NEAR(got[f], truth[f], 1e-4f) << f;
  EXPECT_LT(got.front(), got.back());
}

TEST(BodyScale, AJumpShorterThanHalfTheWindowDoesNotMoveIt) {
  std::vector<float> rows(60, kReference);
  for (int f = 25; f < 35; ++f)
    rows[static_cast<std::size_t>(f)] = kReference - 60;  // 10 frames up
  const std::vector<float> median = scales_of(rows, config(15));
  for (float s : median) EXPECT_FLOAT_EQ(s, 1.0f);
  // Without the window the jump reads as the dancer stepping back.
  const std::vector<float> none = scales_of(rows, config(0));
  EXPECT_LT(none[30], 0.75f);
}

TEST(BodyScale, DelaysTheFramesByItsHalfWindow) {
  BodyScale floor(config(4));
  float s = 0;
  for (int f = 0; f < 4; ++f) EXPECT_FALSE(floor.push(frame_with_ankles(kReference), kNoFace, s));
  EXPECT_TRUE(floor.push(frame_with_ankles(kReference), kNoFace, s));
  EXPECT_EQ(floor.lag(), 4);
  int flushed = 0;
  while (floor.flush(s)) ++flushed;
  EXPECT_EQ(flushed, 4);
}

TEST(BodyScale, HoldsItsLastScaleWhileTheFeetAreUnseenOrAboveTheHorizon) {
  BodyScale floor(config(0));
  float s = 0;
  ASSERT_TRUE(floor.push(frame_with_ankles(kHorizon + 1.2f * (kReference - kHorizon)), kNoFace, s));
  EXPECT_FLOAT_EQ(s, 1.2f);
  Joints2 lost = frame_with_ankles(kReference);
  lost[index(Joint::left_ankle)].y() = NAN;
  lost[index(Joint::right_ankle)].y() = NAN;
  ASSERT_TRUE(floor.push(lost, kNoFace, s));
  EXPECT_FLOAT_EQ(s, 1.2f);
  ASSERT_TRUE(floor.push(frame_with_ankles(kHorizon - 5, 0), kNoFace, s));
  EXPECT_FLOAT_EQ(s, 1.2f);
  // One ankle lost: the other is used.
  lost[index(Joint::right_ankle)].y() = kReference;
  ASSERT_TRUE(floor.push(lost, kNoFace, s));
  EXPECT_FLOAT_EQ(s, 1.0f);
}

TEST(BodyScale, FollowsTheFaceSizeThroughAHandOverTheFace) {
  BodyScaleConfig c = config(5);
  c.source = ScaleSource::face;
  c.reference = 20;  // px
  BodyScale face(c);
  std::vector<float> got;
  float s = 0;
  const Joints2 no_feet = frame_with_ankles(NAN);
  for (int f = 0; f < 40; ++f) {
    // 1.3x nearer from frame 10; hidden (NaN) or half hidden (too small) for frames 20-23.
    float size = f < 10 ? 20.0f : 26.0f;
    if (f >= 20 && f < 22) size = NAN;
    if (f >= 22 && f < 24) size = 5.0f;
    if (face.push(no_feet, size, s)) got.push_back(s);
  }
  while (face.flush(s)) got.push_back(s);
  ASSERT_EQ(got.size(), 40u);
  EXPECT_FLOAT_EQ(got[2], 1.0f);
  for (std::size_t f = 16; f < got.size(); ++f) EXPECT_FLOAT_EQ(got[f], 1.3f) << f;
  // The face's config reads no ankles, and needs a positive size.
  c.reference = 0;
  ASSERT_FALSE(validate(c).ok());
  EXPECT_NE(validate(c).error().find("face"), std::string::npos);
}

TEST(BodyScale, TheFacesReferenceIsTheMedianOfTheSizesSeen) {
  const std::vector<float> sizes = {21, NAN, 19, 40, 20, NAN};
  std::vector<float> scratch(sizes.size());
  EXPECT_FLOAT_EQ(face_reference_size(sizes, scratch), 21.0f);  // of 19, 20, 21, 40
  const std::vector<float> unseen = {NAN, NAN};
  EXPECT_TRUE(std::isnan(face_reference_size(unseen, scratch)));
}

TEST(BodyScale, UnscaleMovesTheJointsTowardThePrincipalPoint) {
  Joints2 j = frame_with_ankles(kReference);
  const Eigen::Vector2f c(320, kHorizon);
  BodyScale::unscale(j, 2.0f, c);
  const auto ankle = index(Joint::left_ankle);
  EXPECT_FLOAT_EQ(j[ankle].x(), 310);
  EXPECT_FLOAT_EQ(j[ankle].y(), kHorizon + 0.5f * (kReference - kHorizon));
}

TEST(BodyScale, BadConfigsAreNamed) {
  EXPECT_TRUE(validate(config(15)).ok());
  BodyScaleConfig c = config(15);
  c.reference = kHorizon - 1;
  ASSERT_FALSE(validate(c).ok());
  EXPECT_NE(validate(c).error().find("below the horizon"), std::string::npos);
  c = config(301);
  EXPECT_NE(validate(c).error().find("half window"), std::string::npos);
  c = config(15, 1.5f);
  EXPECT_NE(validate(c).error().find("quantile"), std::string::npos);
  c = config(15);
  c.principal_point.x() = NAN;
  EXPECT_FALSE(validate(c).ok());
}

}  // namespace
}  // namespace mocap
