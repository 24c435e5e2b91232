// Link lengths from the 2D sequence itself (paper §4.1), from a known initial pose, or as given.
#pragma once

#include <array>

#include "mocap/core/body_model.h"
#include "mocap/core/frame_geometry.h"

namespace mocap {

// Each link's 3D length in a pose (camera frame, px).
LinkLengths lengths_of(const Joints3& pose, BodyKind body);
// Gives each left/right pair of links their mean length (the model's are symmetric).
void average_left_right(LinkLengths& lengths, BodyKind body);

// Online estimate: each link's length is a robust maximum of its 2D projections so far (the
// k-th largest, so that k-1 outliers cannot inflate it), left and right links share the larger
// of the two, and each is held within anthropometric bounds of a body scale estimated from all
// links. Fixed memory; allocates nothing.
class LinkLengthEstimator {
 public:
  // Tolerates kTopK - 1 outlier frames per link; a link seen in full for fewer than kTopK frames
  // is slightly underestimated (by 1 - cos of its angle to the plane in the kTopK-th frame).
  static constexpr int kTopK = 3;
  // `noise_px`: the 2D joints' noise (std. dev. per coordinate). A 2D length then has noise
  // sigma_l = sqrt(2) * noise_px, and the K-th largest of many noisy projections near the full
  // length overshoots it by about 2 sigma_l (measured: 2-3 px at 1 px noise on the shared clips,
  // `mocap eval` link_lengths_px), which the estimate takes off.
  explicit LinkLengthEstimator(BodyKind body, float noise_px = 0.0f);

  // Adds one frame's 2D joints (image pixels).
  void observe(const Joints2& px);
  // Fixes the lengths from a known 3D pose (camera frame, px); observe() then changes nothing.
  void set_known(const Joints3& pose);
  // Fixes the lengths as given (e.g. measured in a calibration pose); observe() then changes
  // nothing.
  void set_known(const LinkLengths& lengths);
  const LinkLengths& lengths() const { return lengths_; }
  bool known() const { return known_; }

 private:
  void update();

  BodyKind body_;
  float length_noise_px_;
  bool known_ = false;
  int frames_ = 0;
  std::array<std::array<float, kTopK>, kMaxLinks> top_{};  // descending
  LinkLengths lengths_{};
};

}  // namespace mocap
