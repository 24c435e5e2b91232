// The skin tracker's part of `mocap bench`: per-frame cost of each tracker stage at 640x480 on
// simulated-camera frames (rendering excluded), the whole tracker, the smoother, its pipeline
// (track + smooth + full-body decode), and heap allocations per frame after warm-up.
#pragma once

#include <string_view>

#include <nlohmann/json.hpp>

#include "mocap/core/result.h"
#include "mocap/core/tracking/skin_model.h"

namespace mocap::eval {

struct TrackingBenchOptions {
  int frames = 90;  // rendered once, then tracked `repeats` times (best run reported)
  int repeats = 3;
  int lag = 10;
};

// Keys: tracking_us_per_frame (BGR, full body), tracking_i420_us_per_frame,
// stage_us_per_frame {cell_masks, blobs, parts_and_joints}, smoothing_us_per_frame,
// skin_pipeline_us_per_frame (BGR track + smooth + full-body decode),
// tracking_allocations_per_frame.
Result<nlohmann::json> run_tracking_bench(std::string_view bvh_text,
                                          const tracking::SkinModel& skin,
                                          const TrackingBenchOptions& options);

}  // namespace mocap::eval
