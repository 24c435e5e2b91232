// The frames `mocap bench` times the trackers on (see bench_frames.h).
#include "mocap/eval/bench_frames.h"

#include <algorithm>

#include <opencv2/imgproc.hpp>

#include "mocap/core/scene.h"
#include "mocap/core/scene_from_bvh.h"
#include "mocap/eval/alloc_counter.h"
#include "mocap/sim/pose_source.h"
#include "mocap/sim/simulated_camera.h"

namespace mocap::eval {

tracking::ImageView bench_view(const cv::Mat& m, bool i420) {
  return i420 ? tracking::i420_view(m.data, m.cols, m.rows * 2 / 3)
              : tracking::packed_view(tracking::PixelFormat::bgr, m.data, m.cols, m.rows,
                                      static_cast<int>(m.step));
}

Result<BenchFrames> render_bench_frames(std::string_view bvh_text, int frames) {
  SceneOptions so;
  so.body = BodyKind::full;
  so.noise_px = 0;
  auto loaded = scene_from_bvh(bvh_text, so);
  if (!loaded) return Error{loaded.error()};
  const Scene* scene = &loaded->scene;
  const auto n =
      std::min<std::size_t>(scene->truth.size(), static_cast<std::size_t>(std::max(frames, 1)));
  const sim::ClipPoses poses(
      std::vector<Joints3>(scene->truth.begin(),
                           scene->truth.begin() + static_cast<std::ptrdiff_t>(n)),
      scene->fps);
  Joints3 off_stage = sim::zero_joints();
  for (auto& p : off_stage) p = Eigen::Vector3f(-1e5f, 0, 0);
  const sim::StillPose empty(off_stage, 1.0);
  sim::CameraOptions co;
  co.fps = scene->fps;
  auto camera = sim::SimulatedCamera::create(co, poses);
  auto empty_camera = sim::SimulatedCamera::create(co, empty);
  if (!camera || !empty_camera)
    return Error{"camera: " + (camera ? empty_camera.error() : camera.error())};
  BenchFrames out;
  out.fps = scene->fps;
  sim::FrameTruth truth = camera->allocate_truth();
  out.background = empty_camera->allocate_frame();
  if (auto s = empty_camera->capture(out.background, truth); !s) return Error{s.error()};
  cv::cvtColor(out.background, out.background_yuv, cv::COLOR_BGR2YUV_I420);
  while (!camera->finished() && out.bgr.size() < n) {
    cv::Mat m = camera->allocate_frame();
    if (auto s = camera->capture(m, truth); !s) return Error{s.error()};
    cv::Mat y;
    cv::cvtColor(m, y, cv::COLOR_BGR2YUV_I420);
    out.bgr.push_back(m);
    out.yuv.push_back(y);
  }
  return out;
}

PipelineTiming time_pipeline(const BenchFrames& frames, const TrackFn& track,
                             const tracking::SmootherOptions& smoother_options,
                             const DecoderConfig& decoder_config,
                             const std::vector<const UnaryCost*>& unary_costs, bool evidence) {
  tracking::FixedLagSmoother smoother(smoother_options);
  FlipDecoder decoder(decoder_config);
  for (const UnaryCost* u : unary_costs) decoder.add_unary_cost(u);
  tracking::TrackedFrame raw, smooth;
  PoseEstimate pose;
  PipelineTiming t;
  BenchClock::duration smoothing{};
  const std::size_t warm = static_cast<std::size_t>(smoother_options.lag) + 2;
  const auto start = BenchClock::now();
  for (std::size_t i = 0; i < frames.bgr.size(); ++i) {
    const std::int64_t before = allocation_count();
    (void)track(bench_view(frames.bgr[i], false), raw);
    const auto s0 = BenchClock::now();
    const bool ready = smoother.push(raw, smooth);
    smoothing += BenchClock::now() - s0;
    if (ready) decoder.push(smooth.joints.joints, evidence ? &smooth.evidence : nullptr, pose);
    if (i >= warm) t.allocations += allocation_count() - before, ++t.frames_counted;
  }
  const auto n = static_cast<double>(frames.bgr.size());
  t.us_per_frame = microseconds(BenchClock::now() - start) / n;
  t.smoothing_us_per_frame = microseconds(smoothing) / n;
  return t;
}

}  // namespace mocap::eval
