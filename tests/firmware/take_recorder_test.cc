// The take recorder on its own, in front of a real take writer: row N is frame N whatever the
// joints source's delay, frames before the take and frames without joints, the dancer-lost
// bookkeeping, flushes, calibration, one take after another, and the review video.
#include "mocap/firmware/take_recorder.h"

#include <filesystem>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/videoio.hpp>

#include "box_test_support.h"
#include "mocap/firmware/take_files.h"
#include "mocap/platform/dancer_motion.h"

namespace mocap::firmware {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::take_json;

constexpr std::int64_t kFirstSequence = 1000;  // the camera's counter at the take's first frame
constexpr float kStepPx = 0.5f;                // the dancer moves this far right every frame

// The calibration pose in the image (v down, feet near the bottom), moved kStepPx right per
// camera frame so that a row says which frame's joints it holds.
const Joints2& calibration_pose() {
  static const Joints2 pose = [] {
    auto dancer = platform::DancerMotion::from_bvh(
        testing::read_text(std::string(MOCAP_FIXTURES_DIR) + "/cmu_05_02.bvh"), {});
    EXPECT_TRUE(dancer.ok()) << dancer.error();
    Joints2 p = testing::project(dancer->calibration_pose());
    float bottom = -1e9f, centre = 0;
    for (const auto& j : p) bottom = std::max(bottom, j.y());
    for (const auto& j : p) centre += j.x() / static_cast<float>(p.size());
    for (auto& j : p) j += Eigen::Vector2f(320 - centre, 450 - bottom);
    return p;
  }();
  return pose;
}

TrackedFrame tracked(std::int64_t sequence, bool found = true) {
  TrackedFrame f;
  f.sequence = sequence;
  f.found = found;
  if (!found) return f;
  f.joints = calibration_pose();
  for (auto& j : f.joints) j.x() += kStepPx * static_cast<float>(sequence - kFirstSequence);
  f.confidence.fill(0.9f);
  return f;
}

// What a delayed source still holds at the end of a take.
class HeldBack final : public JointsSource {
 public:
  explicit HeldBack(std::vector<TrackedFrame> held) : held_(std::move(held)) {}
  bool locate(const platform::FrameView&, TrackedFrame&) override { return false; }
  bool flush(TrackedFrame& out) override {
    if (next_ == held_.size()) return false;
    out = held_[next_++];
    return true;
  }
  const char* name() const override { return "held-back"; }

 private:
  std::vector<TrackedFrame> held_;
  std::size_t next_ = 0;
};

struct Frame {
  cv::Mat image;
  platform::FrameView view;
  Frame(int w, int h) : image(h, w, CV_8UC3, cv::Scalar(90, 90, 90)) {
    view.width = w;
    view.height = h;
    view.planes[0] = image.data;
    view.strides[0] = static_cast<int>(image.step);
  }
};

BoxConfig test_config(bool review_video = false) {
  BoxConfig c;
  c.take.review_video = review_video;
  c.camera.width = 640;
  c.camera.height = 480;
  return c;
}

WriterOptions writer_options(const BoxConfig& c) {
  WriterOptions o;
  o.width = c.camera.width;
  o.height = c.camera.height;
  return o;
}

struct Recording {
  BoxConfig config;
  TakeWriter writer;
  TakeRecorder recorder;
  Frame frame;
  explicit Recording(const BoxConfig& c, int delay = 0)
      : config(c),
        writer(writer_options(c)),
        recorder(c, {}, delay, writer),
        frame(c.camera.width, c.camera.height) {}
  // Take frame k (camera sequence kFirstSequence + k, t = k / fps).
  std::int64_t add_frame(std::int64_t k, bool marked = false) {
    frame.view.sequence = kFirstSequence + k;
    return recorder.add_frame(frame.view, static_cast<double>(k) / config.camera.fps, marked);
  }
};

std::vector<Joints2Row> rows2(const fs::path& take) {
  auto rows = read_joints2d_csv((take / kJoints2dCsv).string(), BodyKind::full);
  EXPECT_TRUE(rows.ok()) << rows.error();
  return rows.ok() ? *rows : std::vector<Joints2Row>{};
}

TEST(TakeRecorder, RowNHoldsFrameNsJointsBehindADelayedSource) {
  const auto take = testing::scratch_dir() / "take";
  constexpr int kDelay = 3, kFrames = 60;
  Recording r(test_config(), kDelay);
  r.recorder.begin(take.string(), {{"body", "full"}, {"frame_rate", 30}});
  EXPECT_TRUE(r.recorder.active());
  for (std::int64_t k = 0; k < kFrames; ++k) {
    EXPECT_EQ(r.add_frame(k), k);
    // The source's joints are kDelay frames old: the first ones are of frames before the take.
    r.recorder.add_joints(tracked(kFirstSequence + k - kDelay));
  }
  EXPECT_EQ(r.recorder.frames(), kFrames);
  EXPECT_EQ(r.recorder.frames_2d(), kFrames - kDelay);
  std::vector<TrackedFrame> held;
  for (int i = kDelay; i > 0; --i) held.push_back(tracked(kFirstSequence + kFrames - i));
  HeldBack source(held);
  r.recorder.finish(&source, {{"stop_reason", "button"}});
  EXPECT_FALSE(r.recorder.active());
  EXPECT_EQ(r.recorder.frames_2d(), kFrames);
  r.writer.wait_idle();

  const auto rows = rows2(take);
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(kFrames));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].frame, static_cast<std::int64_t>(i));
    EXPECT_NEAR(rows[i].t, static_cast<double>(i) / 30, 1e-4);
    EXPECT_NEAR(rows[i].joints[0].x() - calibration_pose()[0].x(), kStepPx * static_cast<float>(i),
                0.006f)
        << "row " << i << " holds another frame's joints";
    EXPECT_NEAR(rows[i].confidence[0], 0.9f, 1e-3f);
  }
  json doc = take_json(take);
  EXPECT_TRUE(doc["complete"].get<bool>());
  EXPECT_EQ(doc["frames"], kFrames);
  EXPECT_EQ(doc["frames_3d"], kFrames) << "the decoder's last frames are in";
  EXPECT_EQ(doc["stop_reason"], "button");
  EXPECT_EQ(doc["dancer_lost"]["frames"], 0);
}

TEST(TakeRecorder, AFrameWithoutJointsGetsARowWithZeroConfidence) {
  const auto take = testing::scratch_dir() / "take";
  Recording r(test_config());
  r.recorder.begin(take.string(), {});
  for (std::int64_t k = 0; k < 12; ++k) {
    r.add_frame(k);
    if (k != 4 && k < 10) r.recorder.add_joints(tracked(kFirstSequence + k));  // 4 never comes
  }
  r.recorder.finish(nullptr, {});  // 10 and 11 still without joints
  r.writer.wait_idle();
  const auto rows = rows2(take);
  ASSERT_EQ(rows.size(), 12u);
  for (std::int64_t k : {4, 10, 11}) {
    EXPECT_EQ(rows[static_cast<std::size_t>(k)].frame, k);
    EXPECT_EQ(rows[static_cast<std::size_t>(k)].confidence[0], 0.0f) << "frame " << k;
  }
  EXPECT_NEAR(rows[5].joints[0].x() - calibration_pose()[0].x(), 5 * kStepPx, 0.006f);
  json lost = take_json(take)["dancer_lost"];
  EXPECT_EQ(lost["frames"], 3);
  ASSERT_EQ(lost["spans"].size(), 2u);
  EXPECT_EQ(lost["spans"][0]["first_frame"], 4);
  EXPECT_EQ(lost["spans"][1]["first_frame"], 10);
  EXPECT_EQ(lost["spans"][1]["frames"], 2);
}

TEST(TakeRecorder, TheDancerLostSpansSayWhenAndHowLong) {
  const auto take = testing::scratch_dir() / "take";
  Recording r(test_config());
  r.recorder.begin(take.string(), {});
  for (std::int64_t k = 0; k < 30; ++k) {
    r.add_frame(k);
    const bool lost = (k >= 10 && k < 15) || k == 20 || k == 21;
    r.recorder.add_joints(tracked(kFirstSequence + k, !lost));
  }
  r.recorder.finish(nullptr, {});
  r.writer.wait_idle();
  json lost = take_json(take)["dancer_lost"];
  EXPECT_EQ(lost["frames"], 7);
  EXPECT_NEAR(lost["seconds"].get<double>(), 7 / 30.0, 1e-9);
  ASSERT_EQ(lost["spans"].size(), 2u);
  EXPECT_EQ(lost["spans"][0]["first_frame"], 10);
  EXPECT_EQ(lost["spans"][0]["frames"], 5);
  EXPECT_NEAR(lost["spans"][0]["start_s"].get<double>(), 10 / 30.0, 1e-9);
  EXPECT_EQ(lost["spans"][1]["first_frame"], 20);
  EXPECT_EQ(lost["spans"][1]["frames"], 2);
  EXPECT_EQ(lost["spans_not_listed"], 0);
}

TEST(TakeRecorder, LostSpansPastTheListAreCountedNotListed) {
  const auto take = testing::scratch_dir() / "take";
  Recording r(test_config());
  r.recorder.begin(take.string(), {});
  constexpr int kSpans = 70;  // one lost frame every other frame
  for (std::int64_t k = 0; k < 2 * kSpans; ++k) {
    r.add_frame(k);
    r.recorder.add_joints(tracked(kFirstSequence + k, k % 2 == 0));
  }
  r.recorder.finish(nullptr, {});
  r.writer.wait_idle();
  json lost = take_json(take)["dancer_lost"];
  EXPECT_EQ(lost["frames"], kSpans);
  EXPECT_EQ(lost["spans"].size(), 64u);
  EXPECT_EQ(lost["spans_not_listed"], kSpans - 64);
  EXPECT_EQ(lost["spans"][63]["first_frame"], 127);
  EXPECT_EQ(lost["spans"][63]["frames"], 1);
}

TEST(TakeRecorder, FlushesTheWriterEveryFlushInterval) {
  const auto take = testing::scratch_dir() / "take";
  BoxConfig c = test_config();
  c.take.flush_interval_s = 0.5;
  Recording r(c);
  r.recorder.begin(take.string(), {});
  for (std::int64_t k = 0; k < 15; ++k) {
    r.add_frame(k);
    r.recorder.add_joints(tracked(kFirstSequence + k));
  }
  r.add_frame(15);  // t = 0.5 s: the rows so far go to disk
  r.writer.wait_idle();
  EXPECT_EQ(count_complete_rows((take / kJoints2dCsv).string()), 15);
  r.recorder.finish(nullptr, {});
}

TEST(TakeRecorder, SendsTheCalibrationToTakeJsonOnceDecided) {
  const auto take = testing::scratch_dir() / "take";
  Recording r(test_config());
  r.recorder.begin(take.string(), {{"calibration", {{"pending", true}}}});
  std::int64_t k = 0;
  for (; k < 120 && !r.recorder.calibration_decided(); ++k) {
    r.add_frame(k);
    TrackedFrame held_still = tracked(kFirstSequence);
    held_still.sequence = kFirstSequence + k;
    r.recorder.add_joints(held_still);
  }
  ASSERT_TRUE(r.recorder.calibration_decided()) << "after " << k << " frames";
  EXPECT_TRUE(r.recorder.calibration().calibrated);
  r.writer.wait_idle();
  json c = take_json(take)["calibration"];
  EXPECT_TRUE(c["calibrated"].get<bool>());
  EXPECT_FALSE(c.contains("pending"));
  const Joints2& pose = calibration_pose();
  const float forearm = (pose[index(Joint::left_wrist)] - pose[index(Joint::left_elbow)]).norm();
  ASSERT_TRUE(c["link_lengths_px"].is_object());
  EXPECT_EQ(c["link_lengths_px"].size(), static_cast<std::size_t>(link_count(BodyKind::full)));
  const std::string link = link_name(3);
  ASSERT_EQ(kLinks[3].child, Joint::left_wrist);
  EXPECT_NEAR(c["link_lengths_m"][link].get<double>() / c["metres_per_pixel"].get<double>(),
              c["link_lengths_px"][link].get<double>(), 1e-6);
  EXPECT_NEAR(c["link_lengths_px"][link].get<double>(), forearm, 0.02 * forearm);
  r.recorder.finish(nullptr, {});
}

TEST(TakeRecorder, EachTakeStartsAtFrameZeroWithItsOwnBookkeeping) {
  const auto dir = testing::scratch_dir();
  Recording r(test_config());
  r.recorder.begin((dir / "a").string(), {});
  for (std::int64_t k = 0; k < 20; ++k) {
    r.add_frame(k);
    r.recorder.add_joints(tracked(kFirstSequence + k, k >= 5));  // lost for 5 frames
  }
  r.recorder.finish(nullptr, {});
  // The second take's frames come later from the camera.
  r.recorder.begin((dir / "b").string(), {});
  EXPECT_EQ(r.recorder.frames(), 0);
  for (std::int64_t k = 0; k < 10; ++k) {
    r.frame.view.sequence = kFirstSequence + 100 + k;
    EXPECT_EQ(r.recorder.add_frame(r.frame.view, static_cast<double>(k) / 30, false), k);
    r.recorder.add_joints(tracked(kFirstSequence + 100 + k));
  }
  r.recorder.finish(nullptr, {});
  r.writer.wait_idle();
  EXPECT_EQ(take_json(dir / "a")["dancer_lost"]["frames"], 5);
  json b = take_json(dir / "b");
  EXPECT_EQ(b["frames"], 10);
  EXPECT_EQ(b["dancer_lost"]["frames"], 0);
  const auto rows = rows2(dir / "b");
  ASSERT_EQ(rows.size(), 10u);
  EXPECT_EQ(rows[0].frame, 0);
  EXPECT_EQ(r.writer.takes_closed(), 2);
}

TEST(TakeRecorder, OutsideATakeJointsAndFinishDoNothing) {
  const auto dir = testing::scratch_dir();
  Recording r(test_config());
  r.recorder.add_joints(tracked(kFirstSequence));
  r.recorder.finish(nullptr, {});
  r.writer.wait_idle();
  EXPECT_FALSE(r.recorder.active());
  EXPECT_EQ(r.recorder.frames_2d(), 0);
  EXPECT_EQ(r.writer.takes_closed(), 0);
}

TEST(TakeRecorder, TheReviewVideoPairsEachImageWithItsDelayedJoints) {
  const auto take = testing::scratch_dir() / "take";
  constexpr int kDelay = 3, kFrames = 20;
  Recording r(test_config(/*review_video=*/true), kDelay);
  r.recorder.begin(take.string(), {});
  for (std::int64_t k = 0; k < kFrames; ++k) {
    r.add_frame(k, /*marked=*/k == 7);
    r.recorder.add_joints(tracked(kFirstSequence + k - kDelay));
    r.writer.wait_idle();  // no frame dropped for want of a free slot
  }
  std::vector<TrackedFrame> held;
  for (int i = kDelay; i > 0; --i) held.push_back(tracked(kFirstSequence + kFrames - i));
  HeldBack source(held);
  r.recorder.finish(&source, {});
  r.writer.wait_idle();
  EXPECT_EQ(r.writer.stats().video_dropped, 0);
  cv::VideoCapture in((take / kReviewVideo).string());
  ASSERT_TRUE(in.isOpened());
  int n = 0;
  for (cv::Mat m; in.read(m);) ++n;
  EXPECT_EQ(n, kFrames);
}

TEST(TakeRecorder, TakeStartDocSaysWhatTheTakeIs) {
  BoxConfig c = test_config();
  c.camera.width = 1280;
  c.camera.height = 720;
  c.body = BodyKind::upper;
  TakeInfo info;
  info.software_version = "9.9";
  info.frame_rate = 60;
  info.camera = "cam0";
  info.joints_source = "network";
  json doc = take_start_doc(c, info);
  EXPECT_EQ(doc["resolution"], json::array({1280, 720}));
  EXPECT_EQ(doc["body"], "upper");
  EXPECT_EQ(doc["frame_rate"], 60);
  EXPECT_EQ(doc["camera"], "cam0");
  EXPECT_EQ(doc["joints_source"], "network");
  EXPECT_TRUE(doc["calibration"]["pending"].get<bool>());
  EXPECT_EQ(doc["config"]["camera"]["width"], 1280);
}

}  // namespace
}  // namespace mocap::firmware
