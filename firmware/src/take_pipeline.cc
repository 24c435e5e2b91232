// The take pipeline: calibration window, then the online decoder (see take_pipeline.h).
#include "mocap/firmware/take_pipeline.h"

#include <algorithm>
#include <cmath>

namespace mocap::firmware {
namespace {

CalibrationWindowConfig window_config(const PipelineOptions& o) {
  CalibrationWindowConfig c;
  c.body = o.body;
  c.frames = o.calibrate ? std::max(1, static_cast<int>(std::lround(o.calibration_s * o.fps))) : 0;
  c.dancer_height_m = o.dancer_height_m;
  c.follow_scale = o.body == BodyKind::full ? o.follow_floor : o.follow_face;
  c.scale_half_window = o.scale_half_window;
  c.principal_point = {0.5f * static_cast<float>(o.width), 0.5f * static_cast<float>(o.height)};
  return c;
}

}  // namespace

// The calibration window's frames go on to the decoder, its final poses into `out`.
class TakePipeline::Rows final : public CalibratedFrameSink {
 public:
  Rows(TakePipeline& p, std::span<Pose3Row> out) : p_(p), out_(out) {}
  int count() const { return n_; }

  void calibrated(const Calibration& c) override {
    if (!c.calibrated) return;
    // Lengths, no sign: every link of the pose lies in the image plane (`mocap eval` and
    // `mocap track-eval --init lengths` measure this start).
    p_.decoder_->set_known_lengths(c.lengths);
    p_.metres_per_pixel_ = c.metres_per_pixel;
  }
  void take(const Joints2& joints, const ImageEvidence* evidence, float body_scale) override {
    p_.body_scale_ = body_scale;
    if (p_.decoder_->push(joints, evidence, p_.estimate_)) p_.emit(p_.estimate_, out_, n_);
  }

 private:
  TakePipeline& p_;
  std::span<Pose3Row> out_;
  int n_ = 0;
};

TakePipeline::TakePipeline(const PipelineOptions& options)
    : options_(options),
      start_(window_config(options)),
      metres_per_pixel_(options.default_metres_per_pixel),
      confidence_ring_(static_cast<std::size_t>(start_.window_frames() + options.lag + 4 +
                                                options.scale_half_window)) {
  decoder_config_.body = options.body;
  decoder_config_.cost = options.cost;
  decoder_config_.lag = options.lag;
  decoder_config_.fps = static_cast<float>(options.fps);
  decoder_config_.noise_px = static_cast<float>(options.noise_px);
  decoder_config_.scale_evidence_weight = options.scale_evidence_weight;
  decoder_config_.geometry.body = options.body;
  decoder_config_.geometry.noise_px = static_cast<float>(options.noise_px);
}

TakePipeline::~TakePipeline() = default;

void TakePipeline::begin_take() {
  decoder_ = std::make_unique<FlipDecoder>(decoder_config_);
  for (const UnaryCost* u : options_.unary_costs) decoder_->add_unary_cost(u);
  start_.begin();
  metres_per_pixel_ = options_.default_metres_per_pixel;
  frames_ = 0;
  body_scale_ = 1.0f;
}

void TakePipeline::begin_take(const LinkLengths& known) {
  begin_take();
  start_.begin_without_window();  // no calibration window: the lengths are known
  decoder_->set_known_lengths(known);
}

const LinkLengths& TakePipeline::lengths() const { return decoder_->lengths(); }

void TakePipeline::emit(const PoseEstimate& e, std::span<Pose3Row> out, int& n) {
  Pose3Row& row = out[static_cast<std::size_t>(n++)];
  row.frame = e.frame;
  const LinkLengths& lengths = decoder_->lengths();
  const int links = link_count(options_.body);
  // The decoder's pose with every link at its skeleton length: a projection longer than the
  // link (noise) leaves the link in the image plane but too long, and the take's skeleton is
  // rigid (take.bvh reproduces these joints exactly).
  Joints3 fitted = e.joints;
  for (int l = 0; l < links; ++l) {
    const Link& link = kLinks[static_cast<std::size_t>(l)];
    const auto p = index(link.parent);
    const auto c = index(link.child);
    const Eigen::Vector3f d = e.joints[c] - e.joints[p];
    const float norm = d.norm();
    const float length = lengths.px[static_cast<std::size_t>(l)];
    fitted[c] = fitted[p] + (norm > 1e-6f && length > 0 ? Eigen::Vector3f(d * (length / norm)) : d);
  }
  const auto s = static_cast<float>(metres_per_pixel_);
  const float cx = 0.5f * static_cast<float>(options_.width);
  const float cy = 0.5f * static_cast<float>(options_.height);
  const auto& confidence =
      confidence_ring_[static_cast<std::size_t>(e.frame) % confidence_ring_.size()];
  for (std::size_t j = 0; j < row.joints_m.size(); ++j) {
    if (static_cast<int>(j) >= joint_count(options_.body)) {
      row.joints_m[j] = Eigen::Vector3f::Zero();
      row.confidence[j] = 0;
      continue;
    }
    row.joints_m[j] =
        Eigen::Vector3f((fitted[j].x() - cx) * s, (fitted[j].y() + cy) * s, fitted[j].z() * s);
    // A joint is as sure as its 2D position and the depth sign of the link that reaches it.
    const int l = link_to(static_cast<Joint>(j));
    const float sign = l < 0 ? 1.0f : e.sign_confidence[static_cast<std::size_t>(l)];
    row.confidence[j] = std::min(confidence[j], sign);
  }
}

int TakePipeline::push(const TrackedFrame& frame, std::span<Pose3Row> out) {
  confidence_ring_[static_cast<std::size_t>(frames_) % confidence_ring_.size()] = frame.confidence;
  ++frames_;
  Rows rows(*this, out);
  start_.push(frame.joints, frame.face_size, &frame.evidence, rows);
  return rows.count();
}

int TakePipeline::finish(std::span<Pose3Row> out) {
  Rows rows(*this, out);
  start_.finish(rows);  // a take shorter than the calibration window, and the scale's delay
  int n = rows.count();
  while (static_cast<std::size_t>(n) < out.size() && decoder_->flush(estimate_))
    emit(estimate_, out, n);
  return n;
}

}  // namespace mocap::firmware
