// `mocap track-eval`'s decoders: the smoothed joints, behind the box's calibration window and
// body scale (core CalibrationWindow), through two decoders, without the image's depth evidence
// and with it, scored against the truth; and with --second-pass the same joints again, the first
// pass's final lengths known (as `mocap redecode`).
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "mocap/core/calibration_window.h"
#include "mocap/core/flip_decoder.h"
#include "mocap/core/scene.h"
#include "mocap/eval/metrics.h"
#include "mocap/eval/track_eval.h"

namespace mocap::eval {

class TrackDecoders final : public CalibratedFrameSink {
 public:
  // `truth3`: each frame's true pose (camera frame), filled as it is filmed, before its joints
  // come here; frames before `lead` (the calibration pose) are not scored. `start` is what feeds
  // this (for the scale it followed). All must outlive this.
  TrackDecoders(const TrackEvalOptions& options, const Scene& scene,
                const std::vector<Joints3>& truth3, std::size_t lead,
                const CalibrationWindow& start);

  // --init truth: the first pose known to both decoders.
  void set_initial_pose(const Joints3& pose);
  void calibrated(const Calibration& calibration) override;
  void take(const Joints2& joints, const ImageEvidence* evidence, float body_scale) override;
  // After the last frame: the poses still inside the lag, then the second pass.
  void finish();

  // A pinhole camera shows the calibration pose at the scale of its own distance, and the
  // decoder's lengths (and the box's metres per pixel) come from there: poses are scored after
  // taking that scale off, as the box's metric take would be. 1 otherwise.
  double calibration_scale() const;
  float scale_evidence_weight() const { return config_.scale_evidence_weight; }
  // mpjpe_mm, flip_accuracy, without_evidence, with_evidence, second_pass, body_scale (when it
  // was followed), unary_costs.
  void report(nlohmann::json& j) const;

 private:
  void add_pose(MetricsAccumulator& m, const PoseEstimate& pose) const;
  void add_costs(FlipDecoder& d) const;

  const TrackEvalOptions& options_;
  const Scene& scene_;
  const std::vector<Joints3>& truth3_;
  std::size_t lead_;
  const CalibrationWindow& start_;
  bool calibrating_, second_pass_;
  DecoderConfig config_;
  FlipDecoder without_, with_;
  MetricsAccumulator metrics_, metrics_ev_, metrics2_, metrics2_ev_;
  std::vector<std::pair<Joints2, ImageEvidence>>
      fed_;  // what the decoders were fed, for the second pass
  std::vector<float> body_scales_;
};

}  // namespace mocap::eval
