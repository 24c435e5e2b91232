// Google Benchmark: one evaluation of each pose prior on a candidate pose (items/s = poses/s).
// The decoder calls them once per candidate of every frame.
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "mocap/core/anatomical_prior.h"
#include "mocap/core/pose_prior.h"
#include "mocap/eval/prior_file.h"

namespace {

const std::string kPrior = MOCAP_PRIOR_FILE;

// One frame's geometry, and candidate poses of it: a standing figure with every 61st depth sign
// combination.
mocap::FrameGeometry frame() {
  mocap::FrameGeometry g;
  g.neck_px = {320, 140};
  g.height_px = 400;
  const float d2[mocap::kMaxLinks][3] = {
      {0, 70, 20},   {50, 0, 12},    {10, -60, 40}, {20, -40, 40}, {-50, 0, 12},
      {-8, -65, 30}, {-30, -35, 40}, {0, -110, 30}, {36, 0, 10},   {-36, 0, 10},
      {5, -90, 35},  {-10, -88, 38}, {0, -85, 45},  {3, -90, 40}};
  for (int l = 0; l < mocap::kMaxLinks; ++l) {
    g.d2[l] = {d2[l][0], d2[l][1]};
    g.dz[l] = g.dz_seen[l] = d2[l][2];
  }
  return g;
}

std::vector<mocap::Joints3> poses() {
  const mocap::FrameGeometry g = frame();
  std::vector<mocap::Joints3> out;
  for (unsigned m = 0; m < 1U << mocap::kMaxLinks; m += 61)
    out.push_back(mocap::pose_from_mask(g, static_cast<mocap::FlipMask>(m), mocap::BodyKind::full));
  return out;
}

// As the decoder calls it: candidates of one frame, served by the factored tables (filled once).
void learned(benchmark::State& state, mocap::BodyKind body) {
  auto prior = mocap::eval::load_pose_prior(kPrior);
  if (!prior) {
    state.SkipWithError(prior.error().c_str());
    return;
  }
  const mocap::PosePriorCost cost(*prior, body);
  const auto ps = poses();
  const mocap::FrameGeometry g = frame();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(cost.cost(ps[i], g));
    if (++i == ps.size()) i = 0;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

// Every term evaluated directly (what a new frame's tables cost per entry, and any other pose).
void learned_direct(benchmark::State& state, mocap::BodyKind body) {
  auto prior = mocap::eval::load_pose_prior(kPrior);
  if (!prior) {
    state.SkipWithError(prior.error().c_str());
    return;
  }
  const auto ps = poses();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(prior->cost(ps[i], body));
    if (++i == ps.size()) i = 0;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

// Filling a new frame's tables (the first candidate of each frame).
void learned_new_frame(benchmark::State& state, mocap::BodyKind body) {
  auto prior = mocap::eval::load_pose_prior(kPrior);
  if (!prior) {
    state.SkipWithError(prior.error().c_str());
    return;
  }
  const mocap::PosePriorCost cost(*prior, body);
  const auto ps = poses();
  mocap::FrameGeometry g[2] = {frame(), frame()};
  g[1].dz[0] += 1.0f;
  const mocap::Joints3 p[2] = {mocap::pose_from_mask(g[0], 1, body),
                               mocap::pose_from_mask(g[1], 1, body)};
  int k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(cost.cost(p[k], g[k]));
    k ^= 1;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

// As the decoder calls it: candidates of one frame, served by the factored tables.
void anatomy(benchmark::State& state, mocap::BodyKind body) {
  mocap::AnatomyOptions options;
  options.body = body;
  const mocap::AnatomicalPrior cost(options);
  const auto ps = poses();
  const mocap::FrameGeometry g = frame();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(cost.cost(ps[i], g));
    if (++i == ps.size()) i = 0;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

BENCHMARK_CAPTURE(learned, upper, mocap::BodyKind::upper);
BENCHMARK_CAPTURE(learned, full, mocap::BodyKind::full);
BENCHMARK_CAPTURE(learned_direct, upper, mocap::BodyKind::upper);
BENCHMARK_CAPTURE(learned_direct, full, mocap::BodyKind::full);
BENCHMARK_CAPTURE(learned_new_frame, upper, mocap::BodyKind::upper);
BENCHMARK_CAPTURE(learned_new_frame, full, mocap::BodyKind::full);
BENCHMARK_CAPTURE(anatomy, upper, mocap::BodyKind::upper);
BENCHMARK_CAPTURE(anatomy, full, mocap::BodyKind::full);

// Filling a new frame's tables.
void anatomy_new_frame(benchmark::State& state, mocap::BodyKind body) {
  mocap::AnatomyOptions options;
  options.body = body;
  const mocap::AnatomicalPrior cost(options);
  mocap::FrameGeometry g[2] = {frame(), frame()};
  g[1].dz[0] += 1.0f;
  const mocap::Joints3 p[2] = {mocap::pose_from_mask(g[0], 1, body),
                               mocap::pose_from_mask(g[1], 1, body)};
  int k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(cost.cost(p[k], g[k]));
    k ^= 1;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK_CAPTURE(anatomy_new_frame, upper, mocap::BodyKind::upper);
BENCHMARK_CAPTURE(anatomy_new_frame, full, mocap::BodyKind::full);

}  // namespace
