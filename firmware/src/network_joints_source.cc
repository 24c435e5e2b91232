// The pose network as the box's joints source (see network_joints_source.h).
#include "mocap/firmware/network_joints_source.h"

namespace mocap::firmware {

keypoints::KeypointTrackerConfig keypoint_tracker_config(const BoxConfig& config) {
  keypoints::KeypointTrackerConfig k;
  k.width = config.camera.width;
  k.height = config.camera.height;
  k.body = config.body;
  k.threads = keypoint_threads(config.keypoints);
  k.interval = config.keypoints.interval;
  k.presence_threshold = static_cast<float>(config.keypoints.presence_threshold);
  k.heatmap_refinement = config.keypoints.heatmap_refinement;
  k.depth_cues = config.keypoints.depth_cues;
  return k;
}

tracking::SmootherOptions network_smoother_options(BodyKind body, int lag) {
  tracking::SmootherOptions o;
  o.body = body;
  o.lag = lag;
  o.measurement_px = 3.0f;
  o.acceleration_px = 8.0f;
  return o;
}

Result<std::unique_ptr<NetworkJointsSource>> NetworkJointsSource::create(
    const BoxConfig& config, keypoints::Graph detector, keypoints::Graph landmarks) {
  auto tracker = keypoints::KeypointTracker::create(keypoint_tracker_config(config),
                                                    std::move(detector), std::move(landmarks));
  if (!tracker) return Error{tracker.error()};
  return std::unique_ptr<NetworkJointsSource>(
      new NetworkJointsSource(std::move(*tracker), config.body, config.decoder.lag));
}

NetworkJointsSource::NetworkJointsSource(std::unique_ptr<keypoints::KeypointTracker> tracker,
                                         BodyKind body, int lag)
    : SmoothedJointsSource(network_smoother_options(body, lag)), tracker_(std::move(tracker)) {}

Status NetworkJointsSource::track(const platform::FrameView& frame, tracking::TrackedFrame& raw) {
  return tracker_->track(image_view(frame), raw);
}

}  // namespace mocap::firmware
