// The pose network as the box's tracker: camera frames in, the body model's 2D joints with
// confidences, flags and depth evidence out (tracking::TrackedFrame, as the skin-colour tracker
// gives them), for the fixed-lag smoother and the decoder.
//
// Finding the dancer (BlazePose's scheme): the person detector on the first frame and whenever
// the dancer is lost; between those, each frame's region follows the previous frame's alignment
// points. One dancer: when the detector runs again after a loss, it takes the person nearest to
// where the dancer was last seen, so someone walking through the hall does not take over. A
// frame whose presence score is below the threshold loses the dancer; the detector is tried on
// that same frame, then, while nobody is found, on every `lost_detector_interval`-th frame (the
// detector costs more than twice the landmark network: a board must keep its frame rate while
// the hall is empty).
//
// Every `interval`-th frame runs the network (2: every other frame, for a board too slow for
// every one); frames between are flagged predicted with zero confidence, for the smoother to
// fill. Everything is allocated in create(); track() allocates nothing. Deterministic: the same
// frames give the same joints.
#pragma once

#include <cstdint>
#include <memory>

#include "mocap/core/keypoints/keypoint_joints.h"
#include "mocap/core/keypoints/pose_detector.h"
#include "mocap/core/keypoints/pose_landmarks.h"
#include "mocap/core/result.h"
#include "mocap/core/tracking/fixed_lag_smoother.h"
#include "mocap/core/tracking/image_view.h"

namespace mocap::keypoints {

struct KeypointTrackerConfig {
  int width = 640, height = 480;  // frames of another size are refused
  BodyKind body = BodyKind::full;
  int threads = 1;                 // the engine's worker threads (1: the caller's only)
  int interval = 1;                // run the network every this many frames
  int lost_detector_interval = 3;  // while the dancer is lost, look for her this often (frames)
  float presence_threshold = 0.5f;
  // A joint is flagged seen at or above this visibility, predicted below it.
  float seen_visibility = 0.5f;
  bool heatmap_refinement = true;
  bool depth_cues = true;  // the network's depths as the decoder's evidence (keypoint_joints.h)
  // Those depths from its world points (pose_landmarks.h), else from its 2D points' own depth:
  // the same information on these clips (the same residual), but on the image's scale.
  bool world_depth = true;
  KeypointJointModel joints{};  // joints.depth must match world_depth (create() checks nothing)
  DetectorOptions detector{};   // its threads are `threads`
};

struct KeypointTrackerStats {
  std::int64_t frames = 0;
  std::int64_t network_frames = 0;  // frames the landmark network ran on
  std::int64_t detector_runs = 0;
  std::int64_t lost_frames = 0;      // frames without the dancer
  std::int64_t people_seen_max = 0;  // the most people the detector found at once
};

class KeypointTracker {
 public:
  // Takes the two networks' graphs (tflite_graph.h). Errors: bad sizes or interval, a graph that
  // is not the detector or a landmark network, the engine refusing them.
  static Result<std::unique_ptr<KeypointTracker>> create(const KeypointTrackerConfig& config,
                                                         Graph detector, Graph landmarks);

  // Tracks one frame. Errors (nothing changed): a bad frame (tracking::check_view), the engine
  // failing.
  Status track(const tracking::ImageView& view, tracking::TrackedFrame& out);
  // Forgets the dancer: the next frame runs the detector and takes the best person.
  void reset();

  const KeypointTrackerConfig& config() const { return config_; }
  const KeypointTrackerStats& stats() const { return stats_; }
  // The last frame the network ran on, and whether it found the dancer there.
  const PoseLandmarks& landmarks() const { return landmarks_; }
  bool found() const { return found_; }
  const PoseDetector& detector() const { return *detector_; }
  const PoseLandmarker& landmarker() const { return *landmarker_; }

 private:
  KeypointTracker(const KeypointTrackerConfig& config, std::unique_ptr<PoseDetector> detector,
                  std::unique_ptr<PoseLandmarker> landmarker);
  Status find_dancer(const tracking::ImageView& view, bool& found);
  void emit(tracking::TrackedFrame& out);

  KeypointTrackerConfig config_;
  std::unique_ptr<PoseDetector> detector_;
  std::unique_ptr<PoseLandmarker> landmarker_;
  Detections detections_;
  PoseLandmarks landmarks_;
  Region region_;                    // where to look in the next frame (invalid: run the detector)
  Eigen::Vector2f last_seen_{0, 0};  // the dancer's hips when last found
  bool seen_once_ = false;
  bool found_ = false;
  std::int64_t last_detection_frame_ = -1000000;
  Joints2 last_joints_{};
  KeypointTrackerStats stats_;
};

}  // namespace mocap::keypoints
