// `mocap track-eval`'s camera: the clip filmed by the simulated camera (or drawn by the plain 2D
// stand-in), after an empty hall for the background, and each frame's truth as the camera shows
// it. With the box's take the dancer first holds the calibration pose, then moves into the clip.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "mocap/core/result.h"
#include "mocap/core/scene.h"
#include "mocap/core/tracking/image_view.h"
#include "mocap/eval/track_eval.h"
#include "mocap/sim/pose_source.h"
#include "mocap/sim/simulated_camera.h"

namespace mocap::eval {

class TrackEvalFilm {
 public:
  // Films the scene's first `frames` frames; `calibration_first`: the calibration pose held for
  // hold_s, then blend_s into the clip's first pose. Allocates the images.
  static Result<std::unique_ptr<TrackEvalFilm>> create(const Scene& scene, std::size_t frames,
                                                       const TrackEvalOptions& options,
                                                       bool calibration_first, double hold_s,
                                                       double blend_s);

  // The empty hall, as the box would take it before RECORD.
  const cv::Mat& background() const { return background_; }
  // Frame i into frame(), its truth into truth3 (camera frame) and truth2 (image: what the camera
  // shows; a pinhole camera's differs). False when the camera has no more frames.
  Result<bool> capture(std::size_t i, Joints3& truth3, Joints2& truth2);
  const cv::Mat& frame() const { return bgr_; }
  // An image as the tracker is fed it (BGR, or converted to I420 with options.i420).
  tracking::ImageView view_of(const cv::Mat& m);

 private:
  TrackEvalFilm(const Scene& scene, std::size_t frames, const TrackEvalOptions& options,
                double hold_s, double blend_s);

  const Scene& scene_;
  const TrackEvalOptions& options_;
  sim::ClipPoses poses_;
  sim::CalibrationThenClip calibration_first_;
  sim::StillPose empty_;
  std::optional<sim::SimulatedCamera> camera_, empty_camera_;
  sim::FrameTruth truth_frame_;
  cv::Mat background_, bgr_, yuv_;
};

}  // namespace mocap::eval
