// The tracking part of `mocap bench` (see tracking_bench.h).
#include "mocap/eval/tracking_bench.h"

#include <algorithm>
#include <chrono>
#include <vector>

#include "mocap/core/flip_decoder.h"
#include "mocap/core/tracking/tracker.h"
#include "mocap/eval/alloc_counter.h"
#include "mocap/eval/bench_frames.h"

namespace mocap::eval {

Result<nlohmann::json> run_tracking_bench(std::string_view bvh_text,
                                          const tracking::SkinModel& skin,
                                          const TrackingBenchOptions& options) {
  auto rendered = render_bench_frames(bvh_text, options.frames);
  if (!rendered) return Error{rendered.error()};
  const std::vector<cv::Mat>& bgr = rendered->bgr;
  const std::vector<cv::Mat>& yuv = rendered->yuv;
  const cv::Mat& background = rendered->background;
  const cv::Mat& background_yuv = rendered->background_yuv;
  const auto frames = static_cast<double>(bgr.size());

  tracking::TrackerConfig tc;
  tc.body = BodyKind::full;
  double best_bgr = 1e300, best_yuv = 1e300, best_pipe = 1e300, best_smooth = 1e300;
  double stage_masks = 1e300, stage_blobs = 1e300, stage_rest = 1e300;
  std::int64_t allocations = 0, counted = 0;
  for (int r = 0; r < options.repeats; ++r) {
    for (bool i420 : {false, true}) {
      auto t = tracking::Tracker::create(tc, skin);
      if (!t) return Error{t.error()};
      (void)(*t)->learn_background(bench_view(i420 ? background_yuv : background, i420));
      tracking::TrackedFrame out;
      const auto& f = i420 ? yuv : bgr;
      const auto start = BenchClock::now();
      for (const cv::Mat& m : f) (void)(*t)->track(bench_view(m, i420), out);
      const double per = microseconds(BenchClock::now() - start) / frames;
      (i420 ? best_yuv : best_bgr) = std::min(i420 ? best_yuv : best_bgr, per);
    }
    // Stages one by one on the same frames (BGR).
    {
      const tracking::ColourLut lut(skin, tc.gold);
      tracking::CellClassifier cells(tc.width, tc.height, lut, tc.background);
      cells.learn_background(bench_view(background, false));
      tracking::CellMasks masks = tracking::make_cell_masks(tc.width, tc.height);
      tracking::BlobLabeller skin_blobs(tc.max_runs, tc.max_blobs),
          gold_blobs(tc.max_runs, tc.max_blobs);
      tracking::PartOptions po = tc.parts;
      po.body = tc.body;
      tracking::PartTracker parts(po);
      tracking::JointEstimator joints(tc.body, tc.joints);
      tracking::BodyJoints bj;
      ImageEvidence evidence;
      BenchClock::duration a{}, b{}, c{};
      for (const cv::Mat& m : bgr) {
        const auto t0 = BenchClock::now();
        cells.classify(bench_view(m, false), masks);
        const auto t1 = BenchClock::now();
        skin_blobs.label(masks.skin.data(), masks.width, masks.height, po.min_blob_cells);
        gold_blobs.label(masks.gold.data(), masks.width, masks.height, po.min_blob_cells);
        const auto t2 = BenchClock::now();
        parts.update(skin_blobs, gold_blobs, joints.has_torso() ? &joints.torso_quad() : nullptr,
                     evidence);
        joints.estimate(parts, bj);
        const auto t3 = BenchClock::now();
        a += t1 - t0, b += t2 - t1, c += t3 - t2;
      }
      stage_masks = std::min(stage_masks, microseconds(a) / frames);
      stage_blobs = std::min(stage_blobs, microseconds(b) / frames);
      stage_rest = std::min(stage_rest, microseconds(c) / frames);
    }
    // The pipeline: track, smooth, decode the full body; allocations after warm-up.
    {
      auto t = tracking::Tracker::create(tc, skin);
      if (!t) return Error{t.error()};
      (void)(*t)->learn_background(bench_view(background, false));
      tracking::SmootherOptions smo;
      smo.body = BodyKind::full;
      smo.lag = options.lag;
      DecoderConfig dc;
      dc.body = BodyKind::full;
      dc.lag = options.lag;
      dc.fps = static_cast<float>(rendered->fps);
      dc.noise_px = 2.0f;
      tracking::Tracker& tracker = **t;
      const PipelineTiming p = time_pipeline(
          *rendered,
          [&](const tracking::ImageView& v, tracking::TrackedFrame& raw) {
            return tracker.track(v, raw);
          },
          smo, dc, {}, /*evidence=*/false);
      best_pipe = std::min(best_pipe, p.us_per_frame);
      best_smooth = std::min(best_smooth, p.smoothing_us_per_frame);
      allocations += p.allocations;
      counted += p.frames_counted;
    }
  }
  nlohmann::json j;
  j["tracking_frames"] = bgr.size();
  j["tracking_us_per_frame"] = best_bgr;
  j["tracking_i420_us_per_frame"] = best_yuv;
  j["tracking_stage_us_per_frame"] = {
      {"cell_masks", stage_masks}, {"blobs", stage_blobs}, {"parts_and_joints", stage_rest}};
  j["smoothing_us_per_frame"] = best_smooth;
  j["skin_pipeline_us_per_frame"] = best_pipe;
  j["tracking_allocations_per_frame"] =
      counted ? static_cast<double>(allocations) / static_cast<double>(counted) : 0.0;
  return j;
}

}  // namespace mocap::eval
