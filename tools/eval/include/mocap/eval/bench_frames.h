// The frames `mocap bench` times the trackers on: a clip filmed by the simulated camera at
// 640x480 (rendered once, before any timing), in BGR and I420, and the empty hall.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include "mocap/core/flip_decoder.h"
#include "mocap/core/result.h"
#include "mocap/core/tracking/fixed_lag_smoother.h"
#include "mocap/core/tracking/image_view.h"

namespace mocap::eval {

struct BenchFrames {
  cv::Mat background, background_yuv;  // the empty hall
  std::vector<cv::Mat> bgr, yuv;       // the clip's first frames
  double fps = 30;
};

// The first `frames` frames of the clip (the whole body filmed).
Result<BenchFrames> render_bench_frames(std::string_view bvh_text, int frames);

// A view of one of them (an I420 frame is a (3/2 height) x width single-channel Mat).
tracking::ImageView bench_view(const cv::Mat& m, bool i420);

using BenchClock = std::chrono::steady_clock;
inline double microseconds(BenchClock::duration d) {
  return std::chrono::duration<double, std::micro>(d).count();
}

// The box's per-frame work on the BGR frames: `track`, the smoother, a full-body decoder (with
// the frames' depth evidence if `evidence`), timed per frame; heap allocations are counted on
// every frame after the smoother and decoder have warmed up (lag + 2 frames).
struct PipelineTiming {
  double us_per_frame = 0, smoothing_us_per_frame = 0;
  std::int64_t allocations = 0, frames_counted = 0;
};
using TrackFn = std::function<Status(const tracking::ImageView&, tracking::TrackedFrame&)>;
PipelineTiming time_pipeline(const BenchFrames& frames, const TrackFn& track,
                             const tracking::SmootherOptions& smoother,
                             const DecoderConfig& decoder,
                             const std::vector<const UnaryCost*>& unary_costs, bool evidence);

}  // namespace mocap::eval
