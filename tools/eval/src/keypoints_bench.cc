// The pose network's part of `mocap bench` (see keypoints_bench.h).
#include "mocap/eval/keypoints_bench.h"

#include <algorithm>
#include <chrono>

#include "mocap/core/keypoints/keypoint_tracker.h"
#include "mocap/core/keypoints/tensor_input.h"
#include "mocap/eval/alloc_counter.h"
#include "mocap/eval/bench_frames.h"

namespace mocap::eval {

Result<nlohmann::json> run_keypoints_bench(std::string_view bvh_text,
                                           const NetworkTracking& network,
                                           const KeypointsBenchOptions& options) {
  auto rendered = render_bench_frames(bvh_text, options.frames);
  if (!rendered) return Error{rendered.error()};
  const auto frames = static_cast<double>(rendered->bgr.size());
  keypoints::KeypointTrackerConfig kc = network.config;
  kc.body = BodyKind::full;
  const auto make = [&]() {
    return keypoints::KeypointTracker::create(kc, network.detector, network.landmarks);
  };

  double best_bgr = 1e300, best_yuv = 1e300, best_landmarks = 1e300, best_detector = 1e300;
  double best_pipe = 1e300, best_smooth = 1e300, best_crop = 1e300, best_crop_yuv = 1e300;
  std::int64_t allocations = 0, counted = 0;
  long long macs = 0, detector_macs = 0;
  for (int r = 0; r < options.repeats; ++r) {
    // The keypoint stage: the first frame runs the detector too, so it is timed apart.
    for (bool i420 : {false, true}) {
      auto t = make();
      if (!t) return Error{t.error()};
      macs = (*t)->landmarker().network().multiply_adds();
      detector_macs = (*t)->detector().network().multiply_adds();
      const auto& f = i420 ? rendered->yuv : rendered->bgr;
      tracking::TrackedFrame out;
      if (auto s = (*t)->track(bench_view(f[0], i420), out); !s) return Error{s.error()};
      const auto start = BenchClock::now();
      for (std::size_t i = 1; i < f.size(); ++i)
        if (auto s = (*t)->track(bench_view(f[i], i420), out); !s) return Error{s.error()};
      const double per = microseconds(BenchClock::now() - start) / (frames - 1);
      (i420 ? best_yuv : best_bgr) = std::min(i420 ? best_yuv : best_bgr, per);
    }
    // The landmark network and the detector alone, on the same frames.
    {
      auto t = make();
      if (!t) return Error{t.error()};
      tracking::TrackedFrame out;
      (void)(*t)->track(bench_view(rendered->bgr[0], false), out);
      const keypoints::Region region = (*t)->landmarks().region;
      auto landmarker = keypoints::PoseLandmarker::create(
          network.landmarks, {kc.threads, kc.heatmap_refinement, kc.world_depth});
      keypoints::DetectorOptions dopt = kc.detector;
      dopt.threads = kc.threads;
      auto detector = keypoints::PoseDetector::create(network.detector, dopt);
      if (!landmarker || !detector)
        return Error{"the networks: " + (landmarker ? detector.error() : landmarker.error())};
      keypoints::PoseLandmarks pl;
      keypoints::Detections d;
      std::vector<float> tensor(256 * 256 * 3);
      for (bool i420 : {false, true}) {
        const auto& f = i420 ? rendered->yuv : rendered->bgr;
        const auto t0 = BenchClock::now();
        for (const cv::Mat& m : f)
          keypoints::region_to_tensor(bench_view(m, i420), region, 256, {0, 1}, tensor.data());
        (i420 ? best_crop_yuv : best_crop) = std::min(
            i420 ? best_crop_yuv : best_crop, microseconds(BenchClock::now() - t0) / frames);
      }
      auto t0 = BenchClock::now();
      for (const cv::Mat& m : rendered->bgr)
        (void)(*landmarker)->run(bench_view(m, false), region, pl);
      best_landmarks = std::min(best_landmarks, microseconds(BenchClock::now() - t0) / frames);
      t0 = BenchClock::now();
      for (const cv::Mat& m : rendered->bgr) (void)(*detector)->detect(bench_view(m, false), d);
      best_detector = std::min(best_detector, microseconds(BenchClock::now() - t0) / frames);
    }
    // The box's pipeline: keypoints, smoother, full-body decode; allocations after warm-up.
    {
      auto t = make();
      if (!t) return Error{t.error()};
      tracking::SmootherOptions smo = network.smoother;
      smo.body = BodyKind::full;
      smo.lag = options.lag;
      DecoderConfig dc;
      dc.body = BodyKind::full;
      dc.lag = options.lag;
      dc.fps = static_cast<float>(rendered->fps);
      dc.scale_evidence_weight = network.depth_weight;
      keypoints::KeypointTracker& tracker = **t;
      const PipelineTiming p = time_pipeline(
          *rendered,
          [&](const tracking::ImageView& v, tracking::TrackedFrame& raw) {
            return tracker.track(v, raw);
          },
          smo, dc, options.unary_full, /*evidence=*/true);
      best_pipe = std::min(best_pipe, p.us_per_frame);
      best_smooth = std::min(best_smooth, p.smoothing_us_per_frame);
      allocations += p.allocations;
      counted += p.frames_counted;
    }
  }
  nlohmann::json j;
  j["keypoints_model"] = network.model;
  j["keypoints_threads"] = kc.threads;
  j["keypoints_frames"] = rendered->bgr.size();
  j["keypoints_us_per_frame"] = best_bgr;
  j["keypoints_i420_us_per_frame"] = best_yuv;
  j["landmark_network_us_per_run"] = best_landmarks;
  j["detector_us_per_run"] = best_detector;
  j["multiply_adds_per_frame"] = macs;
  j["detector_multiply_adds"] = detector_macs;
  j["crop_us_per_frame"] = best_crop;
  j["crop_i420_us_per_frame"] = best_crop_yuv;
  // The engine alone: the landmark network's run less its crop from the frame.
  j["engine_gflops"] = 2.0 * static_cast<double>(macs) / ((best_landmarks - best_crop) * 1e3);
  j["smoothing_us_per_frame"] = best_smooth;
  j["pipeline_us_per_frame"] = best_pipe;
  j["keypoints_allocations_per_frame"] =
      counted ? static_cast<double>(allocations) / static_cast<double>(counted) : 0.0;
  j["allocations_count_malloc"] = counts_malloc();
  return j;
}

}  // namespace mocap::eval
