// `mocap track-eval`'s decoders (see track_decoders.h).
#include "track_decoders.h"

#include <cmath>

#include "track_scores.h"

namespace mocap::eval {
namespace {

DecoderConfig track_decoder_config(const TrackEvalOptions& options, double fps) {
  DecoderConfig dc;
  dc.body = options.body;
  dc.lag = options.lag;
  dc.fps = static_cast<float>(fps);
  dc.noise_px = 2.0f;
  if (options.network) dc.scale_evidence_weight = options.network->depth_weight;
  return dc;
}

}  // namespace

TrackDecoders::TrackDecoders(const TrackEvalOptions& options, const Scene& scene,
                             const std::vector<Joints3>& truth3, std::size_t lead,
                             const CalibrationWindow& start)
    : options_(options),
      scene_(scene),
      truth3_(truth3),
      lead_(lead),
      start_(start),
      calibrating_(options.init == InitMode::lengths),
      second_pass_(options.second_pass && options.init == InitMode::none),
      config_(track_decoder_config(options, scene.fps)),
      without_(config_),
      with_(config_),
      metrics_(options.body, scene.mm_per_px),
      metrics_ev_(options.body, scene.mm_per_px),
      metrics2_(options.body, scene.mm_per_px),
      metrics2_ev_(options.body, scene.mm_per_px) {
  add_costs(without_);
  add_costs(with_);
}

void TrackDecoders::add_costs(FlipDecoder& d) const {
  for (const UnaryCost* u : options_.unary_costs) d.add_unary_cost(u);
}

void TrackDecoders::set_initial_pose(const Joints3& pose) {
  without_.set_initial_pose(pose);
  with_.set_initial_pose(pose);
}

void TrackDecoders::calibrated(const Calibration& c) {
  if (!c.calibrated) return;
  without_.set_known_lengths(c.lengths);
  with_.set_known_lengths(c.lengths);
}

double TrackDecoders::calibration_scale() const {
  const double d = scene_.camera_distance_px;
  if (!calibrating_ || !(d > 0)) return 1.0;
  return d / (d - truth3_[0][index(Joint::waist)].z());
}

void TrackDecoders::add_pose(MetricsAccumulator& m, const PoseEstimate& pose) const {
  if (static_cast<std::size_t>(pose.frame) < lead_) return;
  Joints3 joints = pose.joints;
  const auto s = static_cast<float>(calibration_scale());
  for (Eigen::Vector3f& p : joints) p /= s;
  m.add(truth3_[static_cast<std::size_t>(pose.frame)], joints);
}

void TrackDecoders::take(const Joints2& joints, const ImageEvidence* evidence, float body_scale) {
  if (start_.follows_scale()) body_scales_.push_back(body_scale);
  if (second_pass_) fed_.emplace_back(joints, *evidence);
  PoseEstimate pose;
  if (without_.push(joints, nullptr, pose)) add_pose(metrics_, pose);
  if (with_.push(joints, evidence, pose)) add_pose(metrics_ev_, pose);
}

void TrackDecoders::finish() {
  PoseEstimate pose;
  while (without_.flush(pose)) add_pose(metrics_, pose);
  while (with_.flush(pose)) add_pose(metrics_ev_, pose);
  if (!second_pass_) return;
  FlipDecoder again(config_), again_ev(config_);
  add_costs(again);
  add_costs(again_ev);
  again.set_known_lengths(without_.lengths());
  again_ev.set_known_lengths(with_.lengths());
  for (const auto& [joints, evidence] : fed_) {
    if (again.push(joints, nullptr, pose)) add_pose(metrics2_, pose);
    if (again_ev.push(joints, &evidence, pose)) add_pose(metrics2_ev_, pose);
  }
  while (again.flush(pose)) add_pose(metrics2_, pose);
  while (again_ev.flush(pose)) add_pose(metrics2_ev_, pose);
}

void TrackDecoders::report(nlohmann::json& j) const {
  const BodyKind body = options_.body;
  if (start_.follows_scale()) {
    // The body's scale against the truth's at the waist (1 for the orthographic camera), over
    // the clip's frames.
    std::vector<double> error;
    const double d = scene_.camera_distance_px;
    for (std::size_t f = lead_; f < body_scales_.size() && f < truth3_.size(); ++f) {
      const double truth =
          d > 0 ? d / (d - truth3_[f][index(Joint::waist)].z()) / calibration_scale() : 1.0;
      error.push_back(std::abs(body_scales_[f] / truth - 1));
    }
    j["body_scale"] = {{"source", start_.scale_source() == ScaleSource::floor ? "floor" : "face"},
                       {"reference", start_.scale_reference()},
                       {"mean_error", mean_of(error)},
                       {"p95_error", percentile_of(error, 0.95)}};
  }
  const MetricsSummary m = metrics_.summary();
  j["mpjpe_mm"] = m.mpjpe_mm;
  j["flip_accuracy"] = m.flip_accuracy;
  j["without_evidence"] = to_json(m, body);
  j["with_evidence"] = to_json(metrics_ev_.summary(), body);
  if (second_pass_)
    j["second_pass"] = {{"without_evidence", to_json(metrics2_.summary(), body)},
                        {"with_evidence", to_json(metrics2_ev_.summary(), body)}};
  j["unary_costs"] = options_.unary_costs.size();
}

}  // namespace mocap::eval
