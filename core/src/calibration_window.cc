// The calibration window and the body's scale between the 2D joints and the decoder (see
// calibration_window.h).
#include "mocap/core/calibration_window.h"

#include <algorithm>
#include <span>

namespace mocap {

CalibrationWindow::CalibrationWindow(const CalibrationWindowConfig& config)
    : config_(config),
      capacity_(std::max(config.frames, 0)),
      window_(static_cast<std::size_t>(std::max(capacity_, 1))),
      window_faces_(window_.size()),
      window_evidence_(config.keep_window_evidence ? window_.size() : 0) {
  if (config.follow_scale && capacity_ > 0) {
    BodyScaleConfig scale;
    scale.source = scale_source();
    scale.principal_point = config.principal_point;
    // Until a calibration sets it: one valid for either source (the image's height).
    scale.reference = 2 * config.principal_point.y();
    scale.half_window = config.scale_half_window;
    scale_ = std::make_unique<BodyScale>(scale);
    delayed_.resize(static_cast<std::size_t>(scale.half_window + 1));
    scratch_.resize(window_.size());
  }
}

ScaleSource CalibrationWindow::scale_source() const {
  return config_.body == BodyKind::full ? ScaleSource::floor : ScaleSource::face;
}

void CalibrationWindow::begin() {
  window_size_ = 0;
  decided_ = capacity_ == 0;
  calibration_ = Calibration{};
  released_ = 0;
  scale_active_ = false;
}

void CalibrationWindow::begin_without_window() {
  begin();
  decided_ = true;
}

float CalibrationWindow::face_reference() {
  const auto end = static_cast<std::size_t>(window_size_);
  const auto first =
      std::min(static_cast<std::size_t>(std::max(calibration_.first_pose_frame, 0)), end);
  return face_reference_size(std::span<const float>(window_faces_).subspan(first, end - first),
                             scratch_);
}

void CalibrationWindow::decide(CalibratedFrameSink& sink) {
  calibration_ =
      calibrate(std::span<const Joints2>(window_.data(), static_cast<std::size_t>(window_size_)),
                config_.body, config_.dancer_height_m);
  // A floor row above the horizon (a camera looking down at a dancer far off, or not level), or
  // a face never seen whole, cannot be followed: the scale stays as calibrated.
  if (calibration_.calibrated && scale_) {
    BodyScaleConfig c = scale_->config();
    c.reference = c.source == ScaleSource::floor ? calibration_.floor_row : face_reference();
    if (validate(c).ok()) {
      scale_->reset(c.reference);
      scale_active_ = true;
    }
  }
  decided_ = true;
  sink.calibrated(calibration_);
  for (int f = 0; f < window_size_; ++f) {
    const auto i = static_cast<std::size_t>(f);
    feed(window_[i], window_faces_[i], window_evidence_.empty() ? nullptr : &window_evidence_[i],
         sink);
  }
}

void CalibrationWindow::feed(const Joints2& joints, float face_size, const ImageEvidence* evidence,
                             CalibratedFrameSink& sink) {
  if (!scale_active_) return sink.take(joints, evidence, 1.0f);
  Delayed& d = delayed_[static_cast<std::size_t>(scale_->pushed()) % delayed_.size()];
  d.joints = joints;
  d.evidence = evidence ? *evidence : ImageEvidence{};
  float scale = 1;
  if (scale_->push(joints, face_size, scale)) release(scale, sink);
}

void CalibrationWindow::release(float scale, CalibratedFrameSink& sink) {
  Delayed& d = delayed_[static_cast<std::size_t>(released_++) % delayed_.size()];
  BodyScale::unscale(d.joints, scale, config_.principal_point);
  sink.take(d.joints, &d.evidence, scale);
}

void CalibrationWindow::push(const Joints2& joints, float face_size, const ImageEvidence* evidence,
                             CalibratedFrameSink& sink) {
  if (decided_) return feed(joints, face_size, evidence, sink);
  const auto i = static_cast<std::size_t>(window_size_++);
  window_[i] = joints;
  window_faces_[i] = face_size;
  if (!window_evidence_.empty()) window_evidence_[i] = evidence ? *evidence : ImageEvidence{};
  if (window_size_ == capacity_) decide(sink);
}

void CalibrationWindow::finish(CalibratedFrameSink& sink) {
  if (!decided_) decide(sink);  // a take shorter than the window
  float scale = 1;
  while (scale_active_ && scale_->flush(scale)) release(scale, sink);
}

}  // namespace mocap
