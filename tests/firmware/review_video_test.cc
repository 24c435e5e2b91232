// The browser's review video: review.avi (MJPG) to review.mp4 (H.264), whole or not at all; the
// idle-priority worker that makes them (queue, scan, cancel, finish); `mocap serve` making them.
#include "mocap/firmware/review_video.h"

#include <sched.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <sys/resource.h>
#include <sys/wait.h>

#include "box_test_support.h"
#include "emulation.h"
#include "mocap/firmware/take_files.h"

namespace mocap::firmware {
namespace {

using namespace testing;
namespace fs = std::filesystem;

// A take folder with take.json (complete or not) and a review.avi of `frames` frames: a disc
// moving over a gradient, and the frame number written, so that frames differ.
fs::path make_take(const fs::path& dir, int frames, bool complete = true, int width = 320,
                   int height = 240, double fps = 25) {
  fs::create_directories(dir);
  write_text(dir / kTakeJson, nlohmann::json{{"complete", complete}, {"frame_rate", fps}}.dump());
  cv::VideoWriter out((dir / kReviewVideo).string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                      fps, cv::Size(width, height));
  EXPECT_TRUE(out.isOpened());
  cv::Mat image(height, width, CV_8UC3);
  for (int i = 0; i < frames; ++i) {
    for (int y = 0; y < height; ++y)
      image.row(y).setTo(cv::Scalar(y * 255 / height, 80, 255 - y * 255 / height));
    cv::circle(image, cv::Point(10 + (i * 7) % (width - 20), height / 2), 12,
               cv::Scalar(0, 255, 255), cv::FILLED);
    cv::putText(image, std::to_string(i), cv::Point(10, 30), cv::FONT_HERSHEY_SIMPLEX, 0.8,
                cv::Scalar(255, 255, 255), 2);
    out.write(image);
  }
  return dir;
}

struct ReadBack {
  int frames = 0;
  cv::Size size;
  double fps = 0;
};

// Decodes every frame (not the header's count).
ReadBack read_back(const fs::path& video) {
  cv::VideoCapture in(video.string(), cv::CAP_FFMPEG);
  ReadBack r;
  if (!in.isOpened()) return r;
  r.fps = in.get(cv::CAP_PROP_FPS);
  cv::Mat frame;
  while (in.read(frame) && !frame.empty()) {
    r.size = frame.size();
    ++r.frames;
  }
  return r;
}

bool nothing_left(const fs::path& take) {
  return !fs::exists(take / kBrowserVideo) && !fs::exists(take / kBrowserVideoTemp);
}

TEST(BrowserVideo, AMjpgAviBecomesAnH264Mp4WithItsFramesSizeAndRate) {
  const auto take = make_take(scratch_dir() / "take-20261224-180000", 40);
  const auto r = make_browser_video(take.string());
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r->frames, 40);
  const ReadBack back = read_back(take / kBrowserVideo);
  EXPECT_EQ(back.frames, 40);
  EXPECT_EQ(back.size, cv::Size(320, 240));
  EXPECT_NEAR(back.fps, 25, 0.01);
  // H.264: OpenCV 4.6 (Debian 12) reports the track's tag, avc1; 4.10 (Debian 13) the codec, h264.
  cv::VideoCapture in((take / kBrowserVideo).string(), cv::CAP_FFMPEG);
  const int fourcc = static_cast<int>(in.get(cv::CAP_PROP_FOURCC));
  EXPECT_TRUE(fourcc == cv::VideoWriter::fourcc('a', 'v', 'c', '1') ||
              fourcc == cv::VideoWriter::fourcc('h', '2', '6', '4'))
      << fourcc;
  EXPECT_FALSE(fs::exists(take / kBrowserVideoTemp));
  // A browser reads the container's first bytes: an ISO MP4 ("ftyp" at offset 4).
  EXPECT_EQ(read_text(take / kBrowserVideo).substr(4, 4), "ftyp");
}

TEST(BrowserVideo, ACorruptAviIsAnErrorNamingItAndLeavesNoVideo) {
  const auto take = scratch_dir() / "take-20261224-180000";
  fs::create_directories(take);
  write_text(take / kReviewVideo, std::string(50000, 'x'));
  const auto r = make_browser_video(take.string());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find((take / kReviewVideo).string()), std::string::npos) << r.error();
  EXPECT_TRUE(nothing_left(take));
}

TEST(BrowserVideo, AnAviCutBeforeItsFirstFrameIsAnErrorNamingIt) {
  const auto take = make_take(scratch_dir() / "take-20261224-180000", 10);
  fs::resize_file(take / kReviewVideo, 2000);  // the headers, no whole frame
  const auto r = make_browser_video(take.string());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find((take / kReviewVideo).string()), std::string::npos) << r.error();
  EXPECT_TRUE(nothing_left(take));
}

TEST(BrowserVideo, AnAviCutMidwayByAPowerCutGivesTheFramesItHolds) {
  const auto take = make_take(scratch_dir() / "take-20261224-180000", 40);
  fs::resize_file(take / kReviewVideo, fs::file_size(take / kReviewVideo) / 2);
  const auto r = make_browser_video(take.string());
  ASSERT_TRUE(r.ok()) << r.error();
  const ReadBack back = read_back(take / kBrowserVideo);
  EXPECT_EQ(back.frames, r->frames);
  EXPECT_GT(back.frames, 5);
  EXPECT_LT(back.frames, 40);
}

TEST(BrowserVideo, AMissingAviIsAnErrorNamingIt) {
  const auto take = scratch_dir() / "take-20261224-180000";
  fs::create_directories(take);
  const auto r = make_browser_video(take.string());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find((take / kReviewVideo).string()), std::string::npos) << r.error();
  EXPECT_TRUE(nothing_left(take));
}

TEST(BrowserVideo, ACancelLeavesNoVideoAndNoTemporary) {
  const auto take = make_take(scratch_dir() / "take-20261224-180000", 10);
  const std::atomic<bool> cancel{true};
  const auto r = make_browser_video(take.string(), &cancel);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error(), "cancelled");
  EXPECT_TRUE(nothing_left(take));
}

TEST(BrowserVideo, OnlyClosedTakesWithAnAviAndNoMp4NeedOne) {
  const auto dir = scratch_dir();
  EXPECT_TRUE(needs_browser_video(make_take(dir / "a", 2).string()));
  EXPECT_FALSE(needs_browser_video(make_take(dir / "b", 2, /*complete=*/false).string()));
  const auto made = make_take(dir / "c", 2);
  write_text(made / kBrowserVideo, "x");
  EXPECT_FALSE(needs_browser_video(made.string()));
  const auto no_avi = make_take(dir / "d", 2);
  fs::remove(no_avi / kReviewVideo);
  EXPECT_FALSE(needs_browser_video(no_avi.string()));
  EXPECT_FALSE(needs_browser_video((dir / "no-such-take").string()));
}

// Collects the worker's lines (called on its thread).
struct Lines {
  std::mutex mutex;
  std::vector<std::string> lines;
  ReviewVideoWorker::Options options() {
    ReviewVideoWorker::Options o;
    o.log = [this](const std::string& line) {
      std::lock_guard lock(mutex);
      lines.push_back(line);
    };
    return o;
  }
  std::string all() {
    std::lock_guard lock(mutex);
    std::string s;
    for (const auto& l : lines) s += l + "\n";
    return s;
  }
};

TEST(ReviewVideoWorker, FinishMakesEveryQueuedTakeAndLogsIt) {
  const auto dir = scratch_dir();
  const auto a = make_take(dir / "take-20261224-180000", 12);
  const auto b = make_take(dir / "take-20261224-190000", 8);
  Lines lines;
  ReviewVideoWorker worker(lines.options());
  EXPECT_TRUE(worker.enqueue(a.string()));
  EXPECT_TRUE(worker.enqueue(b.string()));
  EXPECT_TRUE(worker.enqueue(a.string()));  // queued twice: made once
  worker.finish();
  EXPECT_EQ(read_back(a / kBrowserVideo).frames, 12);
  EXPECT_EQ(read_back(b / kBrowserVideo).frames, 8);
  const std::string log = lines.all();
  EXPECT_NE(log.find("review video ready: " + a.string()), std::string::npos) << log;
  EXPECT_NE(log.find("review video ready: " + b.string()), std::string::npos) << log;
  EXPECT_EQ(log.find("review video ready: " + a.string()),
            log.rfind("review video ready: " + a.string()));
  EXPECT_FALSE(worker.enqueue(a.string()));  // stopped
}

TEST(ReviewVideoWorker, AFailureIsLoggedNamingTheTakeAndWhy) {
  const auto dir = scratch_dir();
  const auto take = make_take(dir / "take-20261224-180000", 4);
  write_text(take / kReviewVideo, "not a video");
  Lines lines;
  ReviewVideoWorker worker(lines.options());
  worker.enqueue(take.string());
  worker.finish();
  const std::string log = lines.all();
  EXPECT_NE(
      log.find("review video failed: " + take.string() + ": " + (take / kReviewVideo).string()),
      std::string::npos)
      << log;
  EXPECT_TRUE(nothing_left(take));
}

TEST(ReviewVideoWorker, AScanMakesTheClosedTakesWithoutOneAndRemovesStaleTemporaries) {
  const auto dir = scratch_dir();
  const auto old_take = make_take(dir / "take-20261224-180000", 6);
  const auto new_take = make_take(dir / "take-20261224-190000", 6);
  write_text(new_take / kBrowserVideoTemp, "cut off by a power cut");
  const auto open_take = make_take(dir / "take-20261224-200000", 6, /*complete=*/false);
  const auto made = make_take(dir / "take-20261224-170000", 6);
  write_text(made / kBrowserVideo, "made already");
  write_text(made / kBrowserVideoTemp, "stale");
  Lines lines;
  ReviewVideoWorker worker(lines.options());
  worker.scan(dir.string());
  worker.finish();
  EXPECT_EQ(read_back(old_take / kBrowserVideo).frames, 6);
  EXPECT_EQ(read_back(new_take / kBrowserVideo).frames, 6);
  EXPECT_TRUE(nothing_left(open_take));
  EXPECT_EQ(read_text(made / kBrowserVideo), "made already");
  for (const auto& t : {old_take, new_take, made}) EXPECT_FALSE(fs::exists(t / kBrowserVideoTemp));
  const std::string log = lines.all();
  EXPECT_NE(log.find("2 take(s)"), std::string::npos) << log;
  EXPECT_LT(log.find("ready: " + new_take.string()), log.find("ready: " + old_take.string()))
      << "newest first\n"
      << log;
}

TEST(ReviewVideoWorker, CancelAbandonsTheVideoInProgressAndLeavesNoTemporary) {
  const auto take = make_take(scratch_dir() / "take-20261224-180000", 300, true, 640, 480, 30);
  Lines lines;
  ReviewVideoWorker worker(lines.options());
  worker.enqueue(take.string());
  // Cancel once the encode has begun (its temporary exists).
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(take / kBrowserVideoTemp) && !fs::exists(take / kBrowserVideo) &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20))
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_FALSE(fs::exists(take / kBrowserVideo)) << "the encode ended before the cancel";
  worker.cancel();  // checked between frames: the encode ends unfinished (not "ready")
  EXPECT_TRUE(nothing_left(take));
  EXPECT_NE(lines.all().find("review video cancelled: " + take.string()), std::string::npos)
      << lines.all();
}

TEST(ReviewVideoWorker, MakesVideosAtIdlePriority) {
  const auto take = make_take(scratch_dir() / "take-20261224-180000", 2);
  std::atomic<int> policy{-1}, nice_value{0};
  std::atomic<bool> logged{false};
  ReviewVideoWorker::Options options;
  options.log = [&](const std::string&) {  // on the worker's thread, after the video is made
    policy = ::sched_getscheduler(0);
    nice_value = ::getpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()));
    logged = true;
  };
  ReviewVideoWorker worker(options);
  worker.enqueue(take.string());
  const auto t0 = std::chrono::steady_clock::now();
  while (!logged && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_TRUE(logged);
  EXPECT_TRUE(policy == SCHED_IDLE || nice_value == 19) << policy << " " << nice_value;
  EXPECT_EQ(worker.priority(), policy == SCHED_IDLE ? "SCHED_IDLE" : "nice 19");
  worker.cancel();
}

TEST(ReviewVideoWorker, WithoutALogCallbackTheLinesWaitForTheOwner) {
  const auto take = make_take(scratch_dir() / "take-20261224-180000", 2);
  ReviewVideoWorker worker(ReviewVideoWorker::Options{});
  EXPECT_TRUE(worker.take_messages().empty());
  worker.enqueue(take.string());
  worker.finish();
  const auto lines = worker.take_messages();
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].rfind("review video ready: " + take.string(), 0), 0u) << lines[0];
  EXPECT_TRUE(worker.take_messages().empty());
}

TEST(ReviewVideoWorker, AFullQueueRefusesAndSaysSo) {
  const auto dir = scratch_dir();
  Lines lines;
  auto options = lines.options();
  options.capacity = 2;
  ReviewVideoWorker worker(options);
  // A long first job keeps the queue from draining while the rest are pushed.
  const auto big = make_take(dir / "take-20261224-180000", 200, true, 640, 480, 30);
  worker.enqueue(big.string());
  int accepted = 0;
  for (int i = 0; i < 6; ++i) accepted += worker.enqueue((dir / std::to_string(i)).string());
  EXPECT_LT(accepted, 6);
  EXPECT_NE(lines.all().find("review video not queued: "), std::string::npos) << lines.all();
  worker.cancel();
}

}  // namespace
}  // namespace mocap::firmware

namespace mocap::firmware {
namespace {

// Starts `mocap serve` on `takes` (its stdout and stderr into files in `dir`); returns its pid,
// or -1 when it exits at once (a build without the web server: the reason in *why).
struct Served {
  pid_t pid = -1;
  std::filesystem::path out, err;
};

Served serve(const std::filesystem::path& dir, const std::filesystem::path& takes,
             const std::string& extra) {
  Served s{-1, dir / "serve.out", dir / "serve.err"};
  const std::string password = (dir / "password").string();
  const std::string passwd =
      "printf 'x\\n' | " MOCAP_CLI_COMMAND " passwd " + password + " >/dev/null 2>&1";
  if (std::system(passwd.c_str()) != 0) return s;
  const std::string command = std::string("exec ") + MOCAP_CLI_COMMAND + " serve --takes " +
                              takes.string() + " --password-file " + password +
                              " --bind 127.0.0.1 --port 0 " + extra + " >" + s.out.string() +
                              " 2>" + s.err.string();
  s.pid = ::fork();
  if (s.pid == 0) {
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return s;
}

void stop(const Served& s) {
  ::kill(s.pid, SIGTERM);
  int status = 0;
  ::waitpid(s.pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
}

// Waits until `pred` or `seconds` pass.
template <typename Pred>
bool wait_for(Pred pred, double seconds) {
  const auto t0 = std::chrono::steady_clock::now();
  while (!pred()) {
    if (std::chrono::steady_clock::now() - t0 > std::chrono::duration<double>(seconds))
      return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

TEST(MocapServeVideo, TakesWithoutAnMp4GetOneInTheBackgroundAndItSaysSo) {
  const auto dir = scratch_dir();
  const auto take = make_take(dir / "takes" / "take-20261224-180000", 20);
  const Served s = serve(dir, dir / "takes", "");
  ASSERT_GT(s.pid, 0);
  const bool made = wait_for(
      [&] {
        return fs::exists(take / kBrowserVideo) ||
               read_text(s.err).find("built without") != std::string::npos;
      },
      60);
  // The line comes after the rename.
  wait_for([&] { return read_text(s.out).find("ready") != std::string::npos; }, 10);
  const std::string err = read_text(s.err);
  if (err.find("built without the web server") != std::string::npos) GTEST_SKIP() << err;
  ASSERT_TRUE(made) << read_text(s.out) << err;
  stop(s);
  EXPECT_EQ(read_back(take / kBrowserVideo).frames, 20);
  const std::string out = read_text(s.out);
  EXPECT_NE(out.find("takes without review.mp4 get one in the background"), std::string::npos)
      << out;
  EXPECT_NE(out.find("review video ready: " + take.string()), std::string::npos) << out;
}

TEST(MocapServeVideo, NoVideoLeavesTheTakesAsTheyAre) {
  if (test::kUnderEmulation) GTEST_SKIP() << test::kTooSlowUnderEmulation;
  const auto dir = scratch_dir();
  const auto take = make_take(dir / "takes" / "take-20261224-180000", 4);
  const Served s = serve(dir, dir / "takes", "--no-video");
  ASSERT_GT(s.pid, 0);
  ASSERT_TRUE(
      wait_for([&] { return read_text(s.err).find("on http://") != std::string::npos; }, 30))
      << read_text(s.err);
  // A 4-frame video takes well under a second to make when it is made.
  std::this_thread::sleep_for(std::chrono::seconds(2));
  stop(s);
  EXPECT_TRUE(nothing_left(take));
  EXPECT_EQ(read_text(s.out).find("background"), std::string::npos) << read_text(s.out);
}

}  // namespace
}  // namespace mocap::firmware
