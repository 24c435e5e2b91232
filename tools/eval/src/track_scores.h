// `mocap track-eval`'s 2D scores: the tracked and the smoothed joints against what the camera
// shows, frames with every part found, and the image's depth evidence (occlusion cues, the
// network's depth cues) against the true depths. Only the clip's frames count (from `lead`).
#pragma once

#include <cstddef>
#include <vector>

#include <nlohmann/json.hpp>

#include "mocap/core/body_model.h"
#include "mocap/core/tracking/tracker.h"

namespace mocap::eval {

class TrackScores {
 public:
  TrackScores(BodyKind body, std::size_t lead) : body_(body), lead_(lead) {}

  // Frame i as the tracker gave it, and its truth (camera frame; image).
  void add_tracked(std::size_t i, const tracking::TrackedFrame& r, const Joints3& truth3,
                   const Joints2& truth2);
  // A frame out of the smoother (its frame number says which), and its image truth.
  void add_smoothed(const tracking::TrackedFrame& s, const Joints2& truth2);
  // The last tracked frame's error of joint k, px (the clip's frames only).
  double last_tracked_error(int k) const { return err_raw_[static_cast<std::size_t>(k)].back(); }

  // Adds the errors, found_fraction, not_seen_joint_share, smoother_outliers, cues and (with
  // the network) depth_cues to `j`, over the clip's `frames`.
  void report(nlohmann::json& j, std::size_t frames, bool network) const;

 private:
  BodyKind body_;
  std::size_t lead_;
  std::vector<std::vector<double>> err_raw_ = std::vector<std::vector<double>>(kJointCount);
  std::vector<std::vector<double>> err_smooth_ = std::vector<std::vector<double>>(kJointCount);
  int found_ = 0, cues_ = 0, cues_right_ = 0, outliers_ = 0, predicted_joint_frames_ = 0;
  long long depth_cues_ = 0, depth_signed_ = 0, depth_right_ = 0;
  double depth_sq_ = 0;
  double cue_conf_right_ = 0, cue_conf_ = 0;
};

// Percentile q (0-1) and mean of the values; NaN when there are none.
double percentile_of(std::vector<double> v, double q);
double mean_of(const std::vector<double>& v);

}  // namespace mocap::eval
