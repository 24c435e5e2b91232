// Google Benchmark: FlipDecoder per-frame cost on the bundled CMU excerpt (items/s = frames/s).
#include <fstream>
#include <sstream>

#include <benchmark/benchmark.h>

#include "mocap/core/bvh.h"
#include "mocap/core/flip_decoder.h"
#include "mocap/core/scene.h"
#include "mocap/core/skeleton_map.h"

namespace {

const mocap::Scene& scene(mocap::BodyKind body) {
  static const auto load = [](mocap::BodyKind b) {
    std::ifstream in(MOCAP_BENCH_CLIP);
    std::stringstream text;
    text << in.rdbuf();
    auto clip = mocap::parse_bvh(text.str());
    if (!clip) std::abort();
    auto map = mocap::map_skeleton(*clip, mocap::BodyKind::full);
    if (!map) std::abort();
    mocap::SceneOptions options;
    options.body = b;
    auto s = mocap::make_scene(mocap::model_positions(*clip, *map), clip->frame_time, options);
    if (!s) std::abort();
    return std::move(s).value();
  };
  static const mocap::Scene upper = load(mocap::BodyKind::upper);
  static const mocap::Scene full = load(mocap::BodyKind::full);
  return body == mocap::BodyKind::upper ? upper : full;
}

void decode(benchmark::State& state, mocap::BodyKind body, mocap::CostKind cost,
            mocap::DecoderKind kind, std::size_t max_frames) {
  const auto& s = scene(body);
  const std::size_t frames = std::min(max_frames, s.observed.size());
  mocap::DecoderConfig config;
  config.body = body;
  config.cost = cost;
  config.decoder = kind;
  mocap::PoseEstimate e;
  for (auto _ : state) {
    state.PauseTiming();
    mocap::FlipDecoder decoder(config);         // start-up allocation is not per-frame cost
    decoder.set_initial_pose(s.truth.front());  // as from the box's calibration pose
    state.ResumeTiming();
    for (std::size_t i = 0; i < frames; ++i)
      benchmark::DoNotOptimize(decoder.push(s.observed[i], e));
    while (decoder.flush(e)) benchmark::DoNotOptimize(e.mask);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * frames));
}

using mocap::BodyKind;
using mocap::CostKind;
using mocap::DecoderKind;
constexpr std::size_t kAll = 1 << 30;

BENCHMARK_CAPTURE(decode, upper_depth_change, BodyKind::upper, CostKind::depth_change,
                  DecoderKind::fast, kAll);
BENCHMARK_CAPTURE(decode, full_depth_change, BodyKind::full, CostKind::depth_change,
                  DecoderKind::fast, kAll);
BENCHMARK_CAPTURE(decode, upper_velocity, BodyKind::upper, CostKind::velocity, DecoderKind::fast,
                  kAll);
BENCHMARK_CAPTURE(decode, full_velocity, BodyKind::full, CostKind::velocity, DecoderKind::fast,
                  kAll);
BENCHMARK_CAPTURE(decode, full_angular, BodyKind::full, CostKind::angular, DecoderKind::fast, kAll);
BENCHMARK_CAPTURE(decode, full_hmm, BodyKind::full, CostKind::hmm, DecoderKind::fast, kAll);
// Fast and exhaustive side by side on the same first 30 frames.
BENCHMARK_CAPTURE(decode, full_depth_change_fast_30, BodyKind::full, CostKind::depth_change,
                  DecoderKind::fast, 30);
BENCHMARK_CAPTURE(decode, full_depth_change_exhaustive_30, BodyKind::full, CostKind::depth_change,
                  DecoderKind::exhaustive, 30)
    ->Iterations(1);

}  // namespace
