// The browser's review video and the thread that makes it (see review_video.h).
#include "mocap/firmware/review_video.h"

#include <fcntl.h>
#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <sys/resource.h>

#include "mocap/firmware/take_files.h"

namespace mocap::firmware {
namespace {

// Removes the temporary unless the video was kept.
struct TempFile {
  std::string path;
  bool kept = false;
  ~TempFile() {
    if (!kept) std::remove(path.c_str());
  }
};

Status sync_path(const std::string& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) return Error{path + ": " + std::strerror(errno)};
  const int r = ::fsync(fd);
  const int e = errno;
  ::close(fd);
  if (r != 0) return Error{path + ": sync: " + std::strerror(e)};
  return Ok{};
}

Result<BrowserVideoStats> encode(const std::string& take_dir, const std::atomic<bool>* cancel) {
  const std::string avi = take_dir + "/" + kReviewVideo;
  const std::string mp4 = take_dir + "/" + kBrowserVideo;
  TempFile temp{take_dir + "/" + kBrowserVideoTemp};

  cv::VideoCapture in;
  in.open(avi, cv::CAP_FFMPEG);
  if (!in.isOpened()) return Error{avi + ": cannot be read as a video (missing, corrupt or cut)"};
  cv::Mat frame;
  if (!in.read(frame) || frame.empty())
    return Error{avi + ": no frame can be read from it (corrupt or cut)"};
  BrowserVideoStats stats;
  stats.fps = in.get(cv::CAP_PROP_FPS);
  stats.width = frame.cols;
  stats.height = frame.rows;
  if (!(stats.fps > 0 && stats.fps <= 1000)) return Error{avi + ": no frame rate in its header"};

  cv::VideoWriter out;
  out.open(temp.path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'), stats.fps,
           frame.size());
  if (!out.isOpened())
    return Error{temp.path +
                 ": OpenCV's FFmpeg writer cannot write H.264 (avc1) MP4 there (no H.264 encoder, "
                 "or the folder is not writable)"};
  do {
    if (cancel && cancel->load()) return Error{"cancelled"};
    if (frame.size() != cv::Size(stats.width, stats.height) || frame.type() != CV_8UC3)
      return Error{avi + ": frame " + std::to_string(stats.frames) + " differs in size or type"};
    out.write(frame);
    ++stats.frames;
  } while (in.read(frame) && !frame.empty());
  out.release();  // writes the index (moov) last: FFmpeg writes nothing more after a failed write
  in.release();

  // VideoWriter::write reports nothing: a video that reads back with every frame was written
  // whole (a full disk loses at least the index at the end).
  cv::VideoCapture check(temp.path, cv::CAP_FFMPEG);
  const double written = check.isOpened() ? check.get(cv::CAP_PROP_FRAME_COUNT) : -1;
  check.release();
  if (written != static_cast<double>(stats.frames)) {
    std::ostringstream s;
    s << temp.path << ": the written video does not read back whole (" << written << " of "
      << stats.frames << " frames; disk full?)";
    return Error{s.str()};
  }
  if (auto s = sync_path(temp.path, O_RDONLY); !s) return Error{s.error()};
  if (std::rename(temp.path.c_str(), mp4.c_str()) != 0)
    return Error{mp4 + ": cannot rename " + kBrowserVideoTemp + " to it: " + std::strerror(errno)};
  temp.kept = true;
  if (auto s = sync_path(take_dir, O_RDONLY | O_DIRECTORY); !s) return Error{s.error()};
  return stats;
}

}  // namespace

Result<BrowserVideoStats> make_browser_video(const std::string& take_dir,
                                             const std::atomic<bool>* cancel) {
  try {
    return encode(take_dir, cancel);
  } catch (const cv::Exception& e) {  // the temporary is gone already (TempFile)
    return Error{take_dir + "/" + kReviewVideo + ": OpenCV: " + e.what()};
  }
}

bool needs_browser_video(const std::string& take_dir) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(take_dir + "/" + kReviewVideo, ec) ||
      std::filesystem::exists(take_dir + "/" + kBrowserVideo, ec))
    return false;
  std::ifstream in(take_dir + "/" + kTakeJson, std::ios::binary);
  if (!in) return false;
  const auto doc = nlohmann::json::parse(in, nullptr, false);
  if (!doc.is_object()) return false;
  const auto complete = doc.find("complete");
  return complete != doc.end() && complete->is_boolean() && complete->get<bool>();
}

ReviewVideoWorker::ReviewVideoWorker(Options options) : options_(std::move(options)) {
  thread_ = std::thread([this] { run(); });
}

ReviewVideoWorker::~ReviewVideoWorker() { cancel(); }

bool ReviewVideoWorker::push(Job job) {
  std::string refused;
  {
    std::lock_guard lock(mutex_);
    if (stopped_) return false;
    if (queue_.size() < options_.capacity) {
      queue_.push_back(std::move(job));
      wake_.notify_one();
      return true;
    }
  }
  log("review video not queued: " + job.dir + ": " + std::to_string(options_.capacity) +
      " requests wait already (made at the next start)");
  return false;
}

bool ReviewVideoWorker::enqueue(const std::string& take_dir) { return push({take_dir, false}); }

bool ReviewVideoWorker::scan(const std::string& takes_dir) { return push({takes_dir, true}); }

void ReviewVideoWorker::stop(bool hand_over) {
  {
    std::lock_guard lock(mutex_);
    stopped_ = true;
    hand_over_.store(hand_over);
    cancel_.store(true);
    if (!hand_over) queue_.clear();
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void ReviewVideoWorker::cancel() { stop(false); }

void ReviewVideoWorker::finish() {
  if (!thread_.joinable()) return;
  stop(true);
  // The thread is gone: what it left (the job in progress first) is made here.
  cancel_.store(false);
  std::deque<Job> rest;
  {
    std::lock_guard lock(mutex_);
    rest.swap(queue_);
  }
  for (const Job& job : rest) run_job(job);
}

std::vector<std::string> ReviewVideoWorker::take_messages() {
  std::vector<std::string> lines;
  if (!has_lines_.load()) return lines;
  std::lock_guard lock(mutex_);
  lines.swap(lines_);
  has_lines_.store(false);
  return lines;
}

std::string ReviewVideoWorker::priority() const {
  std::lock_guard lock(mutex_);
  return priority_;
}

void ReviewVideoWorker::log(const std::string& line) {
  if (options_.log) return options_.log(line);
  std::lock_guard lock(mutex_);
  lines_.push_back(line);
  has_lines_.store(true);
}

void ReviewVideoWorker::run() {
  // Idle priority for this thread (Linux: only when no other thread wants the CPU; its I/O gets
  // the idle class too). Threads it starts (the encoder's) inherit it.
  sched_param param{};
  std::string priority;
  if (::pthread_setschedparam(::pthread_self(), SCHED_IDLE, &param) == 0)
    priority = "SCHED_IDLE";
  else if (::setpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()), 19) == 0)
    priority = "nice 19";
  {
    std::lock_guard lock(mutex_);
    priority_ = priority;
  }
  for (;;) {
    Job job;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return !queue_.empty() || stopped_; });
      if (cancel_.load() || queue_.empty()) return;
      job = std::move(queue_.front());
      queue_.pop_front();
    }
    run_job(job);
    if (cancel_.load()) {
      // finish(): the caller makes it again (what was done is skipped then).
      std::lock_guard lock(mutex_);
      if (hand_over_.load()) queue_.push_front(std::move(job));
      return;
    }
  }
}

void ReviewVideoWorker::run_job(const Job& job) {
  if (job.scan)
    do_scan(job.dir);
  else
    make(job.dir);
}

void ReviewVideoWorker::make(const std::string& dir) {
  // Made already (a take queued twice), or not a closed take with a review.avi: nothing to do.
  if (!needs_browser_video(dir)) return;
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = make_browser_video(dir, &cancel_);
  if (!r) {
    if (!cancel_.load())
      log("review video failed: " + dir + ": " + r.error());
    else if (!hand_over_.load())
      log("review video cancelled: " + dir + " (made at the next start)");
    return;
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  char detail[96];
  std::snprintf(detail, sizeof detail, " (%lld frames %dx%d, %.1f s)", r->frames, r->width,
                r->height, s);
  log("review video ready: " + dir + detail);
}

void ReviewVideoWorker::do_scan(const std::string& takes_dir) {
  std::vector<std::string> todo;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(takes_dir, ec)) {
    if (!e.is_directory(ec) || e.is_symlink(ec)) continue;
    const std::string dir = e.path().string();
    std::filesystem::remove(dir + "/" + kBrowserVideoTemp, ec);  // left by a cut-off encode
    if (needs_browser_video(dir)) todo.push_back(dir);
  }
  if (todo.empty()) return;
  std::sort(todo.rbegin(), todo.rend());  // newest first: take names sort by start time
  log("review video: " + std::to_string(todo.size()) + " take(s) of " + takes_dir +
      " to make, newest first");
  for (const auto& dir : todo) {
    if (cancel_.load()) return;
    make(dir);
  }
}

}  // namespace mocap::firmware
