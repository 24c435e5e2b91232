// `mocap eval`: the decoder and its baselines on a clip, measured against the clip's truth.
#include "mocap/eval/eval_run.h"

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <random>

#include "mocap/core/bvh.h"
#include "mocap/core/candidates.h"
#include "mocap/core/depth_model.h"
#include "mocap/core/link_lengths.h"
#include "mocap/core/skeleton_map.h"
#include "mocap/eval/adapted_prior.h"
#include "mocap/eval/metrics.h"
#include "mocap/eval/truth_report.h"

namespace mocap::eval {
namespace {

// Estimates for every frame of a scene from a decoder run with the given config.
// `evidence`: per frame, or empty for none.
std::vector<PoseEstimate> decode(const Scene& scene, const DecoderConfig& config, InitMode init,
                                 const LinkLengths& calibrated,
                                 const std::vector<ImageEvidence>& evidence,
                                 const std::vector<const UnaryCost*>& unary, double& us_per_frame,
                                 DecoderStats& stats, LinkLengths* lengths = nullptr) {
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

// The link lengths the box's calibration pose measures (firmware/calibration.h): each link lies
// in the image plane for the pose's 30 frames (1 s) and its length is the median of its 2D
// lengths, with the run's 2D noise on both ends; left and right are made equal. Then each is off
// by a random share of std. dev. `error` (EvalOptions::length_error).
LinkLengths calibrated_lengths(const Joints3& pose, BodyKind body, double noise_px, double error,
                               std::uint64_t seed) {
  constexpr int kFrames = 30;
  std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ULL);  // not the scene's own noise draws
  std::normal_distribution<float> unit(0.0f, 1.0f);   // scaled: a std. dev. may be 0
  const auto noise = [&] { return static_cast<float>(noise_px) * unit(rng); };
  LinkLengths lengths = lengths_of(pose, body);
  for (int l = 0; l < link_count(body); ++l) {
    std::array<float, kFrames> seen{};
    for (float& v : seen) {
      // One draw per statement: the order of operands' evaluation is unspecified.
      const float x0 = noise(), y0 = noise(), x1 = noise(), y1 = noise();
      v = std::hypot(lengths.px[l] + x1 - x0, y1 - y0);
    }
    std::nth_element(seen.begin(), seen.begin() + kFrames / 2, seen.end());
    lengths.px[l] = seen[kFrames / 2];
  }
  average_left_right(lengths, body);
  for (int l = 0; l < link_count(body); ++l)
    lengths.px[l] *= 1.0f + static_cast<float>(error) * unit(rng);
  return lengths;
}

// Metrics of a decoder's poses against the scene's truth.
MetricsSummary score(const Scene& scene, const std::vector<PoseEstimate>& estimates,
                     BodyKind body) {
  MetricsAccumulator m(body, scene.mm_per_px);
  for (std::size_t i = 0; i < estimates.size(); ++i) m.add(scene.truth[i], estimates[i].joints);
  return m.summary();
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

// Calibration of the per-link sign confidence: over the link-frames that flip accuracy counts,
// bins of predicted confidence against the observed share of right signs; for all of them, for
// the signs the search decided and for those the depth smoother gave (links in the plane). And
// the share of right decided signs per cost-margin bin (the knots of kConfidenceMarginKnots),
// from which scripts/fit_confidence fits the decoder's confidence table.
class Calibration {
 public:
  static constexpr int kBins = 5;  // [0.5, 0.6), ..., [0.9, 1.0]
  void add(double confidence, bool right) {
    const double c = std::clamp(confidence, 0.5, 1.0);
    const int b = std::min(static_cast<int>((c - 0.5) * 2 * kBins), kBins - 1);
    ++count_[b];
    right_[b] += right;
    predicted_[b] += c;
    brier_ += (c - right) * (c - right);
    ++total_;
  }
  nlohmann::json json() const {
    nlohmann::json bins = nlohmann::json::array();
    double ece = 0;
    for (int b = 0; b < kBins; ++b) {
      const double lo = 0.5 + 0.5 * b / kBins;
      nlohmann::json bin = {{"lo", lo}, {"hi", lo + 0.5 / kBins}, {"count", count_[b]}};
      if (count_[b] > 0) {
        const double p = predicted_[b] / count_[b], o = static_cast<double>(right_[b]) / count_[b];
        bin["mean_confidence"] = p;
        bin["accuracy"] = o;
        ece += std::abs(p - o) * count_[b];
      }
      bins.push_back(bin);
    }
    return {{"bins", bins},
            {"link_frames", total_},
            {"expected_calibration_error", total_ ? ece / total_ : 0.0},
            {"brier", total_ ? brier_ / total_ : 0.0}};
  }

 private:
  std::array<int, kBins> count_{}, right_{};
  std::array<double, kBins> predicted_{};
  double brier_ = 0;
  int total_ = 0;
};

nlohmann::json calibration_json(const Scene& scene, const std::vector<PoseEstimate>& online,
                                BodyKind body) {
  Calibration all, decided, in_plane;
  constexpr std::size_t kKnots = kConfidenceMarginKnots.size();
  std::array<int, kKnots> margin_count{}, margin_right{}, z_count{}, z_right{};
  std::array<int, kMaxLinks> far_count{}, far_right{};  // margins beyond the last knot, per link
  const auto bin_of = [&](float x) {
    std::size_t k = 0;
    while (k + 1 < kKnots && !(x < kConfidenceMarginKnots[k + 1])) ++k;
    return k;
  };
  for (std::size_t i = 0; i < online.size(); ++i) {
    for (int l = 0; l < link_count(body); ++l) {
      const Joints3& t = scene.truth[i];
      const Eigen::Vector3f d = t[index(kLinks[l].child)] - t[index(kLinks[l].parent)];
      if (d.z() == 0 || std::abs(d.z()) < kFlipMinDepthShare * d.norm()) continue;
      const Joints3& e = online[i].joints;
      const float dz = e[index(kLinks[l].child)].z() - e[index(kLinks[l].parent)].z();
      const bool ok = dz != 0 && (dz > 0) == (d.z() > 0);
      const double c = online[i].sign_confidence[l];
      all.add(c, ok);
      const float margin = online[i].sign_margin[l];
      if (margin < 0) {
        in_plane.add(c, ok);
        const std::size_t k = bin_of(online[i].sign_z[l]);
        ++z_count[k];
        z_right[k] += ok;
        continue;
      }
      decided.add(c, ok);
      const std::size_t k = bin_of(margin);
      ++margin_count[k];
      margin_right[k] += ok;
      if (!(margin < kConfidenceMarginKnots.back())) {
        ++far_count[static_cast<std::size_t>(l)];
        far_right[static_cast<std::size_t>(l)] += ok;
      }
    }
  }
  nlohmann::json j = all.json();
  j["decided"] = decided.json();
  j["in_plane"] = in_plane.json();
  nlohmann::json margins = nlohmann::json::array();
  for (std::size_t k = 0; k < kKnots; ++k)
    margins.push_back({{"from_nats", kConfidenceMarginKnots[k]},
                       {"count", margin_count[k]},
                       {"right", margin_right[k]}});
  j["margin_bins"] = margins;
  nlohmann::json zs = nlohmann::json::array();
  for (std::size_t k = 0; k < kKnots; ++k)
    zs.push_back(
        {{"from", kConfidenceMarginKnots[k]}, {"count", z_count[k]}, {"right", z_right[k]}});
  j["in_plane_z_bins"] = zs;
  nlohmann::json far = nlohmann::json::object();
  for (int l = 0; l < link_count(body); ++l)
    far[link_name(l)] = {{"link", l},
                         {"count", far_count[static_cast<std::size_t>(l)]},
                         {"right", far_right[static_cast<std::size_t>(l)]}};
  j["largest_margin_by_link"] = far;
  return j;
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

const char* init_name(InitMode init) {
  switch (init) {
    case InitMode::truth: return "truth";
    case InitMode::lengths: return "lengths";
    case InitMode::none: return "none";
  }
  return "none";
}

std::optional<InitMode> init_from_name(std::string_view name) {
  for (InitMode m : {InitMode::truth, InitMode::lengths, InitMode::none})
    if (name == init_name(m)) return m;
  return std::nullopt;
}

Result<nlohmann::json> run_eval(std::string_view bvh_text, const EvalOptions& options) {
  auto clip = parse_bvh(bvh_text);
  if (!clip) return Error{"BVH: " + clip.error()};
  // The scene's scale needs the ankles even for the upper body, so map the full body.
  auto map = map_skeleton(*clip, BodyKind::full, options.map);
  if (!map) return Error{"skeleton: " + map.error()};
  auto scene = make_scene(model_positions(*clip, *map), clip->frame_time, options.scene);
  if (!scene) return Error{"scene: " + scene.error()};
  if (scene->observed.empty()) return Error{"scene: the clip gives no frames"};
  if (options.body_scale.mode == BodyScaleMode::floor && options.scene.body != BodyKind::full)
    return Error{"the floor scale follows the feet: it needs the full body"};
  BodyScaleOptions body_scale = options.body_scale;
  body_scale.seed += 1000003 * options.scene.seed;  // the face's errors change with the noise's
  auto body_scale_report = undo_body_scale(*scene, body_scale, options.init != InitMode::none);
  if (!body_scale_report) return Error{body_scale_report.error()};

  const BodyKind body = options.scene.body;
  DecoderConfig config = options.decoder;
  config.body = body;
  config.fps = static_cast<float>(scene->fps);
  const InitMode init = options.init;

  std::vector<ImageEvidence> evidence;
  nlohmann::json evidence_report;
  const bool occlusion = options.evidence == EvidenceMode::occlusion;
  if (occlusion || options.scale_evidence) {
    OcclusionSimulator sim(body, options.evidence_sim);
    // The size errors change with the noise seed, so --seed shows their spread too.
    ScaleSimOptions scale_options = options.scale_sim;
    scale_options.seed += 1000003 * options.scene.seed;
    if (scene->camera_distance_px > 0)  // the pinhole camera's own distance
      scale_options.camera_distance_m = scene->camera_distance_px * scene->mm_per_px / 1000;
    ScaleSimulator scale(body, scale_options, scene->mm_per_px, scene->fps);
    evidence.resize(scene->observed.size());
    for (std::size_t i = 0; i < scene->observed.size(); ++i) {
      if (occlusion) evidence[i] = sim.frame(scene->truth[i], scene->observed[i]);
      if (options.scale_evidence) scale.add_frame(scene->truth[i], evidence[i]);
    }
    const double frames = static_cast<double>(std::max<std::size_t>(evidence.size(), 1));
    if (occlusion)
      evidence_report = {{"kind", "occlusion (simulated from the truth)"},
                         {"cues_per_frame", static_cast<double>(sim.cues()) / frames},
                         {"reversed_share", sim.cues() ? static_cast<double>(sim.reversed()) /
                                                             static_cast<double>(sim.cues())
                                                       : 0.0},
                         {"error_rate", options.evidence_sim.error_rate}};
    if (options.scale_evidence)
      evidence_report["scale"] = {{"kind", "part size against the belt's, weak perspective"},
                                  {"camera_distance_m", scale_options.camera_distance_m},
                                  {"size_error", options.scale_sim.size_error},
                                  {"size_drift", options.scale_sim.size_drift},
                                  {"drift_seconds", options.scale_sim.drift_seconds},
                                  {"elbows", options.scale_sim.elbows},
                                  {"weight", config.scale_evidence_weight},
                                  {"cues_per_frame", static_cast<double>(scale.cues()) / frames}};
  }

  auto adapted = adapt_learned_prior(
      options.unary_costs,
      init == InitMode::truth && options.adapt_prior ? options.learned_prior : nullptr,
      scene->truth.front(), options.prior_adapt);
  if (!adapted) return Error{adapted.error()};
  const std::vector<const UnaryCost*>& unary = adapted->costs;

  LinkLengths known = init == InitMode::lengths
                          ? calibrated_lengths(scene->truth.front(), body, options.scene.noise_px,
                                               options.length_error, options.scene.seed)
                          : LinkLengths{};
  double us = 0;
  DecoderStats stats;
  LinkLengths lengths;
  const bool second_pass = options.second_pass && init == InitMode::none;
  nlohmann::json first_pass;
  if (second_pass) {
    LinkLengths first_lengths;
    const std::vector<PoseEstimate> first =
        decode(*scene, config, InitMode::none, known, evidence, unary, us, stats, &first_lengths);
    known = first_lengths;
    const MetricsSummary s = score(*scene, first, body);
    first_pass = {{"flip_accuracy", s.flip_accuracy}, {"mpjpe_mm", s.mpjpe_mm}};
  }
  const std::vector<PoseEstimate> online =
      decode(*scene, config, second_pass ? InitMode::lengths : init, known, evidence, unary, us,
             stats, &lengths);
  nlohmann::json j = to_json(score(*scene, online, body), body);
  j["clip"] = options.clip_name;
  j["skeleton"] = std::string(map->convention);
  j["cost"] = std::string(cost_name(config.cost));
  j["decoder"] = config.decoder == DecoderKind::fast ? "fast" : "exhaustive";
  j["lag"] = config.lag;
  j["noise_px"] = options.scene.noise_px;
  j["yaw_deg"] = options.scene.yaw_deg;
  if (scene->camera_distance_px > 0) {
    j["perspective_distance_m"] = options.scene.perspective_distance_px * scene->mm_per_px / 1000;
    j["camera_distance_m"] = scene->camera_distance_px * scene->mm_per_px / 1000;
    if (!body_scale_report->is_null()) j["body_scale"] = *body_scale_report;
  }
  j["fps"] = scene->fps;
  j["init"] = init_name(init);
  if (adapted->prior) j["prior_adapted"] = prior_adapt_report(options.prior_adapt, body);
  j["second_pass"] = second_pass;
  if (second_pass) j["first_pass"] = first_pass;
  j["decode_us_per_frame"] = us;
  j["decoder_stats"] = stats_json(stats);
  j["depth"] = config.continuous_depth ? "continuous" : "clamp";
  if (!evidence_report.is_null()) j["evidence"] = evidence_report;
  if (options.sign_timeline) {
    nlohmann::json timeline = nlohmann::json::array();
    for (std::size_t i = 0; i < online.size(); ++i)
      timeline.push_back(sign_timeline_entry(scene->truth[i], online[i].joints, body));
    j["sign_timeline"] = std::move(timeline);
  }
  j["calibration"] = calibration_json(*scene, online, body);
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
    const auto batch = decode(*scene, whole, init, known, evidence, unary, batch_us, batch_stats);
    // The batch decoder's own output (its depth model too, over a 32-frame window).
    b["batch"] = to_json(score(*scene, batch, body), body);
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
  return j;
}

}  // namespace mocap::eval
