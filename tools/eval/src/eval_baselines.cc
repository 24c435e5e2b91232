// `mocap eval`'s baselines (see eval_baselines.h).
#include "eval_baselines.h"

#include <algorithm>
#include <array>
#include <bit>

#include "eval_decode.h"
#include "mocap/core/candidates.h"
#include "mocap/core/depth_model.h"
#include "mocap/eval/metrics.h"

namespace mocap::eval {
namespace {

// Metrics of a per-frame choice of masks over the decoder's own geometry.
template <typename MaskOf>
nlohmann::json score_masks(const Scene& scene, const std::vector<PoseEstimate>& reference,
                           BodyKind body, MaskOf mask_of) {
  MetricsAccumulator m(body, scene.mm_per_px);
  for (std::size_t i = 0; i < reference.size(); ++i)
    m.add(scene.truth[i], pose_from_signs(reference[i].geometry, mask_of(i), body));
  return to_json(m.summary(), body);
}

// Poses from the depth smoother given per-frame signs (where the decoder's geometry had two
// states): what continuous depth makes of a sign sequence, e.g. the true one.
template <typename SignOf>
nlohmann::json score_smoothed(const Scene& scene, const std::vector<PoseEstimate>& reference,
                              const LinkLengths& lengths, const DecoderConfig& config,
                              SignOf sign_of) {
  const BodyKind body = config.body;
  const int links = link_count(body);
  const int window = std::max(config.lag + 1, 1);
  DepthSmoother smoother(links, window,
                         DepthModelParams{config.noise_px, 1.0f / config.fps, 45.0f, 3});
  std::vector<LinkDepthObservation> obs(static_cast<std::size_t>(window * links));
  std::array<LinkDepth, kMaxLinks> out{};
  MetricsAccumulator m(body, scene.mm_per_px);
  for (std::size_t t = 0; t < reference.size(); ++t) {
    const int frames = static_cast<int>(std::min<std::size_t>(window, reference.size() - t));
    for (int f = 0; f < frames; ++f) {
      const FrameGeometry& g = reference[t + static_cast<std::size_t>(f)].geometry;
      for (int l = 0; l < links; ++l) {
        LinkDepthObservation& o = obs[static_cast<std::size_t>(f * links + l)];
        o.seen_px = g.d2[l].norm();
        o.length_px = lengths.px[l];
        o.sign = (g.two_state_mask >> l & 1U)
                     ? static_cast<std::int8_t>(sign_of(t + static_cast<std::size_t>(f), l))
                     : std::int8_t{0};
      }
    }
    smoother.finalize(obs, frames, out);
    std::array<float, kMaxLinks> dz{};
    for (int l = 0; l < links; ++l) dz[l] = out[l].dz;
    m.add(scene.truth[t], pose_from_depths(reference[t].geometry, dz, body));
  }
  return to_json(m.summary(), body);
}

}  // namespace

void add_baselines(const BaselineInputs& in, nlohmann::json& j) {
  const Scene* scene = in.scene;
  const DecoderConfig& config = in.config;
  const BodyKind body = config.body;
  const InitMode init = in.init;
  const LinkLengths& known = in.known;
  const LinkLengths& lengths = in.lengths;
  const std::vector<ImageEvidence>& evidence = *in.evidence;
  const std::vector<const UnaryCost*>& unary = *in.unary;
  const std::vector<PoseEstimate>& online = *in.online;
  nlohmann::json& b = j["baselines"];
  {
    DecoderConfig whole = config;
    whole.batch = true;
    double batch_us = 0;
    DecoderStats batch_stats;
    const auto batch =
        decode_scene(*scene, whole, init, known, evidence, unary, batch_us, batch_stats);
    // The batch decoder's own output (its depth model too, over a 32-frame window).
    b["batch"] = to_json(score_scene(*scene, batch, body), body);
  }
  {
    CandidateGenerator generator(CandidateOptions{body, config.joint_limits, config.collisions});
    std::vector<FlipMask> masks(std::size_t{1} << link_count(body));
    int truth_infeasible = 0;
    std::vector<FlipMask> best(online.size());
    for (std::size_t i = 0; i < online.size(); ++i) {
      const FrameGeometry& g = online[i].geometry;
      const float h = g.height_px;
      bool truncated = false, relaxed = false;
      const int n = generator.generate(g, h, masks, truncated, relaxed);
      // Without a temporal model every feasible pose ties: take the one with most links toward
      // the camera, the same prior as the toward-camera baseline, so the two differ by pruning.
      FlipMask pick = masks[0];
      for (int k = 1; k < n; ++k)
        if (std::popcount(masks[k]) > std::popcount(pick)) pick = masks[k];
      best[i] = static_cast<FlipMask>(pick | ~g.two_state_mask);  // in-plane links: toward too
      const auto truth_mask =
          static_cast<FlipMask>(mask_from_pose(scene->truth[i], body) & g.two_state_mask);
      if (!generator.feasible(g, h, truth_mask)) ++truth_infeasible;
    }
    b["per_frame"] = score_masks(*scene, online, body, [&](std::size_t i) { return best[i]; });
    j["truth_infeasible_share"] =
        static_cast<double>(truth_infeasible) / static_cast<double>(online.size());
  }
  b["toward_camera"] = score_masks(*scene, online, body, [&](std::size_t) {
    return static_cast<FlipMask>((1U << kMaxLinks) - 1);
  });
  b["true_signs"] = score_masks(
      *scene, online, body, [&](std::size_t i) { return mask_from_pose(scene->truth[i], body); });
  // The same sign choices with continuous depth (depth_model.h) instead of the clamp.
  const auto true_sign = [&](std::size_t i, int l) {
    const Joints3& t = scene->truth[i];
    return t[index(kLinks[l].child)].z() > t[index(kLinks[l].parent)].z() ? 1 : -1;
  };
  b["true_signs_continuous"] = score_smoothed(*scene, online, lengths, config, true_sign);
  if (init == InitMode::truth) {
    const FlipMask first = mask_from_pose(scene->truth.front(), body);
    b["keep_first"] = score_masks(*scene, online, body, [&](std::size_t) { return first; });
    b["keep_first_continuous"] =
        score_smoothed(*scene, online, lengths, config,
                       [&](std::size_t, int l) { return (first >> l & 1U) ? 1 : -1; });
  }
}

}  // namespace mocap::eval
