// The body's scale under a pinhole camera, followed frame by frame so that the calibrated link
// lengths keep fitting a dancer who moves toward or away from the camera.
//
// The decoder assumes an orthographic camera: a dancer who walks toward a real camera grows in
// the image and the calibrated lengths stop fitting (`mocap eval --perspective`: at 3 m MPJPE
// about doubles; docs/RECONSTRUCTION.md). Two measurements of how much nearer she is than in the
// calibration pose:
//  - the floor (full body): with the camera level, a point of the floor at distance Z is seen
//    f h / Z rows below the horizon (h: the camera's height above it), so the standing (lower)
//    ankle's row gives s = (v - v_horizon) / (v_calibration - v_horizon);
//  - the face (upper body, no feet in view): its blob's size, s = size / size_calibration.
// Jumps, swing feet and relevé lift the ankle off the floor, and a turn or a hand hides the face,
// for a while: the scale of frame t is a quantile of the per-frame ratios over frames t - K ..
// t + K, which delays the frames by K.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "mocap/core/body_model.h"
#include "mocap/core/result.h"

namespace mocap {

enum class ScaleSource : std::uint8_t { floor, face };

struct BodyScaleConfig {
  ScaleSource source = ScaleSource::floor;
  // The camera's principal point, px (u right, v down); its row is the horizon (a level camera).
  Eigen::Vector2f principal_point{320.0f, 240.0f};
  // Where the link lengths were measured (the calibration pose): the floor: the lower ankle's
  // row, px, below the horizon; the face: its size, px, > 0.
  float reference = 440.0f;
  int half_window = 15;   // K, frames each side; [0, 300]
  float quantile = 0.5f;  // of the window's ratios, [0, 1]
};

// The error names the field and its range.
Status validate(const BodyScaleConfig& config);

// The face's reference size from the calibration pose's frames: the median of the sizes seen
// (finite; NaN if none). `scratch` holds at least sizes.size() floats; allocates nothing.
float face_reference_size(std::span<const float> sizes, std::span<float> scratch);

// Online, fixed lag K: frame t's scale is ready once frame t + K has been pushed. Memory is
// allocated at construction; push() and flush() allocate nothing.
class BodyScale {
 public:
  // `config` must pass validate().
  explicit BodyScale(const BodyScaleConfig& config);

  // Starts again (no frame pushed) with another reference; allocates nothing. It must pass
  // validate() with the rest of the config.
  void reset(float reference);

  // The next frame: its 2D joints (the floor reads both ankles; a non-finite ankle is skipped)
  // and its face size (NaN: not seen). Returns true and sets `scale` for frame pushed() - 1 - K
  // once it is ready.
  bool push(const Joints2& joints, float face_size, float& scale);
  // After the last frame: the frames still waiting, one per call; false when none is left.
  bool flush(float& scale);

  int pushed() const { return pushed_; }
  int lag() const { return config_.half_window; }
  const BodyScaleConfig& config() const { return config_; }

  // The 2D joints as an orthographic camera at the calibration distance would see them: moved
  // toward the principal point by 1 / scale.
  static void unscale(Joints2& joints, float scale, const Eigen::Vector2f& principal_point);

 private:
  float ratio_of(const Joints2& joints, float face_size) const;  // NaN: nothing to measure
  float scale_at(int frame);  // uses frames frame - K .. min(frame + K, pushed - 1)

  BodyScaleConfig config_;
  std::vector<float> ratios_;   // ring of the per-frame ratios by frame; NaN: not measured
  std::vector<float> scratch_;  // the window's ratios, for the quantile
  int pushed_ = 0;
  int emitted_ = 0;
  float last_ = 1.0f;  // held when a window has no ratio
};

}  // namespace mocap
