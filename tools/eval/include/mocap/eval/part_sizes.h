// How well the tracker's part sizes follow depth through a pinhole camera (`mocap track-eval
// --pinhole M --init lengths`): the error a tracker's scale cues would have, measured on
// rendered frames rather than assumed (`mocap eval --size-error`).
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include <nlohmann/json.hpp>

#include "mocap/core/body_model.h"
#include "mocap/core/tracking/parts.h"

namespace mocap::eval {

class PartSizeRecorder {
 public:
  // One call per frame, in order: each part found whole this frame (not merged) gives its size.
  // The face and the feet: sqrt(area); the forearm-and-hand blobs and the belt: the ellipse's
  // minor spread (sqrt of its smaller eigenvalue), which a forearm's foreshortening and the
  // belt's yaw leave alone.
  void add(const tracking::PartTracker& parts);

  // Per part: each frame's size against its median over the calibration frames [0,
  // calibration_frames), divided by the true ratio of magnifications (D - z then) / (D - z now)
  // at the part's joint (face: head; hand blob: mid-forearm; belt: waist; foot: ankle), over
  // frames from `first_scored`: "bias" (mean of ratio - 1), "sd", and "sd_against_belt" (the
  // same ratio over the belt's, as a scale cue would use it). `truth`: orthographic camera-frame
  // poses, px; `distance_px`: D.
  nlohmann::json report(const std::vector<Joints3>& truth, std::size_t calibration_frames,
                        std::size_t first_scored, double distance_px) const;

 private:
  std::vector<std::array<float, tracking::kPartCount>> sizes_;  // NaN: not seen whole
};

}  // namespace mocap::eval
