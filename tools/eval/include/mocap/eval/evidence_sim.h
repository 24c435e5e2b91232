// Simulated image evidence for `mocap eval --evidence occlusion`: the occlusion cues an idealised
// tracker would report, made from the true 3D pose, so that what evidence adds is measurable
// before the tracker exists. Not a model of a real tracker's errors: cues are right except for
// a chosen share that is reversed at random, and they come wherever two parts overlap.
#pragma once

#include <cstdint>
#include <random>

#include "mocap/core/body_model.h"
#include "mocap/core/image_evidence.h"

namespace mocap::eval {

struct EvidenceSimOptions {
  double error_rate = 0.0;  // share of cues whose order is reversed, in [0, 0.5)
  // Confidence the cues report; below 0: 1 - error_rate (at most 0.99), i.e. honest.
  double confidence = -1;
  // No cue where the true depth gap at the overlap is below this (px): the parts touch and no
  // tracker can order them.
  double min_gap_px = 4;
  std::uint64_t seed = 7;
};

// Overlaps considered (the brief of issue 3): each forearm over the head, the other forearm,
// the torso (the forearm's segment inside the torso's image region, in front or behind) and,
// for the full body, each side of the pelvis.
class OcclusionSimulator {
 public:
  OcclusionSimulator(BodyKind body, const EvidenceSimOptions& options);

  // Cues for one frame: the order from `truth` (camera frame px), the image points from
  // `px` (what the tracker sees).
  ImageEvidence frame(const Joints3& truth, const Joints2& px);

  std::int64_t frames() const { return frames_; }
  std::int64_t cues() const { return cues_; }
  std::int64_t reversed() const { return reversed_; }

 private:
  void add(ImageEvidence& e, const Joints3& truth, int a, int b, const Eigen::Vector2f& point);

  BodyKind body_;
  EvidenceSimOptions options_;
  float confidence_;
  std::mt19937_64 rng_;
  std::int64_t frames_ = 0, cues_ = 0, reversed_ = 0;
};

}  // namespace mocap::eval
