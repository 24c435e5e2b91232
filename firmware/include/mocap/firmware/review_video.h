// The review video a phone's browser plays: review.mp4 (H.264 in MP4, through OpenCV's FFmpeg
// writer, fourcc avc1), made from a closed take's review.avi (MJPG, which browsers do not play),
// after the take closes and off the frame loop (ReviewVideoWorker: one thread at idle priority).
// review.mp4 exists only whole: it is written under a temporary name, read back, synced, renamed.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "mocap/core/result.h"

namespace mocap::firmware {

inline constexpr const char* kBrowserVideo = "review.mp4";
// The temporary: hidden, and ending in .mp4, from which FFmpeg picks the container.
inline constexpr const char* kBrowserVideoTemp = ".review.partial.mp4";

struct BrowserVideoStats {
  long long frames = 0;
  int width = 0;
  int height = 0;
  double fps = 0;
};

// Makes DIR/review.mp4 from DIR/review.avi: every frame of the AVI that decodes (a take cut by a
// power cut keeps the frames it has), at the AVI's frame rate and size. `cancel` is checked after
// every frame. On any failure or a cancel no review.mp4 and no temporary is left and the error
// names the file: an AVI that does not open or has no frame, no H.264 encoder, a video that does
// not read back whole (a full disk), a failed sync or rename; "cancelled" when cancelled. An
// existing review.mp4 is replaced. Blocks for the whole encode; allocates. Thread-safe for
// different folders.
Result<BrowserVideoStats> make_browser_video(const std::string& take_dir,
                                             const std::atomic<bool>* cancel = nullptr);

// True when `take_dir` is a closed take (take.json says "complete": true) with a review.avi and
// no review.mp4 yet.
bool needs_browser_video(const std::string& take_dir);

// One thread that makes review.mp4 for the take folders it is given, in order, at idle priority
// (SCHED_IDLE for the thread, else nice 19; the encoder's own threads inherit it), so that it
// only takes CPU time nothing else wants. enqueue, scan and take_messages may be called from any
// thread (they allocate, once per take), cancel and finish from the owner's.
class ReviewVideoWorker {
 public:
  struct Options {
    std::size_t capacity = 64;  // queued requests; beyond it a request is refused (logged)
    // Lines such as "review video ready: DIR" / "review video failed: DIR: why", called on the
    // worker's thread. Unset: the lines wait for take_messages().
    std::function<void(const std::string& line)> log;
  };

  explicit ReviewVideoWorker(Options options);
  ~ReviewVideoWorker();  // cancel()
  ReviewVideoWorker(const ReviewVideoWorker&) = delete;
  ReviewVideoWorker& operator=(const ReviewVideoWorker&) = delete;

  // Queues a take folder (one that just closed). False when the queue is full or stopped.
  bool enqueue(const std::string& take_dir);
  // Queues a look through `takes_dir` (done on the worker's thread): stale temporaries are
  // removed and every take that needs_browser_video() is made, newest first.
  bool scan(const std::string& takes_dir);
  // Stops within a frame: the video in progress is abandoned (its temporary removed), the queue
  // dropped; joins the thread. Idempotent.
  void cancel();
  // Makes everything queued, then stops. The thread is stopped at once and the rest (the video
  // in progress again, then the queue) is made on the caller's thread at its priority, so that a
  // simulation does not wait for an idle thread on a busy machine. Idempotent.
  void finish();
  // The lines logged since the last call, when Options::log is unset. Cheap when there are none.
  std::vector<std::string> take_messages();
  // How the thread's priority was lowered: "SCHED_IDLE", "nice 19" or "" (neither worked, or the
  // thread has not got that far yet).
  std::string priority() const;

 private:
  struct Job {
    std::string dir;
    bool scan = false;
  };
  void run();
  void run_job(const Job& job);
  void make(const std::string& dir);
  void do_scan(const std::string& takes_dir);
  void log(const std::string& line);
  bool push(Job job);
  void stop(bool hand_over);

  Options options_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Job> queue_;           // under mutex_
  bool stopped_ = false;            // under mutex_: no more jobs accepted
  std::vector<std::string> lines_;  // under mutex_
  std::string priority_;            // under mutex_
  std::atomic<bool> cancel_{false};
  std::atomic<bool> hand_over_{false};  // cancel_ for finish(): the job goes back to the queue
  std::atomic<bool> has_lines_{false};
  std::thread thread_;
};

}  // namespace mocap::firmware
