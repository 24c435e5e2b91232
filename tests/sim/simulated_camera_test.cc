// Tests of the simulated camera: determinism, formats, frame clock, drops and repeats, sensor,
// allocation, options.
#include "mocap/sim/simulated_camera.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "mocap/eval/alloc_counter.h"
#include "sim_poses.h"

namespace mocap::sim {
namespace {

// The T-pose swaying sideways, so consecutive frames differ.
FunctionPoses swaying() {
  return FunctionPoses(
      [](double t) {
        Joints3 p = test::tpose();
        for (auto& j : p) j.x() += static_cast<float>(30 * std::sin(2 * t));
        return p;
      },
      10.0);
}

SimulatedCamera make_camera(const CameraOptions& o, const PoseSource& poses) {
  auto camera = SimulatedCamera::create(o, poses);
  EXPECT_TRUE(camera.ok()) << camera.error();
  return std::move(camera).value();
}

TEST(SimulatedCamera, TheSameSeedGivesTheSameFramesAndAnotherSeedOtherNoise) {
  const auto poses = swaying();
  CameraOptions o;
  auto a = make_camera(o, poses), b = make_camera(o, poses);
  o.seed = 2;
  auto c = make_camera(o, poses);
  cv::Mat fa = a.allocate_frame(), fb = b.allocate_frame(), fc = c.allocate_frame();
  FrameTruth ta = a.allocate_truth(), tb = b.allocate_truth(), tc = c.allocate_truth();
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(a.capture(fa, ta).ok());
    ASSERT_TRUE(b.capture(fb, tb).ok());
    ASSERT_TRUE(c.capture(fc, tc).ok());
    EXPECT_EQ(cv::norm(fa, fb, cv::NORM_INF), 0) << "frame " << i;
    EXPECT_GT(cv::norm(fa, fc, cv::NORM_L1) / static_cast<double>(fa.total()), 0.5);
    EXPECT_EQ(ta.joints2[index(Joint::head)], tc.joints2[index(Joint::head)]);
  }
}

TEST(SimulatedCamera, WithoutTheDancerDrawnFramesShowTheHallAndTheTruthIsStillHers) {
  const auto poses = swaying();
  CameraOptions o;
  auto drawn = make_camera(o, poses);
  o.draw_dancer = false;
  auto hall = make_camera(o, poses);
  cv::Mat fd = drawn.allocate_frame(), fh = hall.allocate_frame();
  FrameTruth td = drawn.allocate_truth(), th = hall.allocate_truth();
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(drawn.capture(fd, td).ok());
    ASSERT_TRUE(hall.capture(fh, th).ok());
    EXPECT_EQ(td.joints2, th.joints2) << "frame " << i;
    EXPECT_EQ(td.joints3, th.joints3) << "frame " << i;
    EXPECT_EQ(cv::countNonZero(th.labels), 0) << "frame " << i;
    // The same sensor noise: the frames differ only where the dancer is (and the blur's pixel
    // beside her).
    cv::Mat dancer;
    cv::dilate(td.labels != 0, dancer, cv::Mat(), cv::Point(-1, -1), 2);
    ASSERT_GT(cv::countNonZero(dancer), 1000) << "frame " << i;
    EXPECT_EQ(cv::norm(fd, fh, cv::NORM_INF, dancer == 0), 0) << "frame " << i;
    EXPECT_GT(cv::norm(fd, fh, cv::NORM_L1, dancer) / cv::countNonZero(dancer), 10)
        << "frame " << i;
  }
}

TEST(SimulatedCamera, Yuv420AndBgrShowTheSamePicture) {
  const auto poses = swaying();
  CameraOptions o;
  auto bgr_camera = make_camera(o, poses);
  o.format = PixelFormat::yuv420;
  auto yuv_camera = make_camera(o, poses);
  cv::Mat bgr = bgr_camera.allocate_frame(), yuv = yuv_camera.allocate_frame(), back;
  ASSERT_EQ(yuv.rows, 720);
  ASSERT_EQ(yuv.type(), CV_8UC1);
  FrameTruth t1 = bgr_camera.allocate_truth(), t2 = yuv_camera.allocate_truth();
  ASSERT_TRUE(bgr_camera.capture(bgr, t1).ok());
  ASSERT_TRUE(yuv_camera.capture(yuv, t2).ok());
  cv::cvtColor(yuv, back, cv::COLOR_YUV2BGR_I420);
  cv::Mat diff;
  cv::absdiff(bgr, back, diff);
  const cv::Scalar mean = cv::mean(diff);
  for (int k = 0; k < 3; ++k) EXPECT_LT(mean[k], 3.0) << "channel " << k;
  // Luma within a rounding step of OpenCV's; chroma differs only by 2x2 averaging vs sampling.
  cv::Mat opencv_yuv;
  cv::cvtColor(bgr, opencv_yuv, cv::COLOR_BGR2YUV_I420);
  EXPECT_LE(cv::norm(yuv.rowRange(0, 480), opencv_yuv.rowRange(0, 480), cv::NORM_INF), 1);
  EXPECT_LT(cv::norm(yuv.rowRange(480, 720), opencv_yuv.rowRange(480, 720), cv::NORM_L1) /
                (240.0 * 640.0),
            1.5);
  EXPECT_EQ(cv::norm(t1.labels, t2.labels, cv::NORM_INF), 0);
}

TEST(SimulatedCamera, ADroppedFrameIsSkippedAndTheClockJumps) {
  const auto poses = swaying();
  CameraOptions o;
  o.sensor.drop_frames = {3};
  auto camera = make_camera(o, poses);
  cv::Mat f = camera.allocate_frame();
  FrameTruth t = camera.allocate_truth();
  const std::int64_t expected[] = {0, 1, 2, 4, 5};
  for (std::int64_t seq : expected) {
    ASSERT_TRUE(camera.capture(f, t).ok());
    EXPECT_EQ(t.sequence, seq);
    EXPECT_DOUBLE_EQ(t.timestamp_s, static_cast<double>(seq) / 30.0);
    EXPECT_DOUBLE_EQ(t.pose_time_s, t.timestamp_s);
    EXPECT_FALSE(t.repeated);
  }
}

TEST(SimulatedCamera, ARepeatedFrameShowsThePreviousExposureAgain) {
  const auto poses = swaying();
  CameraOptions o;
  o.sensor.repeat_frames = {3};
  auto camera = make_camera(o, poses);
  cv::Mat f = camera.allocate_frame(), previous;
  FrameTruth t = camera.allocate_truth();
  for (int seq = 0; seq < 5; ++seq) {
    ASSERT_TRUE(camera.capture(f, t).ok());
    EXPECT_EQ(t.sequence, seq);
    EXPECT_EQ(t.repeated, seq == 3);
    if (seq == 3) {
      EXPECT_EQ(cv::norm(f, previous, cv::NORM_INF), 0);
      EXPECT_DOUBLE_EQ(t.pose_time_s, 2 / 30.0);
      EXPECT_DOUBLE_EQ(t.timestamp_s, 3 / 30.0);
    } else if (seq > 0) {
      EXPECT_GT(cv::norm(f, previous, cv::NORM_INF), 0);
    }
    f.copyTo(previous);
  }
}

TEST(SimulatedCamera, DropAndRepeatProbabilitiesAreRoughlyMet) {
  const auto poses = swaying();
  CameraOptions o;
  o.width = 64;
  o.height = 48;
  o.sensor.drop_probability = 0.1;
  o.sensor.repeat_probability = 0.1;
  auto camera = make_camera(o, poses);
  cv::Mat f = camera.allocate_frame();
  FrameTruth t = camera.allocate_truth();
  int repeats = 0;
  constexpr int kFrames = 2000;
  for (int i = 0; i < kFrames; ++i) {
    ASSERT_TRUE(camera.capture(f, t).ok());
    repeats += t.repeated;
  }
  // Binomial spread at n = 2000, p = 0.1: one s.d. is under 0.007.
  const double drops = static_cast<double>(t.sequence + 1 - kFrames);
  EXPECT_NEAR(drops / static_cast<double>(t.sequence + 1), 0.1, 0.025);
  EXPECT_NEAR(repeats / static_cast<double>(kFrames), 0.1, 0.025);
}

TEST(SimulatedCamera, CaptureAllocatesNothingAfterConstruction) {
  const auto poses = swaying();
  for (PixelFormat format : {PixelFormat::bgr, PixelFormat::yuv420}) {
    CameraOptions o;
    o.format = format;
    o.sensor.repeat_frames = {4};
    o.sensor.drop_frames = {6};
    auto camera = make_camera(o, poses);
    cv::Mat f = camera.allocate_frame();
    FrameTruth t = camera.allocate_truth();
    ASSERT_TRUE(camera.capture(f, t).ok());  // warm-up (OpenCV's first-call set-up)
    const std::int64_t before = eval::allocation_count();
    for (int i = 0; i < 20; ++i) ASSERT_TRUE(camera.capture(f, t).ok());
    EXPECT_EQ(eval::allocation_count() - before, 0) << "format " << static_cast<int>(format);
  }
}

TEST(SimulatedCamera, NoiseHasTheConfiguredSpreadAndLightingDriftsSlightly) {
  const StillPose still(test::tpose(), 10);
  CameraOptions o;
  o.sensor.noise_sigma = 4;
  o.sensor.drift = 0;
  o.sensor.blur = false;
  o.look.textured_background = false;
  auto camera = make_camera(o, still);
  cv::Mat f = camera.allocate_frame();
  FrameTruth t = camera.allocate_truth();
  ASSERT_TRUE(camera.capture(f, t).ok());
  cv::Mat diff;
  f.convertTo(diff, CV_32FC3);
  cv::Mat clean;
  camera.renderer().image().convertTo(clean, CV_32FC3);
  cv::Scalar mean, stddev;
  cv::meanStdDev(diff - clean, mean, stddev, t.labels == 0);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(stddev[k], 4.0, 0.4) << "channel " << k;

  o.sensor.drift = 0.05f;
  auto drifting = make_camera(o, still);
  float lo = 10, hi = 0;
  for (double time = 0; time < 20; time += 0.1) {
    lo = std::min(lo, drifting.gain_at(time));
    hi = std::max(hi, drifting.gain_at(time));
  }
  EXPECT_GE(lo, 0.95f);
  EXPECT_LE(hi, 1.05f);
  EXPECT_GT(hi - lo, 0.03f);
}

TEST(SimulatedCamera, TruthScalesWithTheImageSizeAndMarksVisibleJoints) {
  const StillPose still(test::tpose(), 1);
  CameraOptions o;
  o.width = 1280;
  o.height = 960;
  auto camera = make_camera(o, still);
  cv::Mat f = camera.allocate_frame();
  FrameTruth t = camera.allocate_truth();
  ASSERT_TRUE(camera.capture(f, t).ok());
  const Eigen::Vector2f head = test::image_of(test::tpose()[index(Joint::head)]);
  EXPECT_NEAR(t.joints2[index(Joint::head)].x(), 2 * head.x(), 1e-3);
  EXPECT_NEAR(t.joints2[index(Joint::head)].y(), 2 * head.y(), 1e-3);
  EXPECT_TRUE(t.legs);
  for (int j = 0; j < kJointCount; ++j) EXPECT_TRUE(t.visible[j]) << j;
}

TEST(SimulatedCamera, APinholeCameraEnlargesADancerNearerItAndHerParts) {
  Joints3 near = test::tpose();
  for (auto& j : near) j.z() += 100;
  const StillPose still(near, 1);
  CameraOptions o;
  o.sensor.noise_sigma = 0;
  auto ortho_camera = make_camera(o, still);
  o.pinhole_distance_px = 1000;
  auto camera = make_camera(o, still);
  cv::Mat f = camera.allocate_frame();
  FrameTruth t = camera.allocate_truth(), ortho = ortho_camera.allocate_truth();
  ASSERT_TRUE(camera.capture(f, t).ok());
  ASSERT_TRUE(ortho_camera.capture(f, ortho).ok());
  const auto span = [](const Joints2& j) {
    return j[index(Joint::left_wrist)].x() - j[index(Joint::right_wrist)].x();
  };
  EXPECT_NEAR(span(t.joints2) / span(ortho.joints2), 1000.0 / 900.0, 1e-4);
  // The 3D truth stays the orthographic pose.
  for (int j = 0; j < kJointCount; ++j) EXPECT_EQ(t.joints3[j], ortho.joints3[j]) << j;
  // The face is drawn larger too: its area by about the square.
  const auto face_area = [](const FrameTruth& truth) {
    return cv::countNonZero(truth.labels == static_cast<int>(PartLabel::skin_head));
  };
  EXPECT_NEAR(static_cast<double>(face_area(t)) / face_area(ortho), std::pow(1000.0 / 900.0, 2),
              0.05);
}

TEST(SimulatedCamera, BadOptionsAndBuffersAreRejectedByName) {
  const StillPose still(test::tpose(), 1);
  auto expect_error = [&still](CameraOptions o, const std::string& word) {
    auto camera = SimulatedCamera::create(o, still);
    ASSERT_FALSE(camera.ok()) << word;
    EXPECT_NE(camera.error().find(word), std::string::npos) << camera.error();
  };
  CameraOptions o;
  o.width = 15;
  expect_error(o, "width");
  o = {};
  o.height = 481;
  expect_error(o, "height");
  o = {};
  o.fps = 0;
  expect_error(o, "fps");
  o = {};
  o.sensor.noise_sigma = -1;
  expect_error(o, "noise");
  o = {};
  o.look.light_level = 0;
  expect_error(o, "light");
  o = {};
  o.sensor.drop_probability = 0.9;
  expect_error(o, "drop");

  auto camera = make_camera(CameraOptions{}, still);
  cv::Mat small(10, 10, CV_8UC3);
  FrameTruth t = camera.allocate_truth();
  const Status s = camera.capture(small, t);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("frame buffer"), std::string::npos) << s.error();
  cv::Mat f = camera.allocate_frame();
  FrameTruth unallocated;
  EXPECT_FALSE(camera.capture(f, unallocated).ok());
}

TEST(Appearance, SkinTonesAndCostumeColoursByNameAndClearErrors) {
  ASSERT_GE(skin_palette().size(), 8U);
  for (std::size_t i = 1; i < skin_palette().size(); ++i)
    EXPECT_LT(skin_palette()[i].luma, skin_palette()[i - 1].luma);  // lightest first
  EXPECT_TRUE(skin_tone("light").ok());
  EXPECT_TRUE(skin_tone("dark").ok());
  EXPECT_EQ(*skin_tone("0"), skin_palette()[0].bgr);
  auto bad = skin_tone("beige");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().find("light, medium, dark"), std::string::npos);
  EXPECT_FALSE(skin_tone("99").ok());
  EXPECT_EQ(*costume_colour("#102030"), cv::Vec3b(0x30, 0x20, 0x10));
  EXPECT_TRUE(costume_colour("green").ok());
  EXPECT_FALSE(costume_colour("#12").ok());
  EXPECT_NE(costume_colour("tartan").error().find("magenta"), std::string::npos);
}

}  // namespace
}  // namespace mocap::sim
