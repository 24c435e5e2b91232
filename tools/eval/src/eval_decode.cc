// `mocap eval`'s decoder runs (see eval_decode.h).
#include "eval_decode.h"

#include <algorithm>
#include <chrono>

namespace mocap::eval {

std::vector<PoseEstimate> decode_scene(const Scene& scene, const DecoderConfig& config,
                                       InitMode init, const LinkLengths& calibrated,
                                       const std::vector<ImageEvidence>& evidence,
                                       const std::vector<const UnaryCost*>& unary,
                                       double& us_per_frame, DecoderStats& stats,
                                       LinkLengths* lengths) {
  std::vector<PoseEstimate> out(scene.observed.size());
  FlipDecoder decoder(config);
  for (const UnaryCost* u : unary) decoder.add_unary_cost(u);
  if (init == InitMode::truth) decoder.set_initial_pose(scene.truth.front());
  if (init == InitMode::lengths) decoder.set_known_lengths(calibrated);
  PoseEstimate estimate;
  std::size_t n = 0;
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < scene.observed.size(); ++i)
    if (decoder.push(scene.observed[i], evidence.empty() ? nullptr : &evidence[i], estimate))
      out[n++] = estimate;
  while (decoder.flush(estimate)) out[n++] = estimate;
  const auto stop = std::chrono::steady_clock::now();
  us_per_frame = std::chrono::duration<double, std::micro>(stop - start).count() /
                 static_cast<double>(std::max<std::size_t>(scene.observed.size(), 1));
  stats = decoder.stats();
  if (lengths) *lengths = decoder.lengths();
  return out;
}

MetricsSummary score_scene(const Scene& scene, const std::vector<PoseEstimate>& estimates,
                           BodyKind body) {
  MetricsAccumulator m(body, scene.mm_per_px);
  for (std::size_t i = 0; i < estimates.size(); ++i) m.add(scene.truth[i], estimates[i].joints);
  return m.summary();
}

}  // namespace mocap::eval
