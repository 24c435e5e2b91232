// `mocap track-eval`'s tracker: the pose network (the box's default) or the paper's skin-colour
// tracker, made as the box makes them, and what each reports of itself.
#pragma once

#include <memory>
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "mocap/core/keypoints/keypoint_tracker.h"
#include "mocap/core/result.h"
#include "mocap/core/tracking/fixed_lag_smoother.h"
#include "mocap/core/tracking/skin_model.h"
#include "mocap/core/tracking/tracker.h"
#include "mocap/eval/track_eval.h"
#include "track_scores.h"

namespace mocap::eval {

class TrackEvalTracker {
 public:
  // options.network, else the skin tracker with `skin`; frames of the default TrackerConfig size.
  static Result<std::unique_ptr<TrackEvalTracker>> create(const TrackEvalOptions& options,
                                                          const tracking::SkinModel& skin);

  // The smoother's options: the network's, or the defaults; the run's body and lag.
  const tracking::SmootherOptions& smoother() const { return smoother_; }
  keypoints::KeypointTracker* network() const { return network_.get(); }
  tracking::Tracker* skin() const { return skin_.get(); }

  Status learn_background(const tracking::ImageView& view);  // the skin tracker's
  Status track(const tracking::ImageView& view, tracking::TrackedFrame& out);
  // The network's joint bases and the truth for `mocap keypoint-fit`, when it found the dancer.
  void add_to_fit(const tracking::TrackedFrame& r, const Joints3& truth3, const Joints2& truth2,
                  keypoints::KeypointJointFit& fit) const;
  Status write_snapshot(const std::string& path, const cv::Mat& bgr,
                        const tracking::TrackedFrame& r, const Joints2& truth2) const;
  // The network's stats and settings (keypoints, smoother), or the skin tracker's exposure gain
  // and joint model.
  void report(nlohmann::json& j, float depth_weight) const;

 private:
  BodyKind body_ = BodyKind::upper;
  std::unique_ptr<tracking::Tracker> skin_;
  std::unique_ptr<keypoints::KeypointTracker> network_;
  tracking::SmootherOptions smoother_;
};

// --trace (skin tracker): per frame, each part's state and each joint's tracked error.
void write_trace_header(std::ostream& out, BodyKind body);
void write_trace_row(std::ostream& out, std::size_t frame, const tracking::Tracker& tracker,
                     const TrackScores& scores, const tracking::TrackedFrame& r, BodyKind body);

}  // namespace mocap::eval
