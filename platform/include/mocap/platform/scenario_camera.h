// The box's camera in a simulated scenario: a platform::Camera that plays the scenario (its
// camera faults, simulated time) around the renderer's camera (sim::SimulatedCamera, mocap_sim,
// platform/sim: the dancer as solids in a rehearsal hall, sensor noise, blur, lighting drift)
// filming the simulated dancer, in simulated time (it owns the time: each frame moves the
// SimClock to its timestamp), with the scenario's camera faults, and each frame's true joints for
// tests and for the stand-in joint source (TruthJointsSource).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "mocap/core/body_model.h"
#include "mocap/platform/camera.h"
#include "mocap/platform/clock.h"
#include "mocap/platform/dancer_motion.h"
#include "mocap/sim/simulated_camera.h"

namespace mocap::platform {

struct ScenarioCameraFaults {
  struct Stall {
    std::int64_t t_ns = 0;
    std::int64_t duration_ns = 0;
  };
  struct Drop {
    std::int64_t t_ns = 0;
    int count = 0;
  };
  std::vector<Stall> stalls;  // no frames for a while (the sensor keeps counting)
  std::vector<Drop> drops;    // `count` frames from t never arrive
  std::int64_t loss_ns = -1;  // the camera disappears at this time (-1: never)
  // How long it stays away (-1: for good). Once back, reopen() brings it back; the frames it
  // would have given meanwhile were never made (not counted as dropped).
  std::int64_t loss_duration_ns = -1;
};

struct ScenarioCameraOptions {
  double fps = 30;
  int width = 640;
  int height = 480;
  bool yuv420 = false;     // I420 as libcamera gives, else BGR
  std::uint64_t seed = 1;  // the sensor's noise and drift
  // false: frames of the empty hall, the truth still the dancer's (sim::CameraOptions)
  bool draw_dancer = true;
};

struct SimTruth {
  std::int64_t sequence = -1;
  Joints3 joints3{};  // camera frame, px
  Joints2 joints2{};  // image px, noise-free
  bool calibrating = false;
};

class ScenarioCamera final : public Camera {
 public:
  // Allocates its frame slots here. Errors: options the renderer refuses.
  static Result<std::unique_ptr<ScenarioCamera>> create(SimClock& clock, const DancerMotion& dancer,
                                                        const ScenarioCameraOptions& options,
                                                        ScenarioCameraFaults faults);

  Status start() override;
  void stop() override {}
  // After the loss: fine once the scripted loss is over (then frames resume from the clock's
  // time), else an error.
  Status reopen() override;
  // Moves the clock to the next frame's time (or to the deadline, or to the loss), renders it.
  FrameWait next_frame(FrameView& out, std::int64_t timeout_ns) override;
  void release(const FrameView& frame) override;
  CameraStats stats() const override { return stats_; }
  std::string error() const override;
  std::string name() const override { return "sim (mocap_sim renderer)"; }

  // Truth of the frame in `slot` (as returned by next_frame). Allocates nothing.
  const SimTruth& truth(int slot) const { return truth_[static_cast<std::size_t>(slot)]; }
  std::int64_t frame_time_ns(std::int64_t sequence) const;
  // The hall without the dancer, as this camera sees it (same look, format, noise seed): what a
  // box captures before the dancer steps in. Valid until the next call. Allocates (start-up only).
  Result<FrameView> empty_hall();

 private:
  // The dancer as the renderer's pose source (times in seconds).
  class DancerPoses final : public sim::PoseSource {
   public:
    DancerPoses(const DancerMotion& dancer, double duration_s)
        : dancer_(dancer), duration_(duration_s) {}
    Joints3 pose_at(double t_s) const override { return dancer_.pose_at(to_ns(t_s)); }
    double duration_s() const override { return duration_; }

   private:
    const DancerMotion& dancer_;
    double duration_;
  };

  ScenarioCamera(SimClock& clock, const DancerMotion& dancer, const ScenarioCameraOptions& options,
                 ScenarioCameraFaults faults);
  bool skipped(std::int64_t sequence) const;
  // A frame of the renderer's (BGR, or I420 in one buffer) as the box's camera hands it out.
  FrameView view_of(const cv::Mat& image) const;
  void resume_at_clock();  // the next frame is the first at or after the clock's time

  static constexpr int kSlots = 3;
  // Frames a real camera keeps queued for a late loop (the box's 6 buffers, one being filled).
  static constexpr std::int64_t kQueuedFrames = 5;
  SimClock& clock_;
  const DancerMotion& dancer_;
  ScenarioCameraOptions options_;
  double fps_;
  ScenarioCameraFaults faults_;
  DancerPoses poses_;
  std::unique_ptr<sim::SimulatedCamera> camera_;
  int width_;
  int height_;
  cv::Mat empty_;  // empty_hall()'s frame
  std::array<sim::FrameTruth, kSlots> sim_truth_;
  bool started_ = false;
  bool lost_ = false;
  bool loss_over_ = false;  // the scripted loss happened and the camera came back
  std::int64_t next_sequence_ = 0;
  int next_slot_ = 0;
  std::array<bool, kSlots> busy_{};
  std::array<cv::Mat, kSlots> images_;
  std::array<SimTruth, kSlots> truth_{};
  CameraStats stats_{};
};

}  // namespace mocap::platform
