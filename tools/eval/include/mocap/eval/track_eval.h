// `mocap track-eval`: a BVH clip filmed (drawn or rendered), tracked, smoothed and reconstructed;
// 2D joint errors against the truth, the share of frames with every part found, the depth cues'
// accuracy against the true depths, and end-to-end mpjpe_mm and flip_accuracy through the
// decoder.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "mocap/core/body_model.h"
#include "mocap/core/image_evidence.h"
#include "mocap/core/keypoints/keypoint_tracker.h"
#include "mocap/core/result.h"
#include "mocap/core/tracking/fixed_lag_smoother.h"
#include "mocap/core/tracking/skin_model.h"
#include "mocap/eval/drawn_dancer.h"
#include "mocap/eval/eval_run.h"

namespace mocap::eval {

// The pose network as track-eval's tracker (the box's default): its graphs and settings, as the
// box makes them (firmware NetworkJointsSource). The run sets the frame size, body and lag.
struct NetworkTracking {
  std::string model;  // lite or full
  keypoints::Graph detector, landmarks;
  keypoints::KeypointTrackerConfig config;
  tracking::SmootherOptions smoother;
  float depth_weight = 1;  // the decoder's scale_evidence_weight for the network's depth cues
};

struct TrackEvalOptions {
  std::string clip_name;
  std::vector<std::pair<std::string, std::string>> map;
  BodyKind body = BodyKind::upper;
  // truth: the first pose calibrates the tracker and the decoder; lengths: the box's take (the
  // calibration pose filmed before the clip, its lengths from core calibrate(), calibration.h);
  // none.
  InitMode init = InitMode::none;
  int lag = 10;        // smoother and decoder
  int max_frames = 0;  // 0: the whole clip
  bool i420 = false;   // feed the tracker YUV420 instead of BGR
  // The camera: the simulated camera (platform/sim) unless `drawn` (the plain 2D stand-in).
  bool drawn = false;
  std::string skin_tone = "medium", costume = "magenta";
  float light_level = 1.0f;
  DancerLook look{};          // the drawn stand-in's look
  std::string snapshot_path;  // PNG of one tracked frame (blobs, ellipses, stick figure)
  int snapshot_frame = 0;
  std::string trace_path;  // CSV per frame: part states and raw joint errors (diagnosis)
  // The simulated camera: 0 for the protocol's orthographic one, else a pinhole camera this far
  // from the nearest the body comes (as `mocap eval --perspective`).
  double pinhole_distance_m = 0;
  // With --init lengths: follow the body's scale from the tracked feet (full body) or face (upper
  // body), as the box does (firmware TakePipeline, core BodyScale).
  bool follow_scale = false;
  // With --init none: decode the tracked joints again, the first pass's final lengths known from
  // frame 0 (as `mocap redecode` does to a take without the calibration pose).
  bool second_pass = false;
  // Pose costs (priors) added to both decoders; not owned, must outlive the run.
  std::vector<const UnaryCost*> unary_costs;
  // The pose network (not owned); null: the paper's skin-colour tracker.
  const NetworkTracking* network = nullptr;
  // With the network: each frame it ran on adds its joint bases and the true joints here (the
  // clip's frames only; `mocap keypoint-fit`).
  keypoints::KeypointJointFit* fit = nullptr;
};

// `skin` is the skin tracker's colour model (unused with options.network).
Result<nlohmann::json> run_track_eval(std::string_view bvh_text, const tracking::SkinModel& skin,
                                      const TrackEvalOptions& options);

// Whether a cue's order matches the true depths: the depth of each link at the cue's image point
// (the nearest point of the link's 2D segment), from the true pose (camera frame, z toward the
// camera).
bool cue_matches_truth(const OcclusionCue& cue, const Joints3& truth);

}  // namespace mocap::eval
