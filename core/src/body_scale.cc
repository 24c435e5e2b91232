// The body's scale from the floor or the face (see body_scale.h).
#include "mocap/core/body_scale.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "mocap/core/check.h"

namespace mocap {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
// A ratio outside this range is a mismeasurement (an ankle at the horizon, a face half hidden),
// not the dancer 3x nearer or farther than at calibration.
constexpr float kMinRatio = 1.0f / 3, kMaxRatio = 3;

}  // namespace

Status validate(const BodyScaleConfig& c) {
  if (!c.principal_point.allFinite()) return Error{"body scale: the principal point is not finite"};
  if (c.source == ScaleSource::floor &&
      (!(c.reference > c.principal_point.y()) || !std::isfinite(c.reference))) {
    return Error{"body scale: the floor's reference row, " + std::to_string(c.reference) +
                 ", must lie below the horizon (row " + std::to_string(c.principal_point.y()) +
                 ")"};
  }
  if (c.source == ScaleSource::face && (!(c.reference > 0) || !std::isfinite(c.reference)))
    return Error{"body scale: the face's reference size, " + std::to_string(c.reference) +
                 ", must be positive"};
  if (c.half_window < 0 || c.half_window > 300)
    return Error{"body scale: half window " + std::to_string(c.half_window) + " not in [0, 300]"};
  if (!(c.quantile >= 0 && c.quantile <= 1))
    return Error{"body scale: quantile " + std::to_string(c.quantile) + " not in [0, 1]"};
  return Ok{};
}

float face_reference_size(std::span<const float> sizes, std::span<float> scratch) {
  MOCAP_CHECK(scratch.size() >= sizes.size(), "face reference: scratch too small");
  std::size_t n = 0;
  for (float v : sizes)
    if (std::isfinite(v)) scratch[n++] = v;
  if (n == 0) return kNaN;
  const auto middle = scratch.begin() + static_cast<std::ptrdiff_t>(n / 2);
  std::nth_element(scratch.begin(), middle, scratch.begin() + static_cast<std::ptrdiff_t>(n));
  return *middle;
}

BodyScale::BodyScale(const BodyScaleConfig& config)
    : config_(config),
      ratios_(static_cast<std::size_t>(2 * config.half_window + 1)),
      scratch_(ratios_.size()) {
  MOCAP_CHECK(validate(config).ok(), "body scale: bad config");
}

void BodyScale::reset(float reference) {
  config_.reference = reference;
  MOCAP_CHECK(validate(config_).ok(), "body scale: bad reference");
  pushed_ = 0;
  emitted_ = 0;
  last_ = 1.0f;
}

float BodyScale::ratio_of(const Joints2& joints, float face_size) const {
  float ratio = kNaN;
  if (config_.source == ScaleSource::face) {
    ratio = face_size / config_.reference;
  } else {
    float row = -std::numeric_limits<float>::infinity();
    for (Joint j : {Joint::left_ankle, Joint::right_ankle}) {
      const float v = joints[index(j)].y();
      if (std::isfinite(v)) row = std::max(row, v);
    }
    const float horizon = config_.principal_point.y();
    ratio = (row - horizon) / (config_.reference - horizon);
  }
  return std::isfinite(ratio) && ratio >= kMinRatio && ratio <= kMaxRatio ? ratio : kNaN;
}

bool BodyScale::push(const Joints2& joints, float face_size, float& scale) {
  ratios_[static_cast<std::size_t>(pushed_) % ratios_.size()] = ratio_of(joints, face_size);
  ++pushed_;
  if (pushed_ - 1 - emitted_ < config_.half_window) return false;
  scale = scale_at(emitted_++);
  return true;
}

bool BodyScale::flush(float& scale) {
  if (emitted_ >= pushed_) return false;
  scale = scale_at(emitted_++);
  return true;
}

float BodyScale::scale_at(int frame) {
  const int k = config_.half_window;
  // The ring holds frames pushed - 2K - 1 .. pushed - 1, and frame >= pushed - 1 - K.
  const int first = std::max(0, frame - k), last = std::min(frame + k, pushed_ - 1);
  std::size_t n = 0;
  for (int f = first; f <= last; ++f) {
    const float r = ratios_[static_cast<std::size_t>(f) % ratios_.size()];
    if (!std::isnan(r)) scratch_[n++] = r;
  }
  if (n == 0) return last_;
  const auto q =
      static_cast<std::size_t>(std::lround(config_.quantile * static_cast<float>(n - 1)));
  std::nth_element(scratch_.begin(), scratch_.begin() + static_cast<std::ptrdiff_t>(q),
                   scratch_.begin() + static_cast<std::ptrdiff_t>(n));
  last_ = scratch_[q];
  return last_;
}

void BodyScale::unscale(Joints2& joints, float scale, const Eigen::Vector2f& principal_point) {
  const float inverse = 1.0f / scale;
  for (Eigen::Vector2f& p : joints) p = principal_point + (p - principal_point) * inverse;
}

}  // namespace mocap
