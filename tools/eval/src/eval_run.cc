// `mocap eval`: the decoder and its baselines on a clip, measured against the clip's truth. The
// pieces: the simulated evidence (eval_evidence.h), the decoder runs (eval_decode.h), the sign
// confidence's calibration (sign_confidence.h) and the baselines (eval_baselines.h).
#include "mocap/eval/eval_run.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "eval_baselines.h"
#include "eval_decode.h"
#include "eval_evidence.h"
#include "mocap/core/link_lengths.h"
#include "mocap/core/scene_from_bvh.h"
#include "mocap/eval/adapted_prior.h"
#include "mocap/eval/metrics.h"
#include "mocap/eval/truth_report.h"
#include "sign_confidence.h"

namespace mocap::eval {
namespace {

// The link lengths the box's calibration pose measures (core calibration.h): each link lies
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

nlohmann::json stats_json(const DecoderStats& s) {
  const double frames = static_cast<double>(std::max<std::int64_t>(s.frames, 1));
  return {{"nodes_per_frame", static_cast<double>(s.nodes) / frames},
          {"transitions_per_frame", static_cast<double>(s.transitions) / frames},
          {"overflow_frames", s.overflow_frames},
          {"capped_flip_frames", s.capped_flip_frames},
          {"relaxed_frames", s.relaxed_frames}};
}

// What one online run gave, and the first pass's figures with --second-pass.
struct OnlineRun {
  std::vector<PoseEstimate> poses;
  LinkLengths known, lengths;  // what it started with (InitMode::lengths), what it ended with
  double us_per_frame = 0;
  DecoderStats stats;
  bool second_pass = false;
  nlohmann::json first_pass;
};

OnlineRun decode_online(const Scene& scene, const DecoderConfig& config, const EvalOptions& options,
                        const std::vector<ImageEvidence>& evidence,
                        const std::vector<const UnaryCost*>& unary) {
  const InitMode init = options.init;
  const BodyKind body = config.body;
  OnlineRun r;
  r.known = init == InitMode::lengths
                ? calibrated_lengths(scene.truth.front(), body, options.scene.noise_px,
                                     options.length_error, options.scene.seed)
                : LinkLengths{};
  r.second_pass = options.second_pass && init == InitMode::none;
  if (r.second_pass) {
    LinkLengths first_lengths;
    const std::vector<PoseEstimate> first =
        decode_scene(scene, config, InitMode::none, r.known, evidence, unary, r.us_per_frame,
                     r.stats, &first_lengths);
    r.known = first_lengths;
    const MetricsSummary s = score_scene(scene, first, body);
    r.first_pass = {{"flip_accuracy", s.flip_accuracy}, {"mpjpe_mm", s.mpjpe_mm}};
  }
  r.poses = decode_scene(scene, config, r.second_pass ? InitMode::lengths : init, r.known, evidence,
                         unary, r.us_per_frame, r.stats, &r.lengths);
  return r;
}

// The online run's figures against the truth, and what the run was.
nlohmann::json run_report(const Scene& scene, const EvalOptions& options,
                          const DecoderConfig& config, std::string_view skeleton,
                          const OnlineRun& run, const nlohmann::json& body_scale_report,
                          const nlohmann::json& evidence_report, bool prior_adapted) {
  const BodyKind body = config.body;
  const std::vector<PoseEstimate>& online = run.poses;
  nlohmann::json j = to_json(score_scene(scene, online, body), body);
  j["clip"] = options.clip_name;
  j["skeleton"] = std::string(skeleton);
  j["cost"] = std::string(cost_name(config.cost));
  j["decoder"] = config.decoder == DecoderKind::fast ? "fast" : "exhaustive";
  j["lag"] = config.lag;
  j["noise_px"] = options.scene.noise_px;
  j["yaw_deg"] = options.scene.yaw_deg;
  if (scene.camera_distance_px > 0) {
    j["perspective_distance_m"] = options.scene.perspective_distance_px * scene.mm_per_px / 1000;
    j["camera_distance_m"] = scene.camera_distance_px * scene.mm_per_px / 1000;
    if (!body_scale_report.is_null()) j["body_scale"] = body_scale_report;
  }
  j["fps"] = scene.fps;
  j["init"] = init_name(options.init);
  if (prior_adapted) j["prior_adapted"] = prior_adapt_report(options.prior_adapt, body);
  j["second_pass"] = run.second_pass;
  if (run.second_pass) j["first_pass"] = run.first_pass;
  j["decode_us_per_frame"] = run.us_per_frame;
  j["decoder_stats"] = stats_json(run.stats);
  j["depth"] = config.continuous_depth ? "continuous" : "clamp";
  if (!evidence_report.is_null()) j["evidence"] = evidence_report;
  if (options.sign_timeline) {
    nlohmann::json timeline = nlohmann::json::array();
    for (std::size_t i = 0; i < online.size(); ++i)
      timeline.push_back(sign_timeline_entry(scene.truth[i], online[i].joints, body));
    j["sign_timeline"] = std::move(timeline);
  }
  j["calibration"] = sign_confidence_json(scene, online, body);
  report_lengths(scene, run.lengths, body, j);
  double confidence = 0;
  int confident = 0;
  for (const PoseEstimate& e : online)
    for (int l = 0; l < link_count(body); ++l)
      if (e.geometry.two_state_mask >> l & 1U) confidence += e.sign_confidence[l], ++confident;
  j["mean_sign_confidence"] = confident ? confidence / confident : 0.5;
  report_gating(scene, online, body, j);
  report_link_speeds(scene, body, j);
  report_violations(scene, online, body, j);
  return j;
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
  BvhSceneOptions bo;
  bo.map = options.map;
  auto loaded = scene_from_bvh(bvh_text, options.scene, bo);
  if (!loaded) return Error{loaded.error()};
  Scene& scene = loaded->scene;
  if (scene.observed.empty()) return Error{"scene: the clip gives no frames"};
  if (options.body_scale.mode == BodyScaleMode::floor && options.scene.body != BodyKind::full)
    return Error{"the floor scale follows the feet: it needs the full body"};
  BodyScaleOptions body_scale = options.body_scale;
  body_scale.seed += 1000003 * options.scene.seed;  // the face's errors change with the noise's
  auto body_scale_report = undo_body_scale(scene, body_scale, options.init != InitMode::none);
  if (!body_scale_report) return Error{body_scale_report.error()};

  DecoderConfig config = options.decoder;
  config.body = options.scene.body;
  config.fps = static_cast<float>(scene.fps);
  const SimulatedEvidence evidence =
      simulate_evidence(scene, options, config.scale_evidence_weight);
  auto adapted = adapt_learned_prior(
      options.unary_costs,
      options.init == InitMode::truth && options.adapt_prior ? options.learned_prior : nullptr,
      scene.truth.front(), options.prior_adapt);
  if (!adapted) return Error{adapted.error()};

  const OnlineRun run = decode_online(scene, config, options, evidence.frames, adapted->costs);
  nlohmann::json j = run_report(scene, options, config, loaded->skeleton, run, *body_scale_report,
                                evidence.report, adapted->prior != nullptr);
  if (!options.baselines) return j;
  BaselineInputs in;
  in.scene = &scene;
  in.config = config;
  in.init = options.init;
  in.known = run.known;
  in.lengths = run.lengths;
  in.evidence = &evidence.frames;
  in.unary = &adapted->costs;
  in.online = &run.poses;
  add_baselines(in, j);
  return j;
}

}  // namespace mocap::eval
