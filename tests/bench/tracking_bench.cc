// The tracker's stages at 640x480 on simulated-camera frames (rendering excluded): colour classes
// with background gating and clean-up, blob labelling, parts and joints, the smoother, and the
// whole tracker on BGR and I420.
#include <fstream>
#include <sstream>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/imgproc.hpp>

#include "mocap/core/bvh.h"
#include "mocap/core/scene.h"
#include "mocap/core/skeleton_map.h"
#include "mocap/core/tracking/tracker.h"
#include "mocap/eval/skin_eval.h"
#include "mocap/sim/pose_source.h"
#include "mocap/sim/simulated_camera.h"

namespace {

using namespace mocap;

struct Frames {
  std::vector<cv::Mat> bgr, yuv;
  cv::Mat background, background_yuv;
  tracking::SkinModel skin;
};

const Frames& frames() {
  static const Frames f = [] {
    Frames out;
    std::ifstream in(MOCAP_BENCH_CLIP);
    std::stringstream text;
    text << in.rdbuf();
    auto clip = parse_bvh(text.str());
    auto map = map_skeleton(*clip, BodyKind::full);
    SceneOptions so;
    so.body = BodyKind::full;
    so.noise_px = 0;
    auto scene = make_scene(model_positions(*clip, *map), clip->frame_time, so);
    const sim::ClipPoses poses(
        std::vector<Joints3>(scene->truth.begin(), scene->truth.begin() + 60), scene->fps);
    auto cam = sim::SimulatedCamera::create(sim::CameraOptions{}, poses);
    sim::FrameTruth t = cam->allocate_truth();
    for (int i = 0; i < 60; ++i) {
      cv::Mat m = cam->allocate_frame();
      (void)cam->capture(m, t);
      cv::Mat y;
      cv::cvtColor(m, y, cv::COLOR_BGR2YUV_I420);
      out.bgr.push_back(m);
      out.yuv.push_back(y);
    }
    Joints3 off = sim::zero_joints();
    for (auto& p : off) p = Eigen::Vector3f(-1e5f, 0, 0);
    const sim::StillPose empty(off, 1.0);
    auto cam0 = sim::SimulatedCamera::create(sim::CameraOptions{}, empty);
    out.background = cam0->allocate_frame();
    (void)cam0->capture(out.background, t);
    cv::cvtColor(out.background, out.background_yuv, cv::COLOR_BGR2YUV_I420);
    out.skin = *eval::load_skin_model(eval::default_skin_model_path());
    return out;
  }();
  return f;
}

tracking::ImageView view(const cv::Mat& m, bool i420) {
  return i420 ? tracking::i420_view(m.data, 640, 480)
              : tracking::packed_view(tracking::PixelFormat::bgr, m.data, 640, 480,
                                      static_cast<int>(m.step));
}

std::unique_ptr<tracking::Tracker> tracker(BodyKind body, bool i420) {
  tracking::TrackerConfig c;
  c.body = body;
  auto t = std::move(tracking::Tracker::create(c, frames().skin)).value();
  (void)t->learn_background(view(i420 ? frames().background_yuv : frames().background, i420));
  return t;
}

void BM_Tracker(benchmark::State& state) {
  const bool i420 = state.range(0) != 0;
  const BodyKind body = state.range(1) ? BodyKind::full : BodyKind::upper;
  auto t = tracker(body, i420);
  const auto& f = i420 ? frames().yuv : frames().bgr;
  tracking::TrackedFrame out;
  std::size_t i = 0;
  for (auto _ : state) {
    (void)t->track(view(f[i++ % f.size()], i420), out);
    benchmark::DoNotOptimize(out.joints.joints[0]);
  }
  state.SetLabel(std::string(i420 ? "i420 " : "bgr ") + std::string(body_name(body)));
}
BENCHMARK(BM_Tracker)
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({0, 1})
    ->Args({1, 1})
    ->Unit(benchmark::kMicrosecond);

void BM_Stage_CellMasks(benchmark::State& state) {
  const tracking::ColourLut lut(frames().skin, tracking::GoldColour{});
  tracking::CellClassifier c(640, 480, lut, tracking::BackgroundOptions{});
  c.learn_background(view(frames().background, false));
  tracking::CellMasks m = tracking::make_cell_masks(640, 480);
  std::size_t i = 0;
  for (auto _ : state) {
    c.classify(view(frames().bgr[i++ % frames().bgr.size()], false), m);
    benchmark::DoNotOptimize(m.skin.data());
  }
}
BENCHMARK(BM_Stage_CellMasks)->Unit(benchmark::kMicrosecond);

void BM_Stage_Blobs(benchmark::State& state) {
  auto t = tracker(BodyKind::upper, false);
  tracking::TrackedFrame out;
  (void)t->track(view(frames().bgr[30], false), out);
  const tracking::CellMasks& m = t->masks();
  tracking::BlobLabeller skin(20000, 64), gold(20000, 64);
  for (auto _ : state) {
    skin.label(m.skin.data(), m.width, m.height, 12);
    gold.label(m.gold.data(), m.width, m.height, 12);
    benchmark::DoNotOptimize(skin.blob_count());
  }
}
BENCHMARK(BM_Stage_Blobs)->Unit(benchmark::kMicrosecond);

void BM_Stage_Smoother(benchmark::State& state) {
  tracking::SmootherOptions o;
  o.body = BodyKind::full;
  tracking::FixedLagSmoother s(o);
  tracking::TrackedFrame in, out;
  in.joints.confidence.fill(1.0f);
  std::int64_t k = 0;
  for (auto _ : state) {
    in.frame = k;
    for (auto& j : in.joints.joints) j = Eigen::Vector2f(static_cast<float>(k % 100), 5);
    ++k;
    benchmark::DoNotOptimize(s.push(in, out));
  }
}
BENCHMARK(BM_Stage_Smoother)->Unit(benchmark::kMicrosecond);

}  // namespace
