// The pose network's part of `mocap bench`, on simulated-camera frames at 640x480 (rendering
// excluded): the keypoint stage per frame (the landmark network on the region the last frame
// gave, its crop and read-out), the person detector per run (it runs only when the dancer is
// lost), the box's pipeline (keypoints + smoother + full-body decode), the engine's speed
// (multiply-adds per frame and GFLOP/s) and heap allocations per frame after warm-up.
#pragma once

#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "mocap/core/flip_decoder.h"
#include "mocap/core/result.h"
#include "mocap/eval/track_eval.h"

namespace mocap::eval {

struct KeypointsBenchOptions {
  int frames = 90;  // rendered once, then tracked `repeats` times (best run reported)
  int repeats = 3;
  int lag = 10;
  std::vector<const UnaryCost*> unary_full;  // the pipeline decoder's priors (not owned)
};

// Keys: keypoints_us_per_frame, landmark_network_us_per_run, detector_us_per_run,
// keypoints_i420_us_per_frame, crop_us_per_frame, crop_i420_us_per_frame, smoothing_us_per_frame,
// pipeline_us_per_frame, keypoints_allocations_per_frame, multiply_adds_per_frame,
// detector_multiply_adds, engine_gflops, keypoints_threads, keypoints_model.
Result<nlohmann::json> run_keypoints_bench(std::string_view bvh_text,
                                           const NetworkTracking& network,
                                           const KeypointsBenchOptions& options);

}  // namespace mocap::eval
