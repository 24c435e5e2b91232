// The box's camera in a simulated scenario (see scenario_camera.h).
#include "mocap/platform/scenario_camera.h"

#include <algorithm>
#include <cmath>

#include "mocap/sim/pose_source.h"

namespace mocap::platform {

namespace {
// The renderer's camera for the scenario's: size, rate, pixel format and sensor noise seed.
sim::CameraOptions renderer_options(const ScenarioCameraOptions& options) {
  sim::CameraOptions o;
  o.width = options.width;
  o.height = options.height;
  o.fps = options.fps;
  o.format = options.yuv420 ? sim::PixelFormat::yuv420 : sim::PixelFormat::bgr;
  o.seed = options.seed;
  return o;
}
}  // namespace

Result<std::unique_ptr<ScenarioCamera>> ScenarioCamera::create(SimClock& clock,
                                                               const DancerMotion& dancer,
                                                               const ScenarioCameraOptions& options,
                                                               ScenarioCameraFaults faults) {
  std::unique_ptr<ScenarioCamera> c(new ScenarioCamera(clock, dancer, options, std::move(faults)));
  sim::CameraOptions o = renderer_options(options);
  o.draw_dancer = options.draw_dancer;
  // The scripted drops and stalls: sensor frames that never arrive (the sequence jumps).
  for (std::int64_t s = 0, n = std::llround(24 * 3600 * options.fps); s < n; ++s) {
    if (c->faults_.loss_ns >= 0 && c->faults_.loss_duration_ns < 0 &&
        c->frame_time_ns(s) >= c->faults_.loss_ns)
      break;
    if (c->skipped(s)) o.sensor.drop_frames.push_back(s);
    if (s > 0 && c->faults_.stalls.empty() && c->faults_.drops.empty()) break;
  }
  if (auto v = sim::validate(o); !v) return Error{"sim camera: " + v.error()};
  auto camera = sim::SimulatedCamera::create(o, c->poses_);
  if (!camera) return Error{"sim camera: " + camera.error()};
  c->camera_ = std::make_unique<sim::SimulatedCamera>(std::move(*camera));
  for (int i = 0; i < kSlots; ++i) {
    c->images_[static_cast<std::size_t>(i)] = c->camera_->allocate_frame();
    c->sim_truth_[static_cast<std::size_t>(i)] = c->camera_->allocate_truth();
  }
  return c;
}

FrameView ScenarioCamera::view_of(const cv::Mat& image) const {
  FrameView out;
  out.width = width_;
  out.height = height_;
  out.planes[0] = image.data;
  if (options_.yuv420) {  // one I420 buffer: Y, then U and V at a quarter of its size each
    out.format = PixelFormat::yuv420;
    out.planes[1] = image.data + width_ * height_;
    out.planes[2] = out.planes[1] + width_ * height_ / 4;
    out.strides = {width_, width_ / 2, width_ / 2};
  } else {
    out.format = PixelFormat::bgr24;
    out.strides[0] = static_cast<int>(image.step[0]);
  }
  return out;
}

Result<FrameView> ScenarioCamera::empty_hall() {
  sim::CameraOptions o = renderer_options(options_);
  Joints3 off_stage = sim::zero_joints();
  for (auto& p : off_stage) p = Eigen::Vector3f(-1e5f, 0, 0);  // the dancer far off stage
  const sim::StillPose still(off_stage, 1.0);
  auto camera = sim::SimulatedCamera::create(o, still);
  if (!camera) return Error{"sim camera (empty hall): " + camera.error()};
  empty_ = camera->allocate_frame();
  sim::FrameTruth truth = camera->allocate_truth();
  if (auto s = camera->capture(empty_, truth); !s)
    return Error{"sim camera (empty hall): " + s.error()};
  return view_of(empty_);
}

ScenarioCamera::ScenarioCamera(SimClock& clock, const DancerMotion& dancer,
                               const ScenarioCameraOptions& options, ScenarioCameraFaults faults)
    : clock_(clock),
      dancer_(dancer),
      options_(options),
      fps_(options.fps),
      faults_(std::move(faults)),
      poses_(dancer, 1e9),
      width_(options.width),
      height_(options.height) {}

Status ScenarioCamera::start() {
  started_ = true;
  resume_at_clock();  // a camera connected after start-up begins at the clock's time
  return Ok{};
}

void ScenarioCamera::resume_at_clock() {
  next_sequence_ = std::max(
      next_sequence_, static_cast<std::int64_t>(
                          std::ceil(static_cast<double>(clock_.now_ns()) * 1e-9 * fps_ - 1e-6)));
  camera_->skip_to(next_sequence_);
}

std::int64_t ScenarioCamera::frame_time_ns(std::int64_t sequence) const {
  return static_cast<std::int64_t>(std::llround(static_cast<double>(sequence) * 1e9 / fps_));
}

bool ScenarioCamera::skipped(std::int64_t sequence) const {
  const std::int64_t t_ns = frame_time_ns(sequence);
  if (std::ranges::any_of(faults_.stalls, [&](const auto& s) {
        return t_ns >= s.t_ns && t_ns < s.t_ns + s.duration_ns;
      }))
    return true;
  return std::ranges::any_of(faults_.drops, [&](const auto& d) {
    const auto first =
        static_cast<std::int64_t>(std::ceil(static_cast<double>(d.t_ns) * 1e-9 * fps_ - 1e-6));
    return sequence >= first && sequence < first + d.count;
  });
}

FrameWait ScenarioCamera::next_frame(FrameView& out, std::int64_t timeout_ns) {
  const std::int64_t deadline = clock_.now_ns() + timeout_ns;
  if (lost_ || !started_) {  // time goes on without frames
    clock_.advance_to(deadline);
    return FrameWait::lost;
  }
  for (;;) {
    const std::int64_t t = frame_time_ns(next_sequence_);
    if (!loss_over_ && faults_.loss_ns >= 0 && faults_.loss_ns <= t &&
        faults_.loss_ns <= deadline) {
      clock_.advance_to(std::max(clock_.now_ns(), faults_.loss_ns));
      lost_ = true;
      return FrameWait::lost;
    }
    if (t > deadline) {
      clock_.advance_to(deadline);
      return FrameWait::timeout;
    }
    if (skipped(next_sequence_)) {  // the sensor counted it, nobody got it
      ++next_sequence_;
      ++stats_.dropped;
      continue;
    }
    // Played in real time, a loop that fell behind finds the frames it did not take in time
    // overwritten, as a real camera's queue of buffers would (the renderer skips them too).
    if (clock_.paced() && t < clock_.wall_ns() - kQueuedFrames * frame_time_ns(1)) {
      ++next_sequence_;
      ++stats_.dropped;
      camera_->skip_to(next_sequence_);
      continue;
    }
    const int slot = next_slot_;
    if (busy_[static_cast<std::size_t>(slot)]) {  // a caller bug: every slot is held
      lost_ = true;
      return FrameWait::lost;
    }
    clock_.advance_to(t);
    cv::Mat& image = images_[static_cast<std::size_t>(slot)];
    sim::FrameTruth& st = sim_truth_[static_cast<std::size_t>(slot)];
    // The renderer skips the same dropped frames, so it delivers this one.
    if (auto s = camera_->capture(image, st); !s || st.sequence != next_sequence_) {
      lost_ = true;
      return FrameWait::lost;
    }
    next_slot_ = (next_slot_ + 1) % kSlots;
    SimTruth& truth = truth_[static_cast<std::size_t>(slot)];
    truth.sequence = next_sequence_;
    truth.joints3 = st.joints3;
    truth.joints2 = st.joints2;
    truth.calibrating = dancer_.calibrating_at(t);
    busy_[static_cast<std::size_t>(slot)] = true;
    out = view_of(image);
    out.sequence = next_sequence_++;
    out.timestamp_ns = t;
    out.slot = slot;
    ++stats_.delivered;
    return FrameWait::frame;
  }
}

void ScenarioCamera::release(const FrameView& frame) {
  if (frame.slot >= 0 && frame.slot < kSlots) busy_[static_cast<std::size_t>(frame.slot)] = false;
}

Status ScenarioCamera::reopen() {
  if (!lost_) return Ok{};
  const std::int64_t now = clock_.now_ns();
  if (faults_.loss_ns < 0 || loss_over_ || faults_.loss_duration_ns < 0 ||
      now < faults_.loss_ns + faults_.loss_duration_ns)
    return Error{"sim camera: still lost (scripted fault)"};
  lost_ = false;
  loss_over_ = true;
  resume_at_clock();  // the sensor starts again at the clock's time
  return Ok{};
}

std::string ScenarioCamera::error() const {
  return lost_ ? "sim camera: lost (scripted fault)" : "";
}

}  // namespace mocap::platform
