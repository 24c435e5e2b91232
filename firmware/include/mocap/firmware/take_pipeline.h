// A take's per-frame pipeline after the joints source: the calibration window and the body's
// scale (core CalibrationWindow), then the online fixed-lag decoder (core FlipDecoder), giving
// each frame's 3D joints in metres once final.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "mocap/core/body_scale.h"
#include "mocap/core/calibration.h"
#include "mocap/core/calibration_window.h"
#include "mocap/core/flip_decoder.h"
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
  // With a calibration pose: follow the body's scale (core BodyScale) from the feet (full body; a
  // level camera, principal point at the image centre) or from the face's size (upper body), so
  // that a dancer who walks toward the camera keeps the calibrated lengths. The frames wait
  // scale_half_window more.
  bool follow_floor = false;
  bool follow_face = false;
  int scale_half_window = BodyScaleConfig{}.half_window;
  // The weight of the frames' scale cues in the decoder (DecoderConfig::scale_evidence_weight):
  // the pose network's depth cues (keypoints.depth_weight) or the skin tracker's part sizes.
  float scale_evidence_weight = DecoderConfig{}.scale_evidence_weight;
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
  // Starts a take whose link lengths are known without a calibration pose: a second pass over a
  // recorded take's 2D joints, given the first pass's final lengths (firmware/take_redecode.h).
  void begin_take(const LinkLengths& known);
  // The take's next frame (frame 0 first). Writes the frames that became final into `out` and
  // returns how many; `out` must hold max_rows_per_push(). Allocates nothing.
  int push(const TrackedFrame& frame, std::span<Pose3Row> out);
  // After the last frame: the frames still inside the lag (or the calibration window).
  int finish(std::span<Pose3Row> out);

  // Rows push() or finish() can give at most at once.
  int max_rows_per_push() const {
    return start_.window_frames() + options_.lag + start_.scale_delay() + 2;
  }
  bool calibration_decided() const { return start_.decided(); }
  const Calibration& calibration() const { return start_.calibration(); }
  double metres_per_pixel() const { return metres_per_pixel_; }
  // The decoder's link lengths (px): calibrated, or estimated online so far.
  const LinkLengths& lengths() const;
  // Whether this take follows the body's scale (from what: scale_source()), and the last
  // frame's scale (1: as at calibration; 2: twice as large in the image).
  bool follows_scale() const { return start_.follows_scale(); }
  ScaleSource scale_source() const { return start_.scale_source(); }
  // What the scale is measured against (BodyScaleConfig::reference) while it is followed.
  float scale_reference() const { return start_.scale_reference(); }
  float body_scale() const { return body_scale_; }

 private:
  class Rows;  // the decoder behind the calibration window, writing final rows
  void emit(const PoseEstimate& estimate, std::span<Pose3Row> out, int& n);

  PipelineOptions options_;
  DecoderConfig decoder_config_;
  std::unique_ptr<FlipDecoder> decoder_;
  CalibrationWindow start_;
  double metres_per_pixel_;
  std::vector<std::array<float, kJointCount>> confidence_ring_;  // by frame % size
  std::int64_t frames_ = 0;
  PoseEstimate estimate_{};
  float body_scale_ = 1.0f;
};

}  // namespace mocap::firmware
