// The pose network as a tracker: detector, landmarks, region to region (see keypoint_tracker.h).
#include "mocap/core/keypoints/keypoint_tracker.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mocap::keypoints {
namespace {

// A region smaller than this (px) cannot hold a body the network would find.
constexpr float kMinRegionPx = 16.0f;

bool usable(const Region& r) {
  return r.valid() && std::isfinite(r.size) && r.size >= kMinRegionPx && r.centre.allFinite() &&
         std::isfinite(r.rotation);
}

}  // namespace

Result<std::unique_ptr<KeypointTracker>> KeypointTracker::create(
    const KeypointTrackerConfig& config, Graph detector, Graph landmarks) {
  if (config.width <= 0 || config.height <= 0) return Error{"keypoints: frame size not positive"};
  if (config.interval < 1) return Error{"keypoints: interval must be at least 1"};
  if (config.lost_detector_interval < 1)
    return Error{"keypoints: lost_detector_interval must be at least 1"};
  if (config.threads < 1) return Error{"keypoints: threads must be at least 1"};
  DetectorOptions d = config.detector;
  d.threads = config.threads;
  auto det = PoseDetector::create(std::move(detector), d);
  if (!det) return Error{"person detector: " + det.error()};
  LandmarkerOptions l;
  l.threads = config.threads;
  l.heatmap_refinement = config.heatmap_refinement;
  l.world_depth = config.world_depth;
  auto lm = PoseLandmarker::create(std::move(landmarks), l);
  if (!lm) return Error{"landmark network: " + lm.error()};
  return std::unique_ptr<KeypointTracker>(
      new KeypointTracker(config, std::move(*det), std::move(*lm)));
}

KeypointTracker::KeypointTracker(const KeypointTrackerConfig& config,
                                 std::unique_ptr<PoseDetector> detector,
                                 std::unique_ptr<PoseLandmarker> landmarker)
    : config_(config), detector_(std::move(detector)), landmarker_(std::move(landmarker)) {}

void KeypointTracker::reset() {
  region_ = Region{};
  seen_once_ = found_ = false;
  last_detection_frame_ = -1000000;
}

Status KeypointTracker::find_dancer(const tracking::ImageView& view, bool& found) {
  found = false;
  ++stats_.detector_runs;
  if (auto s = detector_->detect(view, detections_); !s) return s;
  stats_.people_seen_max = std::max<std::int64_t>(stats_.people_seen_max, detections_.count);
  // The dancer is the person nearest where they were last seen (at the start: the best score);
  // the runner-up gets a chance if the network does not find a pose there.
  int order[2] = {-1, -1};
  for (int i = 0; i < detections_.count; ++i) {
    const auto rank = [&](int k) {
      return seen_once_ ? (detections_.items[static_cast<std::size_t>(k)].points[0] - last_seen_)
                              .squaredNorm()
                        : static_cast<float>(k);
    };
    if (order[0] < 0 || rank(i) < rank(order[0])) {
      order[1] = order[0];
      order[0] = i;
    } else if (order[1] < 0 || rank(i) < rank(order[1])) {
      order[1] = i;
    }
  }
  for (int k : order) {
    if (k < 0) break;
    const Region r = detections_.items[static_cast<std::size_t>(k)].region();
    if (!usable(r)) continue;
    if (auto s = landmarker_->run(view, r, landmarks_); !s) return s;
    ++stats_.network_frames;
    if (landmarks_.presence >= config_.presence_threshold) {
      found = true;
      return Ok{};
    }
  }
  return Ok{};
}

Status KeypointTracker::track(const tracking::ImageView& view, tracking::TrackedFrame& out) {
  if (auto s = tracking::check_view(view, config_.width, config_.height); !s) return s;
  out.frame = stats_.frames++;
  out.face_size = std::numeric_limits<float>::quiet_NaN();
  out.outliers = 0;
  if (found_ && (out.frame % config_.interval) != 0) {
    // A frame between the network's: the smoother predicts it.
    out.joints.joints = last_joints_;
    out.joints.confidence.fill(0.0f);
    out.joints.flags.fill(tracking::JointFlag::predicted);
    out.evidence.clear();
    out.all_parts_found = true;
    return Ok{};
  }
  bool found = false;
  const bool tracking = usable(region_);
  if (tracking) {
    if (auto s = landmarker_->run(view, region_, landmarks_); !s) return s;
    ++stats_.network_frames;
    found = landmarks_.presence >= config_.presence_threshold;
  }
  // Lost this frame: look at once; lost already: every lost_detector_interval-th frame.
  if (!found && (tracking || out.frame - last_detection_frame_ >= config_.lost_detector_interval)) {
    last_detection_frame_ = out.frame;
    if (auto s = find_dancer(view, found); !s) return s;
  }
  found_ = found;
  if (found) {
    region_ = landmarks_.next_region();
    last_seen_ = landmarks_.points[landmark::align_centre].image;
    seen_once_ = true;
  } else {
    region_ = Region{};
    ++stats_.lost_frames;
  }
  emit(out);
  return Ok{};
}

void KeypointTracker::emit(tracking::TrackedFrame& out) {
  out.evidence.clear();
  out.all_parts_found = found_;
  if (!found_) {
    out.joints.joints = last_joints_;
    out.joints.confidence.fill(0.0f);
    out.joints.flags.fill(tracking::JointFlag::lost);
    return;
  }
  const JointBases bases = joint_bases(landmarks_);
  out.joints.joints = joints_from_bases(bases, config_.joints);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const float v = std::clamp(bases.visibility[j], 0.0f, 1.0f);
    out.joints.confidence[j] = v;
    out.joints.flags[j] =
        v >= config_.seen_visibility ? tracking::JointFlag::seen : tracking::JointFlag::predicted;
  }
  last_joints_ = out.joints.joints;
  if (config_.depth_cues) depth_cues(bases, config_.joints, config_.body, out.evidence);
}

}  // namespace mocap::keypoints
