// The box's frame loop (see box.h).
#include "mocap/firmware/box.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <thread>

#include "mocap/core/anthropometry.h"

#ifndef MOCAP_VERSION
#define MOCAP_VERSION "unknown"
#endif

namespace mocap::firmware {
namespace {

std::atomic<bool> g_stop_requested{false};

constexpr std::int64_t kFrameWaitNs = 100 * platform::kNsPerMs;
constexpr std::int64_t kNoCameraWaitNs = 100 * platform::kNsPerMs;
// A dancer counts as tracked for this long after the last frame that found one.
constexpr std::int64_t kFoundHoldNs = 500 * platform::kNsPerMs;

}  // namespace

void Box::request_stop() { g_stop_requested.store(true); }

Box::Box(const BoxConfig& config, BoxDevices devices, BoxHooks hooks)
    : config_(config),
      devices_(std::move(devices)),
      hooks_(std::move(hooks)),
      machine_(platform::to_ns(config.gpio.hold_to_shutdown_s)),
      debouncers_{platform::Debouncer(platform::to_ns(config.gpio.debounce_ms * 1e-3)),
                  platform::Debouncer(platform::to_ns(config.gpio.debounce_ms * 1e-3))} {
  const int delay = devices_.joints ? devices_.joints->delay() : 0;
  WriterOptions wo;
  wo.width = config.camera.width;
  wo.height = config.camera.height;
  wo.lockstep = hooks_.lockstep;
  // Frames wait in their slots for their joints (the source's delay), then for the encoder.
  wo.video_slots = config.take.review_video ? 6 + delay : 0;
  writer_ = std::make_unique<TakeWriter>(wo);
  recorder_ = std::make_unique<TakeRecorder>(config, devices_.unary_costs, delay, *writer_);
  if (config.take.review_video && config.take.browser_video)
    review_videos_ = std::make_unique<ReviewVideoWorker>(ReviewVideoWorker::Options{});
  if (!hooks_.log)
    hooks_.log = [](const char* line) {
      std::fputs(line, stdout);
      std::fflush(stdout);
    };
}

Box::~Box() = default;

void Box::log(const char* format, ...) const {
  char line[512];
  const double t = platform::seconds(devices_.clock->now_ns() - start_ns_);
  int n = std::snprintf(line, sizeof line, "[%9.3f] ", t);
  va_list args;
  va_start(args, format);
  std::vsnprintf(line + n, sizeof line - static_cast<std::size_t>(n) - 1, format, args);
  va_end(args);
  n = static_cast<int>(std::strlen(line));
  line[n] = '\n';
  line[n + 1] = '\0';
  hooks_.log(line);
}

void Box::set_state_logged() {
  if (machine_.state() == logged_state_) return;
  logged_state_ = machine_.state();
  log("state %s", std::string(state_name(logged_state_)).c_str());
}

int Box::run() {
  // The flag is not cleared here: a SIGTERM that arrives while the box is still loading its models
  // must stop it too. It is consumed when run() returns, so a box run again in-process starts
  // clean.
  start_ns_ = devices_.clock->now_ns();
  wall_start_ms_ = std::chrono::duration_cast<std::chrono::milliseconds>(
                       std::chrono::system_clock::now().time_since_epoch())
                       .count();
  log("state starting (mocapbox %s, camera %s, gpio %s, joints from %s)", MOCAP_VERSION,
      devices_.camera ? devices_.camera->name().c_str() : "none", devices_.gpio->name().c_str(),
      devices_.joints ? devices_.joints->name() : "none");
  // Closed takes still without review.mp4: recovered after a power cut, or cut by a shutdown.
  if (review_videos_) review_videos_->scan(config_.output_dir);
  update_leds(devices_.clock->now_ns());
  const bool set_up = devices_.setup_error.empty() && devices_.joints;
  if (!set_up) {
    machine_.setup_failed();
    log("setup error: %s",
        devices_.setup_error.empty() ? "no joints source" : devices_.setup_error.c_str());
    set_fault_reason("setup error",
                     devices_.setup_error.empty() ? "no joints source" : devices_.setup_error);
  } else if (!devices_.camera) {
    machine_.camera_lost();
    log("camera error: %s", devices_.camera_error.c_str());
    set_fault_reason("camera error", devices_.camera_error);
  } else if (auto s = devices_.camera->start(); !s) {
    machine_.camera_lost();
    log("camera error: %s", s.error().c_str());
    set_fault_reason("camera error", s.error());
  } else {
    machine_.camera_started();
  }
  set_state_logged();
  last_frame_ns_ = devices_.clock->now_ns();
  publish_status(last_frame_ns_);
  // Taps from a page while the box was loading (it showed starting) start nothing later.
  if (devices_.control)
    for (int b = 0; b < platform::kButtonCount; ++b)
      devices_.control->take_presses(static_cast<platform::Button>(b));

  for (;;) {
    std::int64_t now = devices_.clock->now_ns();
    if (g_stop_requested.load()) {
      log("signal: finishing");
      perform(machine_.shutdown_requested(), now, "signal");
    } else if (hooks_.done && hooks_.done(now)) {
      log("scenario over");
      perform(machine_.shutdown_requested(), now, "scenario_end");
    }
    if (machine_.state() == BoxState::shutting_down) break;

    platform::FrameView frame;
    platform::FrameWait wait = platform::FrameWait::lost;
    if (!set_up)  // nothing to do but show FAULT and wait for a shutdown
      wait = platform::FrameWait::timeout;
    if (!set_up && hooks_.wait_without_camera)
      hooks_.wait_without_camera(kNoCameraWaitNs);
    else if (!set_up)
      std::this_thread::sleep_for(std::chrono::nanoseconds(kNoCameraWaitNs));
    else if (devices_.camera)  // paces the loop, also once lost (it waits, or moves simulated time)
      wait = devices_.camera->next_frame(frame, kFrameWaitNs);
    else if (hooks_.wait_without_camera)  // no camera at all: nothing else paces the loop
      hooks_.wait_without_camera(kNoCameraWaitNs);
    else
      std::this_thread::sleep_for(std::chrono::nanoseconds(kNoCameraWaitNs));
    now = devices_.clock->now_ns();
    read_buttons(now);
    perform(machine_.tick(now), now, "shutdown");

    if (wait == platform::FrameWait::frame) {
      last_frame_ns_ = now;
      if (stalled_) {
        stalled_ = false;
        log("camera running again");
      }
      process(frame);
      devices_.camera->release(frame);
    } else if (!set_up) {
      // No camera work while the box cannot track.
    } else if (wait == platform::FrameWait::timeout) {
      if (!stalled_ && now - last_frame_ns_ > platform::to_ns(config_.camera.stall_timeout_s)) {
        stalled_ = true;
        log("camera stalled: no frame for %.1f s", platform::seconds(now - last_frame_ns_));
      }
      if (stalled_) leds_.warning_until_ns = now + kWarningNs;
    } else if (devices_.camera && machine_.fault() != FaultCause::camera) {
      log("camera lost: %s", devices_.camera->error().c_str());
      set_fault_reason("camera lost", devices_.camera->error());
      perform(machine_.camera_lost(), now, "camera_loss");
      next_camera_retry_ns_ = now + platform::to_ns(config_.camera.retry_interval_s);
    } else if (devices_.camera && config_.camera.retry_interval_s > 0 &&
               now >= next_camera_retry_ns_) {
      retry_camera(now);
    } else if (!devices_.camera && devices_.find_camera && config_.camera.retry_interval_s > 0 &&
               now >= next_camera_retry_ns_) {
      find_camera(now);
    }
    if (devices_.camera && set_up) {
      const std::int64_t dropped = devices_.camera->stats().dropped;
      if (dropped > last_dropped_) {
        log("dropped %lld frame(s)", static_cast<long long>(dropped - last_dropped_));
        last_dropped_ = dropped;
        leds_.warning_until_ns = now + kWarningNs;
      }
    }
    if (recording_ && writer_->disk_failed()) {
      log("disk error: %s", writer_->disk_error().c_str());
      set_fault_reason("disk error", writer_->disk_error());
      perform(machine_.disk_error(), now, "disk_full");
    }
    if (writer_->takes_closed() > takes_closed_seen_) {
      takes_closed_seen_ = writer_->takes_closed();
      const std::string error = writer_->last_close_error();
      const std::string dir = next_closed_take_dir();
      if (error.empty()) {
        log("take closed: %s", dir.c_str());
        if (review_videos_) review_videos_->enqueue(dir);
      } else {
        log("take closed with an error: %s", error.c_str());
      }
      machine_.take_closed();
    }
    if (hooks_.on_tick) hooks_.on_tick(now);
    log_review_videos();
    set_state_logged();
    update_leds(now);
    publish_status(now);
  }

  // Shutting down: the take (if any) was stopped; wait for the writer to close it.
  writer_->wait_idle();
  if (writer_->takes_closed() > takes_closed_seen_) {
    takes_closed_seen_ = writer_->takes_closed();
    const std::string dir = next_closed_take_dir();
    log("take closed: %s", dir.c_str());
    if (review_videos_) review_videos_->enqueue(dir);
  }
  if (review_videos_) {
    // Simulation: the videos are made before run() returns, for whoever looks next. A signal or
    // a shutdown does not wait: the next start makes what is left.
    if (hooks_.done && !g_stop_requested.load())
      review_videos_->finish();
    else
      review_videos_->cancel();
    log_review_videos();
  }
  if (devices_.camera && set_up) devices_.camera->stop();
  set_state_logged();
  update_leds(devices_.clock->now_ns());
  publish_status(devices_.clock->now_ns());
  stats_.writer_overruns = writer_->stats().ring_overruns;
  stats_.dropped = last_dropped_;
  stats_.frame_us_p99 = frame_time_p99_us();
  log("stopped: %lld frames, %lld dropped, %lld takes, frame %.0f us mean, %.0f us p99, %.0f us "
      "worst",
      static_cast<long long>(stats_.frames), static_cast<long long>(stats_.dropped),
      static_cast<long long>(stats_.takes), stats_.frame_us_mean, stats_.frame_us_p99,
      stats_.frame_us_max);
  const bool stopped_by_signal = g_stop_requested.exchange(false);
  if (!config_.shutdown_command.empty() && !stopped_by_signal && !hooks_.done) {
    log("running shutdown command: %s", config_.shutdown_command.c_str());
    if (std::system(config_.shutdown_command.c_str()) != 0) log("shutdown command failed");
  }
  return 0;
}

double Box::frame_time_p99_us() const {
  // The bin the 99th percentile frame falls in, read at its upper edge (never below the truth).
  const std::int64_t rank = stats_.frames - stats_.frames / 100;
  std::int64_t seen = 0;
  for (std::size_t bin = 0; bin < kFrameTimeBins; ++bin)
    if ((seen += frame_time_bins_[bin]) >= rank && rank > 0)
      return std::min(100.0 * static_cast<double>(bin + 1), stats_.frame_us_max);
  return stats_.frame_us_max;
}

void Box::retry_camera(std::int64_t now) {
  next_camera_retry_ns_ = now + platform::to_ns(config_.camera.retry_interval_s);
  if (auto s = devices_.camera->reopen(); !s) {
    log("camera still lost: %s (next try in %.1f s)", s.error().c_str(),
        config_.camera.retry_interval_s);
    return;
  }
  log("camera back");
  last_frame_ns_ = now;
  stalled_ = false;
  perform(machine_.camera_started(), now, "camera_back");
}

void Box::find_camera(std::int64_t now) {
  next_camera_retry_ns_ = now + platform::to_ns(config_.camera.retry_interval_s);
  auto camera = devices_.find_camera();
  if (!camera) {
    if (camera.error() != devices_.camera_error) log("camera error: %s", camera.error().c_str());
    devices_.camera_error = camera.error();  // logged when it changes, not every try
    return;
  }
  devices_.camera = *camera;
  log("camera found: %s", devices_.camera->name().c_str());
  if (auto s = devices_.camera->start(); !s) {  // looked for again at the next try
    log("camera error: %s", s.error().c_str());
    devices_.camera = nullptr;
    return;
  }
  last_frame_ns_ = now;
  perform(machine_.camera_started(), now, "camera_found");
}

void Box::read_buttons(std::int64_t now) {
  auto edges = devices_.gpio->read_edges(edges_);
  if (!edges) {
    log("gpio error: %s", edges.error().c_str());
    return;
  }
  auto handle = [&](platform::Button b, const platform::ButtonChange& c) {
    if (b == platform::Button::record) {
      perform(c.pressed ? machine_.record_pressed(c.t_ns) : machine_.record_released(c.t_ns),
              c.t_ns, "record_button");
    } else if (c.pressed) {
      perform(machine_.mark_pressed(c.t_ns), c.t_ns, "mark");
    }
  };
  for (int i = 0; i < *edges; ++i) {
    const auto& e = edges_[static_cast<std::size_t>(i)];
    if (auto c = debouncers_[static_cast<std::size_t>(e.button)].on_edge(e.pressed, e.t_ns))
      handle(e.button, *c);
  }
  for (int b = 0; b < platform::kButtonCount; ++b)
    if (auto c = debouncers_[static_cast<std::size_t>(b)].update(now))
      handle(static_cast<platform::Button>(b), *c);
  if (devices_.control) read_web_presses(now);
}

void Box::read_web_presses(std::int64_t now) {
  // A tap at the loop's time, through the state machine as the button's press would go. One
  // RECORD per loop: a double tap on a phone must not start and stop a take within a frame.
  if (const int taps = devices_.control->take_presses(platform::Button::record); taps > 0) {
    if (taps == 1)
      log("web: record pressed");
    else
      log("web: record pressed (%d taps at once: one counts)", taps);
    perform(machine_.record_pressed(now), now, "web_record");
    // Released at once, unless the button itself is held: its hold-to-shutdown goes on.
    if (!debouncers_[static_cast<std::size_t>(platform::Button::record)].pressed())
      perform(machine_.record_released(now), now, "web_record");
  }
  for (int taps = devices_.control->take_presses(platform::Button::mark); taps > 0; --taps) {
    log("web: mark pressed");
    perform(machine_.mark_pressed(now), now, "mark");
  }
}

void Box::set_fault_reason(const char* what, const std::string& detail) {
  std::snprintf(status_.fault_reason.data(), status_.fault_reason.size(), "%s: %s", what,
                detail.c_str());
}

void Box::publish_status(std::int64_t now) {
  if (!devices_.control) return;
  status_.state = machine_.state();
  status_.fault = machine_.fault();
  status_.recording = recording_;
  status_.recording_s = recording_ ? platform::seconds(now - take_start_ns_) : 0;
  status_.marks = recording_ ? marks_ : 0;
  ++status_.published;
  devices_.control->publish(status_);
}

void Box::perform(Action a, std::int64_t t_ns, const char* reason) {
  switch (a) {
    case Action::none: break;
    case Action::start_take:
      if (recording_) stop_take("record_button");
      start_take(t_ns);
      break;
    case Action::stop_take: stop_take(reason); break;
    case Action::add_mark:
      leds_.mark_blink_until_ns = t_ns + kLedFlashNs;
      if (pending_mark_count_ == static_cast<int>(pending_marks_.size())) {
        ++marks_not_kept_;
        log("mark not kept: %d marks already wait for the next frame", pending_mark_count_);
        break;
      }
      pending_marks_[static_cast<std::size_t>(pending_mark_count_++)] = t_ns;
      log("mark %lld", static_cast<long long>(++marks_));
      break;
    case Action::ignore_press:
      leds_.ignored_blink_until_ns = t_ns + kLedFlashNs;
      // MARK when not recording; RECORD only when there is no camera to record from.
      log(std::strcmp(reason, "mark") == 0        ? "mark ignored (not recording)"
          : machine_.fault() == FaultCause::setup ? "record ignored (setup error)"
                                                  : "record ignored (no camera)");
      break;
    case Action::shutdown: log("shutting down"); break;
  }
  set_state_logged();
}

void Box::start_take(std::int64_t t_ns) {
  TakeInfo info;
  info.software_version = MOCAP_VERSION;
  info.start_unix_ms = wall_start_ms_ + (t_ns - start_ns_) / platform::kNsPerMs;
  info.frame_rate = config_.camera.fps;
  info.camera = devices_.camera ? devices_.camera->name() : "";
  info.joints_source = devices_.joints ? devices_.joints->name() : "";
  info.pose_prior = devices_.prior_path;
  last_take_dir_ = unique_take_dir(config_.output_dir, info.start_unix_ms, last_take_dir_);
  recorder_->begin(last_take_dir_, take_start_doc(config_, info));
  recording_ = true;
  take_start_ns_ = t_ns;
  take_dropped_start_ = devices_.camera ? devices_.camera->stats().dropped : 0;
  pending_mark_count_ = 0;
  marks_ = 0;
  marks_not_kept_ = 0;
  leds_.calibrating = config_.calibration.enabled;
  ++stats_.takes;
  std::snprintf(status_.take.data(), status_.take.size(), "%s",
                std::filesystem::path(last_take_dir_).filename().c_str());
  log("take started: %s", last_take_dir_.c_str());
}

void Box::stop_take(const char* reason) {
  if (!recording_) return;
  closing_take_dirs_.push_back(last_take_dir_);  // the writer closes takes in order
  // Marks pressed after the last frame belong to no frame of this take.
  pending_mark_count_ = 0;
  const std::int64_t dropped =
      (devices_.camera ? devices_.camera->stats().dropped : 0) - take_dropped_start_;
  const std::int64_t frames = recorder_->frames();
  const WriterStats ws = writer_->stats();
  recorder_->finish(devices_.joints, {{"stop_reason", reason},
                                      {"dropped_frames", dropped},
                                      {"frames_seen", frames},
                                      {"writer_overruns", ws.ring_overruns},
                                      {"review_video_dropped", ws.video_dropped},
                                      {"marks_not_kept", marks_not_kept_}});
  note_calibration();  // a take shorter than the calibration window decides at its end
  recording_ = false;
  leds_.calibrating = false;
  log("take stopped (%s): %lld frames, %lld dropped, %lld marks (%lld not kept)", reason,
      static_cast<long long>(frames), static_cast<long long>(dropped),
      static_cast<long long>(marks_), static_cast<long long>(marks_not_kept_));
}

void Box::note_calibration() {
  if (!leds_.calibrating || !recorder_->calibration_decided()) return;
  leds_.calibrating = false;
  const Calibration& c = recorder_->calibration();
  log(c.calibrated ? "calibrated (%d of %d frames in the pose)"
                   : "no calibration pose (%d of %d frames): lengths estimated online",
      c.pose_frames, c.window_frames);
}

void Box::process(const platform::FrameView& frame) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::int64_t waited0 = writer_->lockstep_wait_ns();
  if (recording_ && frame.timestamp_ns >= take_start_ns_) take_frame(frame);
  // The joints may be an earlier frame's (the tracker's smoother): the recorder pairs them up.
  if (devices_.joints->locate(frame, tracked_)) {
    if (tracked_.found) last_found_ns_ = frame.timestamp_ns;  // known now, whatever its frame
    if (recording_) recorder_->add_joints(tracked_);
    note_calibration();
  }
  leds_.dancer_found = frame.timestamp_ns - last_found_ns_ < kFoundHoldNs;
  // After the frame went to the joints source, so that the take's last frame has its joints.
  if (recording_ &&
      platform::seconds(frame.timestamp_ns - take_start_ns_) >= config_.take.max_seconds)
    perform(machine_.take_limit(), frame.timestamp_ns, "max_length");
  // The frame's own work; in simulation, minus the time it waited for the lockstep writer.
  const double us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() -
      static_cast<double>(writer_->lockstep_wait_ns() - waited0) * 1e-3;
  ++stats_.frames;
  frame_us_sum_ += us;
  stats_.frame_us_mean = frame_us_sum_ / static_cast<double>(stats_.frames);
  if (us > stats_.frame_us_max) stats_.frame_us_max = us;
  ++frame_time_bins_[std::min(kFrameTimeBins - 1,
                              static_cast<std::size_t>(std::max(0.0, us) / 100))];
  if (hooks_.after_frame) hooks_.after_frame(stats_.frames);
}

void Box::take_frame(const platform::FrameView& frame) {
  const std::int64_t k = recorder_->frames();
  const double t = platform::seconds(frame.timestamp_ns - take_start_ns_);
  bool marked = false;
  // A mark belongs to the first frame at or after its press.
  int kept = 0;
  for (int i = 0; i < pending_mark_count_; ++i) {
    const std::int64_t m = pending_marks_[static_cast<std::size_t>(i)];
    if (m <= frame.timestamp_ns) {
      writer_->push_marker(k, platform::seconds(m - take_start_ns_));
      marked = true;
    } else {
      pending_marks_[static_cast<std::size_t>(kept++)] = m;
    }
  }
  pending_mark_count_ = kept;
  recorder_->add_frame(frame, t, marked);
}

std::string Box::next_closed_take_dir() {
  // The take that closed is the oldest one closing, not necessarily the last one started: a
  // RECORD press right after a stop starts the next take while the writer closes this one.
  if (closing_take_dirs_.empty()) return last_take_dir_;
  std::string dir = std::move(closing_take_dirs_.front());
  closing_take_dirs_.pop_front();
  return dir;
}

void Box::log_review_videos() {
  if (!review_videos_) return;
  for (const auto& line : review_videos_->take_messages()) log("%s", line.c_str());
}

void Box::update_leds(std::int64_t now) {
  leds_.state = machine_.state();
  leds_.fault = machine_.fault();
  const auto want = led_pattern(leds_, now);
  for (int l = 0; l < platform::kLedCount; ++l) {
    const auto i = static_cast<std::size_t>(l);
    if (leds_set_ && want[i] == led_state_[i]) continue;
    if (auto s = devices_.gpio->set_led(static_cast<platform::Led>(l), want[i]); !s)
      log("gpio error: %s", s.error().c_str());
    led_state_[i] = want[i];
  }
  leds_set_ = true;
}

}  // namespace mocap::firmware
