// The take writer on its own: the files of a take and what is in them, flushes, closing and
// destroying with items queued, a full ring, a disk that refuses writes, and the review video.
#include "mocap/firmware/take_writer.h"

#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/videoio.hpp>
#include <sys/stat.h>

#include "box_test_support.h"
#include "mocap/firmware/take_files.h"

namespace mocap::firmware {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::read_text;
using testing::take_json;

// Frame f's joints: joint j at (f + j/100, 2f + 1) px, so that a row names its frame.
Joints2 joints2(std::int64_t f) {
  Joints2 px{};
  for (std::size_t j = 0; j < px.size(); ++j)
    px[j] = {static_cast<float>(f) + 0.01f * static_cast<float>(j),
             2.0f * static_cast<float>(f) + 1};
  return px;
}
Joints3 joints3(std::int64_t f) {
  Joints3 m{};
  for (std::size_t j = 0; j < m.size(); ++j)
    m[j] = {0.001f * static_cast<float>(f), 0.1f * static_cast<float>(j), -0.5f};
  return m;
}
std::array<float, kJointCount> confidence(float c) {
  std::array<float, kJointCount> a{};
  a.fill(c);
  return a;
}

TakeStart take_start(const fs::path& dir, bool review_video = false) {
  TakeStart s;
  s.dir = dir.string();
  s.doc = {{"body", "full"}, {"frame_rate", 30.0}, {"camera", "test"}};
  s.body = BodyKind::full;
  s.fps = 30;
  s.review_video = review_video;
  return s;
}

// Rows of frames [first, last), 2D and 3D, t = f / 30.
void push_rows(TakeWriter& w, std::int64_t first, std::int64_t last) {
  for (std::int64_t f = first; f < last; ++f) {
    const double t = static_cast<double>(f) / 30.0;
    EXPECT_TRUE(w.push_joints2d(f, t, joints2(f), confidence(0.75f)));
    EXPECT_TRUE(w.push_joints3d(f, t, joints3(f), confidence(0.5f)));
  }
}

std::int64_t rows_on_disk(const fs::path& take, const char* csv) {
  return count_complete_rows((take / csv).string());
}

TEST(TakeWriter, WritesEveryRowMarkerAndTheClosedTakeJson) {
  const auto take = testing::scratch_dir() / "take";
  TakeWriter w({});
  ASSERT_TRUE(w.open(take_start(take)));
  push_rows(w, 0, 40);
  ASSERT_TRUE(w.push_marker(12, 0.4));
  ASSERT_TRUE(w.push_marker(30, 1.0));
  ASSERT_TRUE(w.close({{"stop_reason", "button"}}));
  w.wait_idle();

  auto rows2 = read_joints2d_csv((take / kJoints2dCsv).string(), BodyKind::full);
  ASSERT_TRUE(rows2.ok()) << rows2.error();
  ASSERT_EQ(rows2->size(), 40u);
  const Joints2Row& r2 = (*rows2)[17];
  EXPECT_EQ(r2.frame, 17);
  EXPECT_NEAR(r2.t, 17 / 30.0, 1e-4);
  EXPECT_NEAR(r2.joints[3].x(), 17.03f, 0.006f);
  EXPECT_NEAR(r2.joints[3].y(), 35.0f, 0.006f);
  EXPECT_NEAR(r2.confidence[3], 0.75f, 1e-3f);
  auto rows3 = read_joints3d_csv((take / kJoints3dCsv).string(), BodyKind::full);
  ASSERT_TRUE(rows3.ok()) << rows3.error();
  ASSERT_EQ(rows3->size(), 40u);
  EXPECT_EQ((*rows3)[39].frame, 39);
  EXPECT_NEAR((*rows3)[39].joints[5].x(), 0.039f, 1e-6f);
  EXPECT_NEAR((*rows3)[39].joints[5].y(), 0.5f, 1e-6f);
  const auto markers = read_markers_csv((take / kMarkersCsv).string());
  ASSERT_EQ(markers.size(), 2u);
  EXPECT_EQ(markers[1].frame, 30);
  EXPECT_NEAR(markers[1].t, 1.0, 1e-4);

  json doc = take_json(take);
  EXPECT_TRUE(doc["complete"].get<bool>());
  EXPECT_FALSE(doc["recovered"].get<bool>());
  EXPECT_EQ(doc["camera"], "test");  // the start's fields are kept
  EXPECT_EQ(doc["stop_reason"], "button");
  EXPECT_EQ(doc["frames"], 40);
  EXPECT_EQ(doc["frames_3d"], 40);
  ASSERT_EQ(doc["markers"].size(), 2u);
  EXPECT_EQ(doc["markers"][0]["frame"], 12);
  EXPECT_EQ(doc["files"]["bvh"], kTakeBvh);
  EXPECT_NE(read_text(take / kTakeBvh).find("Frames: 40\n"), std::string::npos);
  EXPECT_FALSE(fs::exists(take / kReserveFile)) << "the reserve is given back at close";
  EXPECT_FALSE(w.disk_failed());
  EXPECT_EQ(w.last_close_error(), "");
  EXPECT_EQ(w.takes_closed(), 1);
  EXPECT_EQ(w.stats().rows_written, 80);
  EXPECT_EQ(w.stats().ring_overruns, 0);
}

TEST(TakeWriter, KeepsSpaceInReserveWhileTheTakeIsOpen) {
  const auto take = testing::scratch_dir() / "take";
  TakeWriter w({});
  ASSERT_TRUE(w.open(take_start(take)));
  w.wait_idle();
  ASSERT_TRUE(fs::exists(take / kReserveFile));
  EXPECT_FALSE(take_json(take)["complete"].get<bool>());
  // The CSVs start with their headers, on disk before any row.
  EXPECT_EQ(read_text(take / kJoints2dCsv), joints2d_header(BodyKind::full));
  EXPECT_EQ(read_text(take / kMarkersCsv), kMarkersHeader);
}

TEST(TakeWriter, AFlushPutsTheRowsOnDiskWhileTheTakeIsOpen) {
  const auto take = testing::scratch_dir() / "take";
  TakeWriter w({});
  ASSERT_TRUE(w.open(take_start(take)));
  push_rows(w, 0, 10);
  ASSERT_TRUE(w.push_marker(3, 0.1));
  ASSERT_TRUE(w.flush());
  w.wait_idle();
  EXPECT_EQ(rows_on_disk(take, kJoints2dCsv), 10);
  EXPECT_EQ(rows_on_disk(take, kJoints3dCsv), 10);
  EXPECT_EQ(read_markers_csv((take / kMarkersCsv).string()).size(), 1u);
  EXPECT_EQ(w.takes_closed(), 0);
}

TEST(TakeWriter, InLockstepAFlushReturnsWithTheRowsOnDisk) {
  const auto take = testing::scratch_dir() / "take";
  WriterOptions o;
  o.lockstep = true;
  TakeWriter w(o);
  ASSERT_TRUE(w.open(take_start(take)));
  push_rows(w, 0, 5);
  ASSERT_TRUE(w.flush());  // no wait_idle(): lockstep waits inside
  EXPECT_EQ(rows_on_disk(take, kJoints2dCsv), 5);
}

TEST(TakeWriter, SetCalibrationRewritesTakeJsonAtOnce) {
  const auto take = testing::scratch_dir() / "take";
  TakeWriter w({});
  ASSERT_TRUE(w.open(take_start(take)));
  ASSERT_TRUE(w.set_calibration({{"calibrated", true}, {"pose_frames", 12}}));
  w.wait_idle();
  json doc = take_json(take);
  EXPECT_FALSE(doc["complete"].get<bool>());
  EXPECT_EQ(doc["calibration"]["pose_frames"], 12);
  ASSERT_TRUE(w.close({}));
  w.wait_idle();
  doc = take_json(take);
  EXPECT_TRUE(doc["complete"].get<bool>());
  EXPECT_EQ(doc["calibration"]["pose_frames"], 12) << "kept through the close";
}

TEST(TakeWriter, DestroyedRightAfterCloseItStillClosesTheTake) {
  const auto take = testing::scratch_dir() / "take";
  {
    TakeWriter w({});
    ASSERT_TRUE(w.open(take_start(take)));
    push_rows(w, 0, 300);
    ASSERT_TRUE(w.push_marker(299, 299 / 30.0));
    ASSERT_TRUE(w.close({{"stop_reason", "shutdown"}}));
  }  // no wait_idle(): the destructor finishes what is queued
  json doc = take_json(take);
  EXPECT_TRUE(doc["complete"].get<bool>());
  EXPECT_EQ(doc["frames"], 300);
  EXPECT_EQ(doc["frames_3d"], 300);
  EXPECT_EQ(doc["markers"].size(), 1u);
  EXPECT_EQ(doc["stop_reason"], "shutdown");
}

TEST(TakeWriter, DestroyedWithATakeOpenItLeavesEveryQueuedRowForRecovery) {
  const auto take = testing::scratch_dir() / "take";
  {
    TakeWriter w({});
    ASSERT_TRUE(w.open(take_start(take)));
    push_rows(w, 0, 300);
  }
  EXPECT_EQ(rows_on_disk(take, kJoints2dCsv), 300);
  EXPECT_EQ(rows_on_disk(take, kJoints3dCsv), 300);
  EXPECT_FALSE(take_json(take)["complete"].get<bool>()) << "only close() completes a take";
}

TEST(TakeWriter, EveryRowItAcceptsIsWrittenAndEveryRefusalCounted) {
  const auto take = testing::scratch_dir() / "take";
  WriterOptions o;
  o.ring_items = 8;
  TakeWriter w(o);
  ASSERT_TRUE(w.open(take_start(take)));
  w.wait_idle();
  constexpr std::int64_t kPushed = 20000;
  std::vector<std::int64_t> accepted;
  for (std::int64_t f = 0; f < kPushed; ++f)
    if (w.push_joints2d(f, 0, joints2(f), confidence(1))) accepted.push_back(f);
  w.wait_idle();
  ASSERT_TRUE(w.close({}));
  w.wait_idle();
  EXPECT_EQ(w.stats().ring_overruns, kPushed - static_cast<std::int64_t>(accepted.size()));
  auto rows = read_joints2d_csv((take / kJoints2dCsv).string(), BodyKind::full);
  ASSERT_TRUE(rows.ok()) << rows.error();
  ASSERT_EQ(rows->size(), accepted.size());
  for (std::size_t i = 0; i < accepted.size(); ++i)
    ASSERT_EQ((*rows)[i].frame, accepted[i]) << "row " << i;
}

TEST(TakeWriter, AFullRingRefusesWithoutWaitingForTheDisk) {
  const auto dir = testing::scratch_dir();
  const auto take = dir / "take";
  fs::create_directories(take);
  // The writer thread blocks opening joints2d.csv (a FIFO nobody reads yet): the ring fills.
  const auto fifo = take / kJoints2dCsv;
  if (::mkfifo(fifo.c_str(), 0600) != 0) GTEST_SKIP() << "no FIFO here";
  WriterOptions o;
  o.ring_items = 4;
  TakeWriter w(o);
  ASSERT_TRUE(w.open(take_start(take)));
  int accepted = 0;
  for (std::int64_t f = 0; f < 100; ++f)
    accepted += w.push_joints2d(f, 0, joints2(f), confidence(1)) ? 1 : 0;
  EXPECT_LE(accepted, 4);
  EXPECT_EQ(w.stats().ring_overruns, 100 - accepted);
  // Let the writer go: a reader for the FIFO, kept open until the writer is done with it (no
  // SIGPIPE), and the name gone so that close() does not read from it.
  const int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  ASSERT_GE(reader, 0);
  fs::remove(fifo);
  w.wait_idle();  // the ring drains
  ASSERT_TRUE(w.close({}));
  w.wait_idle();
  ::close(reader);
  EXPECT_EQ(w.takes_closed(), 1);
}

TEST(TakeWriter, InLockstepAFullRingWaitsInsteadOfDropping) {
  const auto take = testing::scratch_dir() / "take";
  WriterOptions o;
  o.ring_items = 2;
  o.lockstep = true;
  TakeWriter w(o);
  ASSERT_TRUE(w.open(take_start(take)));
  push_rows(w, 0, 500);
  ASSERT_TRUE(w.close({}));
  EXPECT_EQ(w.stats().ring_overruns, 0);
  EXPECT_EQ(take_json(take)["frames"], 500);
}

TEST(TakeWriter, ADiskFullMidTakeKeepsTheRowsBeforeItAndStillClosesTheTake) {
  const auto take = testing::scratch_dir() / "take";
  TakeWriter w({});
  ASSERT_TRUE(w.open(take_start(take)));
  push_rows(w, 0, 20);
  ASSERT_TRUE(w.flush());
  w.inject_disk_full();
  push_rows(w, 20, 40);  // queued, refused by the disk
  ASSERT_TRUE(w.flush());
  w.wait_idle();
  EXPECT_TRUE(w.disk_failed());
  EXPECT_EQ(w.disk_error(), "joints2d.csv: No space left on device");
  EXPECT_EQ(w.stats().rows_written, 40);
  EXPECT_FALSE(fs::exists(take / kReserveFile)) << "the reserve is given back for the close";
  ASSERT_TRUE(w.close({{"stop_reason", "button"}}));
  w.wait_idle();
  EXPECT_EQ(w.last_close_error(), "");
  json doc = take_json(take);
  EXPECT_TRUE(doc["complete"].get<bool>());
  EXPECT_EQ(doc["stop_reason"], "disk_full");
  EXPECT_EQ(doc["disk_error"], "joints2d.csv: No space left on device");
  EXPECT_EQ(doc["frames"], 20);
  EXPECT_EQ(doc["frames_3d"], 20);
  EXPECT_TRUE(fs::exists(take / kTakeBvh));
}

TEST(TakeWriter, ARealWriteErrorIsReportedAndTheTakeStillCloses) {
  const auto take = testing::scratch_dir() / "take";
  fs::create_directories(take);
  // /dev/full refuses every write with ENOSPC, as a full card does.
  std::error_code ec;
  fs::create_symlink("/dev/full", take / kJoints2dCsv, ec);
  if (ec || !fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full here";
  TakeWriter w({});
  ASSERT_TRUE(w.open(take_start(take)));
  push_rows(w, 0, 10);
  w.wait_idle();
  EXPECT_TRUE(w.disk_failed());
  EXPECT_EQ(w.disk_error(), "joints2d.csv: No space left on device");
  EXPECT_EQ(w.stats().rows_written, 0) << "nothing written after the first error";
  EXPECT_FALSE(fs::exists(take / kReserveFile));
  // Reading /dev/full never ends: the take is closed without it.
  fs::remove(take / kJoints2dCsv);
  ASSERT_TRUE(w.close({}));
  w.wait_idle();
  EXPECT_EQ(w.last_close_error(), "");
  json doc = take_json(take);
  EXPECT_TRUE(doc["complete"].get<bool>());
  EXPECT_EQ(doc["stop_reason"], "disk_full");
  // The next take starts with a clean slate.
  const auto next = take.parent_path() / "next";
  ASSERT_TRUE(w.open(take_start(next)));
  w.wait_idle();
  EXPECT_FALSE(w.disk_failed());
  EXPECT_EQ(w.disk_error(), "");
}

TEST(TakeWriter, AFolderItCannotCreateIsADiskErrorNotACrash) {
  const auto dir = testing::scratch_dir();
  testing::write_text(dir / "a-file", "x");
  const auto take = dir / "a-file" / "take";  // a file where a folder should be (root or not)
  TakeWriter w({});
  ASSERT_TRUE(w.open(take_start(take)));
  push_rows(w, 0, 3);
  ASSERT_TRUE(w.close({}));
  w.wait_idle();
  EXPECT_TRUE(w.disk_failed());
  EXPECT_NE(w.disk_error().find("cannot create the take folder"), std::string::npos)
      << w.disk_error();
  EXPECT_NE(w.last_close_error(), "");
  EXPECT_EQ(w.stats().rows_written, 0);
  EXPECT_EQ(w.takes_closed(), 1);
}

// A w x h BGR frame of one colour.
struct SolidFrame {
  cv::Mat image;
  platform::FrameView view;
  SolidFrame(int w, int h) : image(h, w, CV_8UC3, cv::Scalar(40, 80, 120)) {
    view.format = platform::PixelFormat::bgr24;
    view.width = w;
    view.height = h;
    view.planes[0] = image.data;
    view.strides[0] = static_cast<int>(image.step);
  }
};

int video_frames(const fs::path& path) {
  cv::VideoCapture in(path.string());
  if (!in.isOpened()) return -1;
  int n = 0;
  cv::Mat m;
  while (in.read(m)) ++n;
  return n;
}

TEST(TakeWriter, TheReviewVideoHasTheCommittedFramesAndCountsTheOthersDropped) {
  const auto take = testing::scratch_dir() / "take";
  WriterOptions o;
  o.width = 64;
  o.height = 48;
  o.video_slots = 4;
  TakeWriter w(o);
  ASSERT_TRUE(w.open(take_start(take, /*review_video=*/true)));
  SolidFrame frame(64, 48);
  for (std::int64_t k = 0; k < 3; ++k) ASSERT_TRUE(w.stage_video(frame.view, k, 0, false));
  EXPECT_TRUE(w.commit_video(0, joints2(0), true));
  EXPECT_TRUE(w.commit_video(2, joints2(2), true));  // frame 1 is passed over
  EXPECT_FALSE(w.commit_video(3, joints2(3), true)) << "never staged";
  w.wait_idle();
  ASSERT_TRUE(w.push_video(frame.view, joints2(4), false, 0.1, true));
  ASSERT_TRUE(w.stage_video(frame.view, 5, 0, false));  // left at close
  ASSERT_TRUE(w.close({}));
  w.wait_idle();
  EXPECT_EQ(w.stats().video_dropped, 2);
  EXPECT_EQ(take_json(take)["files"]["review_video"], kReviewVideo);
  EXPECT_EQ(video_frames(take / kReviewVideo), 3);
}

TEST(TakeWriter, StagingMoreFramesThanSlotsOrAFrameOfTheWrongSizeIsADroppedFrame) {
  const auto take = testing::scratch_dir() / "take";
  WriterOptions o;
  o.width = 64;
  o.height = 48;
  o.video_slots = 2;
  TakeWriter w(o);
  ASSERT_TRUE(w.open(take_start(take, true)));
  SolidFrame frame(64, 48), wrong(32, 48);
  EXPECT_FALSE(w.stage_video(wrong.view, 0, 0, false));
  EXPECT_TRUE(w.stage_video(frame.view, 1, 0, false));
  EXPECT_TRUE(w.stage_video(frame.view, 2, 0, false));
  EXPECT_FALSE(w.stage_video(frame.view, 3, 0, false)) << "both slots hold staged frames";
  EXPECT_EQ(w.stats().video_dropped, 2);
  ASSERT_TRUE(w.close({}));
  w.wait_idle();
}

}  // namespace
}  // namespace mocap::firmware
