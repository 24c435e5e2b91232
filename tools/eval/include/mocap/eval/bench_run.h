// `mocap bench`: the project's performance report on a clip, run by anyone on any machine.
#pragma once

#include <optional>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "mocap/core/flip_decoder.h"
#include "mocap/core/result.h"

namespace mocap::eval {

struct BenchOptions {
  CostKind cost = CostKind::velocity;
  int lag = 10;
  double noise_px = 1;
  int repeats = 3;               // each timing is the best of this many runs (noisy machines)
  int exhaustive_frames = 300;   // the exhaustive decoder is timed on the clip's first frames
  bool continuous_depth = true;  // the depth smoother on (the default decoder)
  bool evidence = true;          // simulated occlusion cues pushed with every frame
  bool scale_evidence = false;   // and simulated scale cues (evidence_sim.h, its defaults)
  float reacquire_nats = DecoderConfig{}.reacquire_nats;  // the decoder's default
  int max_flips_per_transition = DecoderConfig{}.max_flips_per_transition;
  std::optional<float> resolution_share;  // for both bodies; unset: the decoder's defaults
  // Pose costs (priors) per body, added to both decoders; not owned.
  std::vector<const UnaryCost*> unary_upper, unary_full;
};

// Per-frame decode cost for the upper and the full body, the fast and the exhaustive decoder on
// the same frames (with their ratio and whether their paths agree), and heap allocations per
// frame after warm-up. Keys include decode_us_per_frame_upper, decode_us_per_frame_full,
// exhaustive_us_per_frame_full and allocations_per_frame.
Result<nlohmann::json> run_bench(std::string_view bvh_text, const BenchOptions& options);

}  // namespace mocap::eval
