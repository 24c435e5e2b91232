// `mocap eval`: the decoder and its baselines on a clip, measured against the clip's truth.
#include "mocap/eval/eval_run.h"

#include <bit>
#include <algorithm>
#include <chrono>
#include <cmath>

#include "mocap/core/bvh.h"
#include "mocap/core/candidates.h"
#include "mocap/core/skeleton_map.h"
#include "mocap/eval/metrics.h"
#include "mocap/eval/truth_report.h"

namespace mocap::eval {
namespace {

// Estimates for every frame of a scene from a decoder run with the given config.
std::vector<PoseEstimate> decode(const Scene& scene, const DecoderConfig& config, bool init,
                                 const std::vector<const UnaryCost*>& unary,
                                 double& us_per_frame, DecoderStats& stats,
                                 LinkLengths* lengths = nullptr) {
  std::vector<PoseEstimate> out(scene.observed.size());
  FlipDecoder decoder(config);
  for (const UnaryCost* u : unary) decoder.add_unary_cost(u);
  if (init) decoder.set_initial_pose(scene.truth.front());
  PoseEstimate estimate;
  std::size_t n = 0;
  const auto start = std::chrono::steady_clock::now();
  for (const Joints2& px : scene.observed)
    if (decoder.push(px, estimate)) out[n++] = estimate;
  while (decoder.flush(estimate)) out[n++] = estimate;
  const auto stop = std::chrono::steady_clock::now();
  us_per_frame = std::chrono::duration<double, std::micro>(stop - start).count() /
                 static_cast<double>(std::max<std::size_t>(scene.observed.size(), 1));
  stats = decoder.stats();
  if (lengths) *lengths = decoder.lengths();
  return out;
}

// Metrics of a per-frame choice of masks over the decoder's own geometry.
template <typename MaskOf>
nlohmann::json score_masks(const Scene& scene, const std::vector<PoseEstimate>& reference,
                           BodyKind body, MaskOf mask_of) {
  MetricsAccumulator m(body, scene.mm_per_px);
  for (std::size_t i = 0; i < reference.size(); ++i)
    m.add(scene.truth[i], pose_from_signs(reference[i].geometry, mask_of(i), body));
  return to_json(m.summary(), body);
}

nlohmann::json stats_json(const DecoderStats& s) {
  const double frames = static_cast<double>(std::max<std::int64_t>(s.frames, 1));
  return {{"nodes_per_frame", static_cast<double>(s.nodes) / frames},
          {"transitions_per_frame", static_cast<double>(s.transitions) / frames},
          {"overflow_frames", s.overflow_frames},
          {"capped_flip_frames", s.capped_flip_frames},
          {"relaxed_frames", s.relaxed_frames}};
}

}  // namespace

Result<nlohmann::json> run_eval(std::string_view bvh_text, const EvalOptions& options) {
  auto clip = parse_bvh(bvh_text);
  if (!clip) return Error{"BVH: " + clip.error()};
  // The scene's scale needs the ankles even for the upper body, so map the full body.
  auto map = map_skeleton(*clip, BodyKind::full, options.map);
  if (!map) return Error{"skeleton: " + map.error()};
  auto scene = make_scene(model_positions(*clip, *map), clip->frame_time, options.scene);
  if (!scene) return Error{"scene: " + scene.error()};
  if (scene->observed.empty()) return Error{"scene: the clip gives no frames"};

  const BodyKind body = options.scene.body;
  DecoderConfig config = options.decoder;
  config.body = body;
  config.fps = static_cast<float>(scene->fps);
  const bool init = options.init == InitMode::truth;

  double us = 0;
  DecoderStats stats;
  LinkLengths lengths;
  const std::vector<PoseEstimate> online = decode(*scene, config, init, options.unary_costs, us, stats, &lengths);
  MetricsAccumulator metrics(body, scene->mm_per_px);
  for (std::size_t i = 0; i < online.size(); ++i) metrics.add(scene->truth[i], online[i].joints);

  nlohmann::json j = to_json(metrics.summary(), body);
  j["clip"] = options.clip_name;
  j["skeleton"] = std::string(map->convention);
  j["cost"] = std::string(cost_name(config.cost));
  j["decoder"] = config.decoder == DecoderKind::fast ? "fast" : "exhaustive";
  j["lag"] = config.lag;
  j["noise_px"] = options.scene.noise_px;
  j["yaw_deg"] = options.scene.yaw_deg;
  j["fps"] = scene->fps;
  j["init"] = init ? "truth" : "none";
  j["decode_us_per_frame"] = us;
  j["decoder_stats"] = stats_json(stats);
  report_lengths(*scene, lengths, body, j);
  double confidence = 0;
  int confident = 0;
  for (const PoseEstimate& e : online)
    for (int l = 0; l < link_count(body); ++l)
      if (e.geometry.two_state_mask >> l & 1U) confidence += e.sign_confidence[l], ++confident;
  j["mean_sign_confidence"] = confident ? confidence / confident : 0.5;
  report_gating(*scene, online, body, j);
  report_link_speeds(*scene, body, j);
  report_violations(*scene, online, body, j);
  if (!options.baselines) return j;

  nlohmann::json& b = j["baselines"];
  {
    DecoderConfig whole = config;
    whole.batch = true;
    double batch_us = 0;
    DecoderStats batch_stats;
    const auto batch = decode(*scene, whole, init, options.unary_costs, batch_us, batch_stats);
    b["batch"] = score_masks(*scene, online, body, [&](std::size_t i) { return batch[i].mask; });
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
      const FlipMask truth_mask =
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
  b["true_signs"] = score_masks(*scene, online, body, [&](std::size_t i) {
    return mask_from_pose(scene->truth[i], body);
  });
  if (init) {
    const FlipMask first = mask_from_pose(scene->truth.front(), body);
    b["keep_first"] = score_masks(*scene, online, body, [&](std::size_t) { return first; });
  }
  return j;
}

}  // namespace mocap::eval
