// Google Benchmark: the simulated camera's cost per 640x480 frame on the bundled CMU 05_02 clip
// (items/s = frames/s): the renderer alone, and whole captures in BGR and YUV420.
#include <fstream>
#include <sstream>

#include <benchmark/benchmark.h>

#include "mocap/core/bvh.h"
#include "mocap/core/scene.h"
#include "mocap/core/skeleton_map.h"
#include "mocap/sim/simulated_camera.h"

namespace {

const mocap::sim::ClipPoses& clip_poses() {
  static const mocap::sim::ClipPoses poses = [] {
    std::ifstream in(MOCAP_BENCH_CLIP);
    std::stringstream text;
    text << in.rdbuf();
    auto clip = mocap::parse_bvh(text.str());
    if (!clip) std::abort();
    auto map = mocap::map_skeleton(*clip, mocap::BodyKind::full);
    if (!map) std::abort();
    mocap::SceneOptions options;
    options.body = mocap::BodyKind::full;
    options.noise_px = 0;
    auto s = mocap::make_scene(mocap::model_positions(*clip, *map), clip->frame_time, options);
    if (!s) std::abort();
    return mocap::sim::ClipPoses(s->truth, s->fps);
  }();
  return poses;
}

void BM_RenderDancer(benchmark::State& state) {
  const auto& frames = clip_poses().frames();
  mocap::sim::DancerRenderer renderer(640, 480, mocap::sim::Appearance{}, true);
  std::size_t i = 0;
  for (auto _ : state) {
    renderer.render(frames[i], 400.0f);
    benchmark::DoNotOptimize(renderer.image().data);
    i = (i + 1) % frames.size();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RenderDancer)->Unit(benchmark::kMillisecond);

void BM_CaptureFrame(benchmark::State& state, mocap::sim::PixelFormat format) {
  mocap::sim::CameraOptions options;
  options.format = format;
  const auto& poses = clip_poses();
  std::optional<mocap::sim::SimulatedCamera> camera;
  auto make = [&] {
    auto c = mocap::sim::SimulatedCamera::create(options, poses);
    if (!c) std::abort();
    camera.emplace(std::move(c).value());
  };
  make();
  cv::Mat frame = camera->allocate_frame();
  mocap::sim::FrameTruth truth = camera->allocate_truth();
  for (auto _ : state) {
    if (camera->finished()) {
      state.PauseTiming();
      make();
      state.ResumeTiming();
    }
    if (!camera->capture(frame, truth)) std::abort();
    benchmark::DoNotOptimize(frame.data);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(BM_CaptureFrame, bgr, mocap::sim::PixelFormat::bgr)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CaptureFrame, yuv420, mocap::sim::PixelFormat::yuv420)
    ->Unit(benchmark::kMillisecond);

}  // namespace
