// A take's per-frame pipeline after the joints source: the calibration window, then the online
// fixed-lag decoder (core FlipDecoder), giving each frame's 3D joints in metres once final.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "mocap/core/flip_decoder.h"
#include "mocap/firmware/calibration.h"
#include "mocap/firmware/joints_source.h"

namespace mocap::firmware {

struct PipelineOptions {
  BodyKind body = BodyKind::full;
  double fps = 30;
  int lag = 10;
  CostKind cost = CostKind::velocity;
  double noise_px = 1.0;
  bool calibrate = true;
  double calibration_s = 1.0;
  double dancer_height_m = 1.70;
  double default_metres_per_pixel = 0.00425;
  int width = 640;
  int height = 480;
  std::vector<const UnaryCost*> unary_costs;  // pose priors (not owned; outlive the pipeline)
};

// One final frame. Take coordinates: metres, x right, y up, z toward the camera, origin on the
// image centre's line of sight at the neck's depth. Every link has the take's skeleton length
// (the decoder's direction, the calibrated or estimated length).
struct Pose3Row {
  std::int64_t frame = 0;
  Joints3 joints_m{};
  std::array<float, kJointCount> confidence{};
};

class TakePipeline {
 public:
  // Allocates the calibration window and the confidence ring.
  explicit TakePipeline(const PipelineOptions& options);
  ~TakePipeline();

  // Starts a take: a fresh decoder (allocates, once per take).
  void begin_take();
  // The take's next frame (frame 0 first). Writes the frames that became final into `out` and
  // returns how many; `out` must hold max_rows_per_push(). Allocates nothing.
  int push(const TrackedFrame& frame, std::span<Pose3Row> out);
  // After the last frame: the frames still inside the lag (or the calibration window).
  int finish(std::span<Pose3Row> out);

  // Rows push() or finish() can give at most at once.
  int max_rows_per_push() const { return window_capacity_ + options_.lag + 2; }
  bool calibration_decided() const { return decided_; }
  const Calibration& calibration() const { return calibration_; }
  double metres_per_pixel() const { return metres_per_pixel_; }
  // The decoder's link lengths (px): calibrated, or estimated online so far.
  const LinkLengths& lengths() const;

 private:
  void decide(std::span<Pose3Row> out, int& n);
  void emit(const PoseEstimate& estimate, std::span<Pose3Row> out, int& n);

  PipelineOptions options_;
  DecoderConfig decoder_config_;
  std::unique_ptr<FlipDecoder> decoder_;
  int window_capacity_;
  std::vector<Joints2> window_;  // the calibration window's 2D joints
  int window_size_ = 0;
  bool decided_ = false;
  Calibration calibration_;
  double metres_per_pixel_;
  std::vector<std::array<float, kJointCount>> confidence_ring_;  // by frame % size
  std::int64_t frames_ = 0;
  PoseEstimate estimate_{};
};

}  // namespace mocap::firmware
