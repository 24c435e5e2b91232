// Tests of scene synthesis: scale, facing, yaw, placement, resampling and noise.
#include "mocap/core/scene.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

namespace mocap {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
// 1.62 m head to lower ankle, at 400 px per 1.70 m.
constexpr double kHeadToAnklePx = 1.62 / 1.70 * 400.0;

Eigen::Vector3f& at(Joints3& p, Joint j) { return p[index(j)]; }
const Eigen::Vector3f& at(const Joints3& p, Joint j) { return p[index(j)]; }

// A person standing straight, in centimetres, Y up, facing +Z (so, right-handed, their left is
// +X). The head and wrists are a little forward, so the front is visible in depth too. Head to
// ankles: 152 cm.
Joints3 standing_figure() {
  Joints3 p{};
  at(p, Joint::head) = {0, 160, 3};
  at(p, Joint::neck) = {0, 145, 0};
  at(p, Joint::left_shoulder) = {18, 142, 0};
  at(p, Joint::right_shoulder) = {-18, 142, 0};
  at(p, Joint::left_elbow) = {22, 115, 0};
  at(p, Joint::right_elbow) = {-22, 115, 0};
  at(p, Joint::left_wrist) = {24, 90, 5};
  at(p, Joint::right_wrist) = {-24, 90, 5};
  at(p, Joint::waist) = {0, 100, 0};
  at(p, Joint::left_hip) = {10, 92, 0};
  at(p, Joint::right_hip) = {-10, 92, 0};
  at(p, Joint::left_knee) = {10, 50, 2};
  at(p, Joint::right_knee) = {-10, 50, 2};
  at(p, Joint::left_ankle) = {10, 8, 0};
  at(p, Joint::right_ankle) = {-10, 8, 0};
  return p;
}

// Rotates a pose about the vertical through the origin; +90 degrees turns +Z into +X.
Joints3 turned(const Joints3& p, double deg) {
  const double a = deg * std::numbers::pi / 180.0;
  Joints3 q = p;
  for (auto& x : q) {
    const double nx = std::cos(a) * x.x() + std::sin(a) * x.z();
    const double nz = -std::sin(a) * x.x() + std::cos(a) * x.z();
    x = Eigen::Vector3f(static_cast<float>(nx), x.y(), static_cast<float>(nz));
  }
  return q;
}

Joints3 shifted(const Joints3& p, const Eigen::Vector3f& d) {
  Joints3 q = p;
  for (auto& x : q) x += d;
  return q;
}

// A clip whose joints move differently in every frame (and not linearly in time).
std::vector<Joints3> moving_clip(int frames) {
  std::vector<Joints3> clip;
  for (int k = 0; k < frames; ++k) {
    Joints3 p = standing_figure();
    const auto t = static_cast<float>(k);
    at(p, Joint::left_wrist) += Eigen::Vector3f(3 * std::sin(t), 2 * std::cos(0.7f * t), t * t / 9);
    at(p, Joint::right_elbow) += Eigen::Vector3f(std::cos(t), std::sin(1.3f * t), 0.5f * t);
    clip.push_back(shifted(p, {0.4f * t, 0.1f * std::sin(t), 0.2f * t}));
  }
  return clip;
}

SceneOptions quiet(BodyKind body = BodyKind::upper) {
  SceneOptions o;
  o.body = body;
  o.noise_px = 0;
  return o;
}

double tallest(const Scene& s) {
  double h = 0;
  for (const Joints3& p : s.truth) {
    const double lower = std::min(at(p, Joint::left_ankle).y(), at(p, Joint::right_ankle).y());
    h = std::max(h, at(p, Joint::head).y() - lower);
  }
  return h;
}

TEST(Scene, ScalesTheTallestHeadToLowerAnkleOfTheClipTo162Metres) {
  std::vector<Joints3> clip;
  Joints3 crouch = standing_figure();
  for (auto& x : crouch) x.y() = 8 + 0.8f * (x.y() - 8);
  Joints3 kick = standing_figure();  // the raised ankle is not the lower one
  at(kick, Joint::left_ankle) = {10, 60, 30};
  Joints3 tiptoe = shifted(standing_figure(), {0, 5, 0});
  at(tiptoe, Joint::left_ankle).y() -= 5;  // head 157 cm above the lower ankle: the tallest
  clip = {crouch, kick, tiptoe, standing_figure()};

  const SceneOptions o = quiet(BodyKind::full);
  const Result<Scene> s = make_scene(clip, 1.0 / 30, o);
  ASSERT_TRUE(s.ok()) << s.error();
  ASSERT_EQ(s->truth.size(), 4U);
  EXPECT_NEAR(tallest(*s), kHeadToAnklePx, 1e-3);
  EXPECT_NEAR(kHeadToAnklePx, 381.18, 0.01);
  EXPECT_DOUBLE_EQ(s->mm_per_px, 4.25);
  // The frame that sets the scale is the tiptoe one, not the kick.
  const Joints3& t = s->truth[2];
  EXPECT_NEAR(at(t, Joint::head).y() - at(t, Joint::left_ankle).y(), kHeadToAnklePx, 1e-3);
}

TEST(Scene, UsesTheAnklesForScaleEvenForTheUpperBody) {
  const Result<Scene> s = make_scene({standing_figure()}, 1.0 / 30, quiet(BodyKind::upper));
  ASSERT_TRUE(s.ok()) << s.error();
  // Head to neck is 15 of the 152 cm from head to ankle.
  const Joints3& t = s->truth[0];
  EXPECT_NEAR(at(t, Joint::head).y() - at(t, Joint::neck).y(), kHeadToAnklePx * 15 / 152, 1e-3);
}

TEST(Scene, FailsClearlyWhenTheAnklesAreMissingEvenForTheUpperBody) {
  Joints3 p = standing_figure();
  at(p, Joint::right_ankle) = Eigen::Vector3f::Constant(kNaN);
  const Result<Scene> s = make_scene({standing_figure(), p}, 1.0 / 30, quiet(BodyKind::upper));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("ankle"), std::string::npos) << s.error();
  EXPECT_NE(s.error().find("frame 1"), std::string::npos) << s.error();
}

TEST(Scene, RejectsEmptyClipsBadFrameTimesMissingJointsAndZeroHeight) {
  const std::vector<Joints3> one{standing_figure()};
  EXPECT_FALSE(make_scene({}, 1.0 / 30, quiet()).ok());
  EXPECT_FALSE(make_scene(one, 0.0, quiet()).ok());
  EXPECT_FALSE(make_scene(one, -1.0 / 30, quiet()).ok());
  EXPECT_FALSE(make_scene(one, std::numeric_limits<double>::quiet_NaN(), quiet()).ok());

  Joints3 no_elbow = standing_figure();
  at(no_elbow, Joint::left_elbow).x() = kNaN;
  const Result<Scene> missing = make_scene({no_elbow}, 1.0 / 30, quiet());
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().find("left_elbow"), std::string::npos) << missing.error();

  Joints3 flat = standing_figure();
  for (auto& x : flat) x.y() = 8;
  const Result<Scene> zero = make_scene({flat}, 1.0 / 30, quiet());
  ASSERT_FALSE(zero.ok());
  EXPECT_NE(zero.error().find("height"), std::string::npos) << zero.error();

  SceneOptions bad_fps = quiet();
  bad_fps.fps = 0;
  EXPECT_FALSE(make_scene(one, 1.0 / 30, bad_fps).ok());
  SceneOptions bad_noise = quiet();
  bad_noise.noise_px = -1;
  EXPECT_FALSE(make_scene(one, 1.0 / 30, bad_noise).ok());
}

TEST(Scene, APinholeCameraMovesNearerJointsAwayFromTheImageCentre) {
  const std::vector<Joints3> clip = moving_clip(20);
  const Result<Scene> flat = make_scene(clip, 1.0 / 30, quiet(BodyKind::full));
  SceneOptions o = quiet(BodyKind::full);
  o.perspective_distance_px = 700;
  const Result<Scene> near = make_scene(clip, 1.0 / 30, o);
  ASSERT_TRUE(flat.ok() && near.ok()) << near.error();
  EXPECT_EQ(flat->camera_distance_px, 0.0);
  // The clip walks toward the camera: 700 px is counted from the nearest its centre comes.
  double nearest = -1e9;
  for (const Joints3& p : flat->truth) {
    float lo = 1e9f, hi = -1e9f;
    for (const Eigen::Vector3f& x : p) lo = std::min(lo, x.z()), hi = std::max(hi, x.z());
    nearest = std::max(nearest, 0.5 * static_cast<double>(lo + hi));
  }
  EXPECT_GT(nearest, 0.0);
  const double d = near->camera_distance_px;
  EXPECT_NEAR(d, 700.0 + nearest, 1e-3);
  const Eigen::Vector2d centre(kImageWidth / 2.0, kImageHeight / 2.0);
  for (std::size_t i = 0; i < flat->truth.size(); ++i) {
    EXPECT_EQ(near->truth[i], flat->truth[i]);  // the pose itself does not change
    for (int j = 0; j < kJointCount; ++j) {
      const double z = near->truth[i][static_cast<std::size_t>(j)].z();
      const Eigen::Vector2d seen = near->observed[i][static_cast<std::size_t>(j)].cast<double>();
      const Eigen::Vector2d ortho = flat->observed[i][static_cast<std::size_t>(j)].cast<double>();
      EXPECT_NEAR((seen - centre).norm(), (ortho - centre).norm() * d / (d - z), 1e-3);
    }
  }
  // Too near: a joint within 10% of the camera.
  o.perspective_distance_px = 1;
  const Result<Scene> too_near = make_scene(clip, 1.0 / 30, o);
  ASSERT_FALSE(too_near.ok());
  EXPECT_NE(too_near.error().find("too near"), std::string::npos) << too_near.error();
  o.perspective_distance_px = -5;
  EXPECT_FALSE(make_scene(clip, 1.0 / 30, o).ok());
}

TEST(Scene, IgnoresMissingJointsOutsideTheBody) {
  Joints3 p = standing_figure();
  at(p, Joint::left_knee) = Eigen::Vector3f::Constant(kNaN);
  at(p, Joint::left_hip) = Eigen::Vector3f::Constant(kNaN);  // facing then comes from shoulders
  EXPECT_TRUE(make_scene({p}, 1.0 / 30, quiet(BodyKind::upper)).ok());
  EXPECT_FALSE(make_scene({p}, 1.0 / 30, quiet(BodyKind::full)).ok());
}

void expect_seen_from_the_front(const Joints3& t) {
  // The subject's left is on the image's right (x = u), shoulders level, face toward the camera.
  EXPECT_GT(at(t, Joint::left_shoulder).x(), at(t, Joint::right_shoulder).x() + 50);
  EXPECT_NEAR(at(t, Joint::left_shoulder).z(), at(t, Joint::right_shoulder).z(), 1e-3);
  EXPECT_GT(at(t, Joint::head).z(), at(t, Joint::neck).z());
  EXPECT_GT(at(t, Joint::head).y(), at(t, Joint::neck).y());
}

TEST(Scene, SeesAFigureFacingPlusZFromTheFront) {
  const Result<Scene> s = make_scene({standing_figure()}, 1.0 / 30, quiet(BodyKind::full));
  ASSERT_TRUE(s.ok()) << s.error();
  expect_seen_from_the_front(s->truth[0]);
  EXPECT_GT(s->observed[0][index(Joint::left_hip)].x(),
            s->observed[0][index(Joint::right_hip)].x());
}

TEST(Scene, SeesAFigureFacingMinusXFromTheFront) {
  const Joints3 p = turned(standing_figure(), -90);
  ASSERT_NEAR(at(p, Joint::left_shoulder).z(), 18, 1e-4);  // facing -X: the left is +Z
  const Result<Scene> s = make_scene({p}, 1.0 / 30, quiet(BodyKind::full));
  ASSERT_TRUE(s.ok()) << s.error();
  expect_seen_from_the_front(s->truth[0]);
}

TEST(Scene, SeesTheSameImageWhicheverWayTheFigureFacesInTheClip) {
  const Result<Scene> front = make_scene({standing_figure()}, 1.0 / 30, quiet(BodyKind::full));
  ASSERT_TRUE(front.ok());
  for (const double deg : {-170.0, -90.0, -33.0, 45.0, 90.0, 180.0}) {
    const Joints3 p = shifted(turned(standing_figure(), deg), {100, -20, 55});
    const Result<Scene> s = make_scene({p}, 1.0 / 30, quiet(BodyKind::full));
    ASSERT_TRUE(s.ok()) << s.error();
    for (int j = 0; j < kJointCount; ++j) {
      EXPECT_LT((s->truth[0][j] - front->truth[0][j]).norm(), 1e-3) << deg << " joint " << j;
    }
  }
}

TEST(Scene, YawOf90PutsTheShoulderLineAlongTheViewAxisLeftNearer) {
  SceneOptions o = quiet();
  o.yaw_deg = 90;
  const Result<Scene> s = make_scene({standing_figure()}, 1.0 / 30, o);
  ASSERT_TRUE(s.ok()) << s.error();
  const Joints3& t = s->truth[0];
  const Eigen::Vector3f line = at(t, Joint::left_shoulder) - at(t, Joint::right_shoulder);
  EXPECT_NEAR(line.x(), 0, 1e-3);
  EXPECT_NEAR(line.y(), 0, 1e-3);
  EXPECT_NEAR(line.z(), 36 * kHeadToAnklePx / 152, 1e-3);  // positive: the left is nearer
}

TEST(Scene, CentresTheMeanBoundingBoxOfTheBodyInTheImage) {
  for (const BodyKind body : {BodyKind::upper, BodyKind::full}) {
    const Result<Scene> s = make_scene(moving_clip(9), 1.0 / 30, quiet(body));
    ASSERT_TRUE(s.ok()) << s.error();
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const Joints3& p : s->truth) {
      Eigen::Vector3f lo = p[0], hi = p[0];
      for (int j = 0; j < joint_count(body); ++j) {
        lo = lo.cwiseMin(p[j]);
        hi = hi.cwiseMax(p[j]);
      }
      sum += (0.5f * (lo + hi)).cast<double>();
    }
    const Eigen::Vector3d mean = sum / static_cast<double>(s->truth.size());
    EXPECT_NEAR(mean.x(), 320, 1e-3);
    EXPECT_NEAR(mean.y(), -240, 1e-3);
    EXPECT_NEAR(mean.z(), 0, 1e-3);
  }
}

TEST(Scene, FitsAStandingFullBodyInTheImage) {
  const Result<Scene> s = make_scene({standing_figure()}, 1.0 / 30, quiet(BodyKind::full));
  ASSERT_TRUE(s.ok());
  for (const auto& uv : s->observed[0]) {
    EXPECT_GT(uv.x(), 0);
    EXPECT_LT(uv.x(), kImageWidth);
    EXPECT_GT(uv.y(), 0);
    EXPECT_LT(uv.y(), kImageHeight);
  }
}

TEST(Scene, ObservesTheProjectionOfTheTruthAndZeroesJointsOutsideTheBody) {
  const Result<Scene> s = make_scene(moving_clip(5), 1.0 / 30, quiet(BodyKind::upper));
  ASSERT_TRUE(s.ok());
  for (std::size_t f = 0; f < s->truth.size(); ++f) {
    for (int j = 0; j < kJointCount; ++j) {
      if (j < kUpperJointCount) {
        EXPECT_EQ(s->observed[f][j].x(), s->truth[f][j].x());
        EXPECT_EQ(s->observed[f][j].y(), -s->truth[f][j].y());
      } else {
        EXPECT_EQ(s->truth[f][j], Eigen::Vector3f::Zero());
        EXPECT_EQ(s->observed[f][j], Eigen::Vector2f::Zero());
      }
    }
  }
}

TEST(Scene, ResamplingFrom120To30FpsKeepsEveryFourthFrameExactly) {
  const std::vector<Joints3> clip = moving_clip(14);
  SceneOptions o = quiet(BodyKind::full);
  o.fps = 120;
  const Result<Scene> all = make_scene(clip, 1.0 / 120, o);
  o.fps = 30;
  const Result<Scene> quarter = make_scene(clip, 1.0 / 120, o);
  ASSERT_TRUE(all.ok() && quarter.ok());
  ASSERT_EQ(all->truth.size(), 14U);
  ASSERT_EQ(quarter->truth.size(), 4U);  // clip frames 0, 4, 8, 12; 16 is past the end
  EXPECT_EQ(quarter->source_frames, 14);
  EXPECT_NEAR(quarter->source_fps, 120, 1e-9);
  EXPECT_EQ(quarter->fps, 30);
  for (std::size_t i = 0; i < quarter->truth.size(); ++i) {
    for (int j = 0; j < kJointCount; ++j) EXPECT_EQ(quarter->truth[i][j], all->truth[4 * i][j]);
  }
}

TEST(Scene, ResamplingFrom30To60FpsInterpolatesMidpoints) {
  const std::vector<Joints3> clip = moving_clip(5);
  const Result<Scene> base = make_scene(clip, 1.0 / 30, quiet(BodyKind::full));
  SceneOptions o = quiet(BodyKind::full);
  o.fps = 60;
  const Result<Scene> doubled = make_scene(clip, 1.0 / 30, o);
  ASSERT_TRUE(base.ok() && doubled.ok());
  ASSERT_EQ(doubled->truth.size(), 9U);  // up to the last clip frame, not past it
  for (std::size_t i = 0; i < base->truth.size(); ++i) {
    for (int j = 0; j < kJointCount; ++j) {
      EXPECT_EQ(doubled->truth[2 * i][j], base->truth[i][j]);
      if (i + 1 < base->truth.size()) {
        const Eigen::Vector3f mid = 0.5f * (base->truth[i][j] + base->truth[i + 1][j]);
        EXPECT_LT((doubled->truth[2 * i + 1][j] - mid).norm(), 1e-3);
      }
    }
  }
  // The clip moves non-linearly, so a midpoint is not any clip frame.
  EXPECT_GT((doubled->truth[1][index(Joint::left_wrist)] - base->truth[0][index(Joint::left_wrist)])
                .norm(),
            0.1);
}

TEST(Scene, ResamplingAtANonDividingRateInterpolatesAtTheRightTimes) {
  // Joints moving at constant velocity: any interpolation time is recoverable from the positions.
  std::vector<Joints3> clip(11);
  for (int k = 0; k < 11; ++k) {
    clip[k] = shifted(standing_figure(), {2.0f * static_cast<float>(k), 0, 0});
  }
  SceneOptions o = quiet();
  o.fps = 25;  // the clip is 30 fps: its last frame is at 1/3 s
  const Result<Scene> s = make_scene(clip, 1.0 / 30, o);
  ASSERT_TRUE(s.ok());
  ASSERT_EQ(s->truth.size(), 9U);  // 8 / 25 s <= 1/3 s < 9 / 25 s
  const auto px_per_cm = static_cast<float>(kHeadToAnklePx / 152);
  for (std::size_t i = 1; i < s->truth.size(); ++i) {
    const float step = s->truth[i][0].x() - s->truth[0][0].x();
    const float expected = 2.0f * px_per_cm * static_cast<float>(i) * 30.0f / 25.0f;
    EXPECT_NEAR(step, expected, 1e-3) << i;
  }
}

TEST(Scene, AddsGaussianNoiseOfTheRequestedStdDeviation) {
  const std::vector<Joints3> clip(1500, standing_figure());
  SceneOptions noisy = quiet();
  noisy.noise_px = 2;
  noisy.seed = 17;
  const Result<Scene> s = make_scene(clip, 1.0 / 30, noisy);
  ASSERT_TRUE(s.ok());
  for (int axis = 0; axis < 2; ++axis) {
    double sum = 0, sum_sq = 0;
    int n = 0;
    for (std::size_t f = 0; f < s->truth.size(); ++f) {
      for (int j = 0; j < kUpperJointCount; ++j) {
        const double truth = axis == 0 ? s->truth[f][j].x() : -s->truth[f][j].y();
        const double e = s->observed[f][j][axis] - truth;
        sum += e;
        sum_sq += e * e;
        ++n;
      }
    }
    const double mean = sum / n;
    const double sd = std::sqrt(sum_sq / n - mean * mean);
    EXPECT_NEAR(mean, 0, 0.1) << axis;  // standard error 2 / sqrt(13500) = 0.017
    EXPECT_NEAR(sd, 2, 0.08) << axis;   // standard error about 0.012
  }
}

TEST(Scene, NoiseIsDeterministicPerSeedAndLeavesTheTruthAlone) {
  const std::vector<Joints3> clip = moving_clip(6);
  SceneOptions o;
  o.seed = 5;
  const Result<Scene> a = make_scene(clip, 1.0 / 30, o);
  const Result<Scene> b = make_scene(clip, 1.0 / 30, o);
  o.seed = 6;
  const Result<Scene> c = make_scene(clip, 1.0 / 30, o);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  bool differs = false;
  for (std::size_t f = 0; f < a->truth.size(); ++f) {
    for (int j = 0; j < kUpperJointCount; ++j) {
      EXPECT_EQ(a->observed[f][j], b->observed[f][j]);
      EXPECT_EQ(a->truth[f][j], c->truth[f][j]);
      differs = differs || a->observed[f][j] != c->observed[f][j];
    }
  }
  EXPECT_TRUE(differs);
}

}  // namespace
}  // namespace mocap
