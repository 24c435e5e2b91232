// The pose network's options shared by `mocap track-eval`, `mocap keypoint-fit` and `mocap bench`:
// the box's defaults (firmware KeypointsConfig, NetworkJointsSource) unless overridden, the model
// files loaded and checked as the box loads them (firmware model_files.h).
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "mocap/eval/track_eval.h"
#include "mocap/firmware/config.h"

namespace mocap::cli {

struct NetworkOptions {
  firmware::KeypointsConfig keypoints;            // the box's defaults
  float measurement_px = 0, acceleration_px = 0;  // the smoother's; 0: the box's
  bool no_heatmap = false, no_depth_cues = false;
  std::string depth_from = "world";
  std::string tracker = "network";

  // `with_tracker`: also --tracker network|skin.
  void add_to(CLI::App& command, bool with_tracker);
  bool skin() const { return tracker == "skin"; }
  // The networks and settings, as the box would make them for `body` and `lag`.
  Result<eval::NetworkTracking> load(BodyKind body, int lag) const;
};

}  // namespace mocap::cli
