// Undoing a pinhole camera's body scale in a scene's 2D before it is decoded (`mocap eval
// --known-scale`, `--floor-scale`).
#pragma once

#include <cstdint>

#include <nlohmann/json.hpp>

#include "mocap/core/body_scale.h"
#include "mocap/core/result.h"
#include "mocap/core/scene.h"

namespace mocap::eval {

enum class BodyScaleMode {
  none,
  // Each frame scaled about the image centre by (D - z_waist) / D with the true waist depth, as
  // if the tracker knew the body's distance exactly: what following the body's scale buys at
  // best. Idealised.
  truth,
  // From the 2D alone (core BodyScale): the standing ankle's row against its row where the
  // lengths were measured. That row is the true floor's at z = 0 when the decoder is given the
  // lengths (the box's calibration pose measures it with them), else the observed one over the
  // first second. The frames wait `half_window` more than the decoder's lag.
  floor,
  // From the face's size (core BodyScale, the upper body's source in the box): simulated as the
  // head's true magnification with a relative error of `face_error` a frame (the tracker's, 1-2%
  // on the calm clips: docs/TRACKING.md), against its size at z = 0 when the lengths are given
  // (the calibration pose), else over the first second.
  face,
};

struct BodyScaleOptions {
  BodyScaleMode mode = BodyScaleMode::none;
  int half_window = BodyScaleConfig{}.half_window;
  float quantile = BodyScaleConfig{}.quantile;
  double face_error = 0.02;
  std::uint64_t seed = 5;  // of the face's errors
};

// Rescales `scene.observed` in place; the scene must have a pinhole camera, and for the floor the
// full body's ankles. Returns the report: the mode, and for the floor and the face the reference
// and the estimate's error against the true waist scale (mean and 95th percentile of
// |s / s_true - 1|). Errors: no pinhole camera, a bad config.
Result<nlohmann::json> undo_body_scale(Scene& scene, const BodyScaleOptions& options,
                                       bool reference_from_truth);

}  // namespace mocap::eval
