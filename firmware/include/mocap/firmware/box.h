// The box: the frame loop wiring a camera, buttons and LEDs, a joints source, the take pipeline
// and the take writer, driven by the state machine. The same loop runs on the board (libcamera,
// libgpiod, steady clock) and in simulation (sim camera and GPIO, simulated clock).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mocap/firmware/box_control.h"
#include "mocap/firmware/config.h"
#include "mocap/firmware/joints_source.h"
#include "mocap/firmware/led_patterns.h"
#include "mocap/firmware/review_video.h"
#include "mocap/firmware/state_machine.h"
#include "mocap/firmware/take_naming.h"
#include "mocap/firmware/take_recorder.h"
#include "mocap/firmware/take_writer.h"
#include "mocap/platform/camera.h"
#include "mocap/platform/clock.h"
#include "mocap/platform/debounce.h"
#include "mocap/platform/gpio.h"

namespace mocap::firmware {

struct BoxDevices {
  platform::Camera* camera = nullptr;  // nullptr: no camera (the box shows FAULT)
  std::string camera_error;            // why there is none
  // Looks for a camera again when there was none at start-up (every camera.retry_interval_s):
  // a box that boots before its camera is ready, or whose cable is seated after power-on. The
  // camera stays the caller's. Unset: no camera means FAULT until a restart.
  std::function<Result<platform::Camera*>()> find_camera;
  platform::Gpio* gpio = nullptr;
  const platform::Clock* clock = nullptr;
  JointsSource* joints = nullptr;  // nullptr only with a setup_error
  // Why the box cannot work (a data file failed to load at start-up): it shows FAULT, logs this,
  // starts no camera and records nothing, until it is restarted or shut down.
  std::string setup_error;
  std::vector<const UnaryCost*> unary_costs;  // the decoder's pose priors (not owned)
  std::string prior_path;                     // where the learned prior came from (take.json)
  // The web server's side (not owned): its RECORD and MARK taps are read with the buttons, and
  // the box's state is published to it every loop. nullptr: no web server.
  BoxControl* control = nullptr;
};

struct BoxHooks {
  // Called every loop with the current time (simulated faults).
  std::function<void(std::int64_t now_ns)> on_tick;
  // True when the run should end (the end of a scenario); SIGTERM/SIGINT do the same.
  std::function<bool(std::int64_t now_ns)> done;
  // Simulation: the writer runs in lockstep with simulated time (see WriterOptions).
  bool lockstep = false;
  // Prints state changes and events ("[  12.345] state recording"). Default: stdout.
  std::function<void(const char* line)> log;
  // Waits `ns` while there is no camera to pace the loop. Unset: sleeps (the board); the
  // simulation moves its clock instead.
  std::function<void(std::int64_t ns)> wait_without_camera;
  // Frame-loop allocation checks: called after each processed frame.
  std::function<void(std::int64_t frame_index)> after_frame;
};

struct BoxStats {
  std::int64_t frames = 0;   // frames processed
  std::int64_t dropped = 0;  // frames the camera dropped
  std::int64_t takes = 0;
  double frame_us_mean = 0;  // processing time per frame (joints source, decoder, writer)
  double frame_us_max = 0;
  double frame_us_p99 = 0;  // to the histogram's 100 us, up to its last bin (kFrameTimeBins)
  std::int64_t writer_overruns = 0;
};

class Box {
 public:
  // Allocates everything the frame loop uses.
  Box(const BoxConfig& config, BoxDevices devices, BoxHooks hooks);
  ~Box();

  // Runs until shutdown (hold RECORD), a signal, or hooks.done. Returns the exit status.
  int run();
  // Async-signal-safe: asks the loop to finish the take and stop.
  static void request_stop();
  BoxStats stats() const { return stats_; }
  TakeWriter& writer() { return *writer_; }
  BoxState state() const { return machine_.state(); }

 private:
  void log(const char* format, ...) const;
  void set_state_logged();
  void perform(Action a, std::int64_t t_ns, const char* reason);
  void start_take(std::int64_t t_ns);
  void stop_take(const char* reason);
  void process(const platform::FrameView& frame);
  void take_frame(const platform::FrameView& frame);
  void note_calibration();
  double frame_time_p99_us() const;
  void retry_camera(std::int64_t now);
  void find_camera(std::int64_t now);
  void read_buttons(std::int64_t now);
  void read_web_presses(std::int64_t now);
  void set_fault_reason(const char* what, const std::string& detail);
  void publish_status(std::int64_t now);
  void update_leds(std::int64_t now);
  std::string next_closed_take_dir();
  void log_review_videos();

  BoxConfig config_;
  BoxDevices devices_;
  BoxHooks hooks_;
  BoxStateMachine machine_;
  BoxState logged_state_ = BoxState::starting;
  std::unique_ptr<TakeWriter> writer_;
  std::unique_ptr<TakeRecorder> recorder_;
  // review.mp4 for phones, made after each take closes (take.browser_video); null when off.
  std::unique_ptr<ReviewVideoWorker> review_videos_;
  std::array<platform::Debouncer, platform::kButtonCount> debouncers_;
  std::array<platform::ButtonEdge, 64> edges_{};
  TrackedFrame tracked_{};
  LedInputs leds_{};
  std::array<bool, platform::kLedCount> led_state_{};
  bool leds_set_ = false;

  // The take in progress.
  bool recording_ = false;
  std::int64_t take_start_ns_ = 0;
  std::int64_t take_dropped_start_ = 0;
  std::array<std::int64_t, 256> pending_marks_{};  // press times waiting for their frame
  int pending_mark_count_ = 0;
  std::int64_t marks_ = 0;
  std::int64_t marks_not_kept_ = 0;  // presses beyond pending_marks_ (a camera stalled for long)
  std::int64_t takes_closed_seen_ = 0;

  std::int64_t start_ns_ = 0;
  std::int64_t wall_start_ms_ = 0;  // system clock at start, for take names
  std::int64_t last_frame_ns_ = 0;
  std::int64_t last_found_ns_ = INT64_MIN / 2;
  std::int64_t last_dropped_ = 0;
  bool stalled_ = false;
  std::int64_t next_camera_retry_ns_ = 0;  // after a camera loss, or none at start-up
  BoxStats stats_{};
  double frame_us_sum_ = 0;
  // Frames by processing time, 100 us a bin (the last: that and slower), for the p99.
  static constexpr std::size_t kFrameTimeBins = 1000;
  std::array<std::int64_t, kFrameTimeBins> frame_time_bins_{};
  std::string last_take_dir_;
  std::deque<std::string> closing_take_dirs_;  // stopped, not yet closed by the writer
  BoxStatus status_{};                         // what publish_status() hands to devices_.control
};

}  // namespace mocap::firmware
