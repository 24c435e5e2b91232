// `mocap eval`'s decoder runs: a scene's observed joints through a FlipDecoder, timed, and the
// poses scored against the scene's truth.
#pragma once

#include <vector>

#include "mocap/core/flip_decoder.h"
#include "mocap/core/image_evidence.h"
#include "mocap/core/scene.h"
#include "mocap/eval/eval_run.h"
#include "mocap/eval/metrics.h"

namespace mocap::eval {

// Estimates for every frame of a scene from a decoder run with the given config, starting as
// `init` says (`calibrated`: the lengths for InitMode::lengths). `evidence`: per frame, or empty
// for none. Sets the decoder's time per frame, its stats and (if given) its final lengths.
std::vector<PoseEstimate> decode_scene(const Scene& scene, const DecoderConfig& config,
                                       InitMode init, const LinkLengths& calibrated,
                                       const std::vector<ImageEvidence>& evidence,
                                       const std::vector<const UnaryCost*>& unary,
                                       double& us_per_frame, DecoderStats& stats,
                                       LinkLengths* lengths = nullptr);

// Metrics of a decoder's poses against the scene's truth.
MetricsSummary score_scene(const Scene& scene, const std::vector<PoseEstimate>& estimates,
                           BodyKind body);

}  // namespace mocap::eval
