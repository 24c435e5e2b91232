// Simulated image evidence for `mocap eval --evidence occlusion,scale`: the cues an idealised
// tracker would report, made from the true 3D pose, so that what evidence adds is measurable
// before the tracker gives it. Not a model of a real tracker's errors: occlusion cues are right
// except for a chosen share that is reversed at random, and they come wherever two parts
// overlap; scale cues have Gaussian errors of a chosen size.
#pragma once

#include <array>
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

struct ScaleSimOptions {
  double camera_distance_m = 3;  // from the camera to the body's centre
  // Relative error (std. dev.) of each part's size against the belt's, per frame: the hand and
  // the face change shape as they turn, the belt's width with the hips' yaw.
  double size_error = 0.05;
  // A slowly varying error on top (std. dev., relative), the same part's from frame to frame with
  // a correlation time of `drift_seconds`: a hand held as a fist for a while looks smaller. Unlike
  // the white error it does not average out over the frames of a wrong run.
  double size_drift = 0.0;
  double drift_seconds = 1.0;
  // The elbows too (the forearm's width at its elbow end against the belt's): what a tracker
  // that measured the forearms as well would add.
  bool elbows = false;
  std::uint64_t seed = 11;
};

// Scale cues under weak perspective (`mocap eval --evidence scale`): per frame, the head, the
// hands (wrist joints), optionally the elbows and, for the full body, the feet (ankle joints),
// each against the belt
// (the waist joint). The part's size ratio is drawn around its true D / (D - z) ratio to the
// belt's, with `size_error` and `size_drift`, and turned back into a depth as a tracker would,
// knowing only D: dz = D (1 - 1 / ratio), sigma = D times the two errors' combined std. dev.
// The joints stay orthographic (weak perspective: one scale for the whole body); a part's depth
// is its joint's.
class ScaleSimulator {
 public:
  ScaleSimulator(BodyKind body, const ScaleSimOptions& options, double mm_per_px, double fps);

  // Adds the cues of one frame from `truth` (camera frame px, z toward the camera) to `e`.
  void add_frame(const Joints3& truth, ImageEvidence& e);

  std::int64_t cues() const { return cues_; }
  double distance_px() const { return distance_px_; }

 private:
  BodyKind body_;
  ScaleSimOptions options_;
  double distance_px_;
  double drift_keep_;  // AR(1) coefficient of the drift per frame
  std::array<double, kJointCount> drift_{};
  std::mt19937_64 rng_;
  std::int64_t cues_ = 0;
};

}  // namespace mocap::eval
