// The tracker (paper §3): camera frames in, 2D joints with confidences, flags and depth evidence
// out. Stages: colour classes through lookup tables gated by the background (cell_masks.h),
// blobs (blobs.h), parts (parts.h), joints (body_joints.h); the fixed-lag smoother
// (fixed_lag_smoother.h) runs after it. Everything is sized at construction for the configured
// frame size; track() allocates nothing.
//
//   auto tracker = Tracker::create(config, skin_model);        // once
//   tracker->learn_background(empty_hall_frame);               // optional, recommended
//   TrackedFrame raw, smooth;
//   for each frame:
//     if (auto s = tracker->track(view, raw); !s) report(s.error());
//     if (smoother.push(raw, smooth)) decoder.push(smooth.joints.joints, pose);  // + evidence
#pragma once

#include <memory>

#include "mocap/core/result.h"
#include "mocap/core/tracking/blobs.h"
#include "mocap/core/tracking/body_joints.h"
#include "mocap/core/tracking/cell_masks.h"
#include "mocap/core/tracking/colour_lut.h"
#include "mocap/core/tracking/fixed_lag_smoother.h"
#include "mocap/core/tracking/image_view.h"
#include "mocap/core/tracking/parts.h"
#include "mocap/core/tracking/skin_model.h"

namespace mocap::tracking {

struct TrackerConfig {
  int width = 640, height = 480;  // frame size (even); frames of another size are rejected
  BodyKind body = BodyKind::upper;
  GoldColour gold{};
  BackgroundOptions background{};
  PartOptions parts{};  // parts.body is set from body
  JointModel joints{};
  // Exposure: the hall's mean luma in the light the colour models were made for (the simulated
  // hall at light level 1: 168, measured). learn_background() compares the empty hall with it
  // and classifies colours as they would look in that light, a start-up cost only. 0: off.
  float reference_luma = 168.4f;
  int max_runs = 20000;  // per mask; beyond it the labeller drops cells (and says so)
  int max_blobs = 64;
};

class Tracker {
 public:
  // Errors: frame size not positive or odd.
  static Result<std::unique_ptr<Tracker>> create(const TrackerConfig& config,
                                                 const SkinModel& skin);

  // Averages an empty frame (no dancer) into the background model.
  Status learn_background(const ImageView& view);
  // Tracks one frame; `out` gets the raw (unsmoothed) joints and the frame's depth evidence.
  // Errors: empty frame, wrong size, unsupported format, bad strides (nothing is changed).
  Status track(const ImageView& view, TrackedFrame& out);
  // The paper's known first pose: fits the joint offsets to `truth` on the last tracked frame.
  // False when not every part was seen in it.
  bool calibrate(const Joints2& truth) { return joints_.calibrate(parts_, truth); }

  const TrackerConfig& config() const { return config_; }
  // The hall's brightness relative to reference_luma, from the learned background (1 if none).
  float exposure_gain() const { return gain_; }
  const CellMasks& masks() const { return masks_; }
  const CellClassifier& classifier() const { return classifier_; }
  const BlobLabeller& skin_blobs() const { return skin_blobs_; }
  const BlobLabeller& gold_blobs() const { return gold_blobs_; }
  const PartTracker& parts() const { return parts_; }
  const JointEstimator& joint_estimator() const { return joints_; }

 private:
  Tracker(const TrackerConfig& config, const SkinModel& skin);

  TrackerConfig config_;
  SkinModel skin_;
  ColourLut lut_;
  float gain_ = 1.0f;
  CellClassifier classifier_;
  CellMasks masks_;
  BlobLabeller skin_blobs_, gold_blobs_;
  PartTracker parts_;
  JointEstimator joints_;
  std::int64_t frames_ = 0;
};

}  // namespace mocap::tracking
