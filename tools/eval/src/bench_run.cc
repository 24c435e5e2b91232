// `mocap bench`: decode timings and allocation counts, side by side in one run.
#include "mocap/eval/bench_run.h"

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "mocap/core/scene.h"
#include "mocap/core/scene_from_bvh.h"
#include "mocap/eval/alloc_counter.h"
#include "mocap/eval/evidence_sim.h"

namespace mocap::eval {
namespace {

struct Timed {
  double us_per_frame = 0;
  std::vector<FlipMask> masks;
  double allocations_per_frame = 0;
  double nodes_per_frame = 0;
};

// Decodes `frames` frames with the first pose known; the best time of `repeats` runs. Allocations
// are counted after a warm-up of lag + 2 frames (the decoder allocates only in its constructor).
Timed run(const Scene& scene, DecoderConfig config, std::size_t frames, int repeats,
          const std::vector<ImageEvidence>& evidence, const std::vector<const UnaryCost*>& unary) {
  Timed best;
  best.us_per_frame = 1e300;
  frames = std::min(frames, scene.observed.size());
  for (int r = 0; r < repeats; ++r) {
    Timed t;
    t.masks.reserve(frames);
    FlipDecoder decoder(config);
    for (const UnaryCost* u : unary) decoder.add_unary_cost(u);
    // Known lengths and first signs, as the box has them from its calibration pose.
    decoder.set_initial_pose(scene.truth.front());
    PoseEstimate e;
    const std::size_t warm = std::min(frames, static_cast<std::size_t>(config.lag) + 2);
    std::int64_t allocations = 0;
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < frames; ++i) {
      const std::int64_t before = allocation_count();
      if (decoder.push(scene.observed[i], evidence.empty() ? nullptr : &evidence[i], e))
        t.masks.push_back(e.mask);
      if (i >= warm) allocations += allocation_count() - before;
    }
    while (decoder.flush(e)) t.masks.push_back(e.mask);
    const auto stop = std::chrono::steady_clock::now();
    t.us_per_frame = std::chrono::duration<double, std::micro>(stop - start).count() /
                     static_cast<double>(frames);
    t.allocations_per_frame =
        frames > warm ? static_cast<double>(allocations) / static_cast<double>(frames - warm) : 0;
    t.nodes_per_frame = static_cast<double>(decoder.stats().nodes) / static_cast<double>(frames);
    if (t.us_per_frame < best.us_per_frame) best = std::move(t);
  }
  return best;
}

}  // namespace

Result<nlohmann::json> run_bench(std::string_view bvh_text, const BenchOptions& options) {
  nlohmann::json j;
  j["cost"] = std::string(cost_name(options.cost));
  j["lag"] = options.lag;
  j["noise_px"] = options.noise_px;
  j["depth"] = options.continuous_depth ? "continuous" : "clamp";
  j["evidence"] = std::string(options.evidence ? "occlusion (simulated)" : "none") +
                  (options.scale_evidence ? ", scale (simulated)" : "");
  j["reacquire_nats"] = options.reacquire_nats;
  j["max_flips_per_transition"] = options.max_flips_per_transition;
  double allocations = 0;
  for (BodyKind body : {BodyKind::upper, BodyKind::full}) {
    SceneOptions so;
    so.body = body;
    so.noise_px = options.noise_px;
    auto loaded = scene_from_bvh(bvh_text, so);
    if (!loaded) return Error{loaded.error()};
    const Scene* scene = &loaded->scene;
    DecoderConfig config;
    config.body = body;
    config.cost = options.cost;
    config.lag = options.lag;
    config.noise_px = static_cast<float>(options.noise_px);
    config.continuous_depth = options.continuous_depth;
    config.reacquire_nats = options.reacquire_nats;
    config.max_flips_per_transition = options.max_flips_per_transition;
    if (options.resolution_share) config.geometry.set_resolution_share(*options.resolution_share);
    const auto& unary = body == BodyKind::upper ? options.unary_upper : options.unary_full;
    j["unary_costs"] = unary.size();
    const std::string name(body_name(body));
    // Occlusion cues as the tracker will give them (simulated from the truth), made before the
    // timing.
    std::vector<ImageEvidence> evidence;
    if (options.evidence || options.scale_evidence) {
      OcclusionSimulator sim(body, EvidenceSimOptions{});
      ScaleSimulator scale(body, ScaleSimOptions{}, scene->mm_per_px, scene->fps);
      evidence.resize(scene->observed.size());
      for (std::size_t i = 0; i < scene->observed.size(); ++i) {
        if (options.evidence) evidence[i] = sim.frame(scene->truth[i], scene->observed[i]);
        if (options.scale_evidence) scale.add_frame(scene->truth[i], evidence[i]);
      }
      const auto frames = static_cast<double>(std::max<std::size_t>(evidence.size(), 1));
      j["evidence_cues_per_frame_" + name] =
          static_cast<double>(sim.cues() + scale.cues()) / frames;
    }
    const Timed fast =
        run(*scene, config, scene->observed.size(), options.repeats, evidence, unary);
    j["frames_" + name] = scene->observed.size();
    j["decode_us_per_frame_" + name] = fast.us_per_frame;
    j["frames_per_second_" + name] = 1e6 / fast.us_per_frame;
    j["nodes_per_frame_" + name] = fast.nodes_per_frame;
    allocations = std::max(allocations, fast.allocations_per_frame);
    // Fast and exhaustive on the same first frames.
    const auto n = static_cast<std::size_t>(options.exhaustive_frames);
    const Timed fast_head = run(*scene, config, n, options.repeats, evidence, unary);
    config.decoder = DecoderKind::exhaustive;
    const Timed exhaustive = run(*scene, config, n, 1, evidence, unary);
    j["exhaustive_frames_" + name] = std::min(n, scene->observed.size());
    j["fast_us_per_frame_on_exhaustive_frames_" + name] = fast_head.us_per_frame;
    j["exhaustive_us_per_frame_" + name] = exhaustive.us_per_frame;
    j["exhaustive_over_fast_" + name] = exhaustive.us_per_frame / fast_head.us_per_frame;
    j["same_path_" + name] = exhaustive.masks == fast_head.masks;
  }
  j["allocations_per_frame"] = allocations;
  return j;
}

}  // namespace mocap::eval
