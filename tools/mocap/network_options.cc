// The pose network's options (see network_options.h).
#include "network_options.h"

#include "mocap/firmware/box_models.h"
#include "mocap/firmware/model_files.h"
#include "mocap/firmware/network_joints_source.h"

namespace mocap::cli {

void NetworkOptions::add_to(CLI::App& command, bool with_tracker) {
  if (with_tracker)
    command
        .add_option("--tracker", tracker,
                    "network (the pose network, the box's default) | skin "
                    "(the paper's skin-colour tracker)")
        ->check(CLI::IsMember({"network", "skin"}));
  command.add_option("--model", keypoints.model, "the landmark network: lite | full")
      ->check(CLI::IsMember({"lite", "full"}));
  command.add_option("--models-dir", keypoints.models_dir,
                     "folder of the model files and SHA256SUMS (default: the shipped data/models)");
  command
      .add_option("--threads", keypoints.threads,
                  "the engine's threads (0: one per core, at most 4)")
      ->check(CLI::Range(0, 64));
  command
      .add_option("--interval", keypoints.interval,
                  "run the network every N frames, the smoother predicting between")
      ->check(CLI::Range(1, 4));
  command.add_flag("--no-heatmap", no_heatmap, "without the heatmap refinement of the points");
  command.add_flag("--no-depth-cues", no_depth_cues, "without the network's depths as evidence");
  command
      .add_option("--depth-from", depth_from,
                  "the network's depths from its world points (the box's) or its 2D points' "
                  "own depth: world | landmarks")
      ->check(CLI::IsMember({"world", "landmarks"}));
  command
      .add_option("--depth-weight", keypoints.depth_weight, "the depth cues' weight in the decoder")
      ->check(CLI::Range(0.0, 4096.0));
  command
      .add_option("--smoother-px", measurement_px,
                  "the smoother's measurement noise, px (0: the box's)")
      ->check(CLI::Range(0.0, 100.0));
  command
      .add_option("--smoother-accel", acceleration_px,
                  "the smoother's acceleration noise, px/frame (0: the box's)")
      ->check(CLI::Range(0.0, 100.0));
}

Result<eval::NetworkTracking> NetworkOptions::load(BodyKind body, int lag) const {
  firmware::BoxConfig config;
  config.body = body;
  config.decoder.lag = lag;
  config.keypoints = keypoints;
  if (no_heatmap) config.keypoints.heatmap_refinement = false;
  if (no_depth_cues) config.keypoints.depth_cues = false;
  const std::string dir = firmware::models_dir(config);
  auto detector = firmware::load_model_file(dir, firmware::kDetectorModel);
  if (!detector) return Error{detector.error()};
  auto landmarks =
      firmware::load_model_file(dir, firmware::landmark_model_file(config.keypoints.model));
  if (!landmarks) return Error{landmarks.error()};
  eval::NetworkTracking n;
  n.model = config.keypoints.model;
  n.detector = std::move(*detector);
  n.landmarks = std::move(*landmarks);
  n.config = firmware::keypoint_tracker_config(config);
  if (depth_from == "landmarks") {
    n.config.world_depth = false;
    n.config.joints.depth = keypoints::KeypointJointModel::kFittedLandmarkDepth;
  }
  n.smoother = firmware::network_smoother_options(body, lag);
  if (measurement_px > 0) n.smoother.measurement_px = measurement_px;
  if (acceleration_px > 0) n.smoother.acceleration_px = acceleration_px;
  n.depth_weight = static_cast<float>(config.keypoints.depth_weight);
  return n;
}

}  // namespace mocap::cli
