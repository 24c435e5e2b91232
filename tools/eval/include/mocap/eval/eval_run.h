// One `mocap eval` run: a BVH clip through the scene protocol, the decoder online with its lag,
// the baselines in the same run, and the metrics as JSON.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "mocap/core/flip_decoder.h"
#include "mocap/core/pose_prior.h"
#include "mocap/core/result.h"
#include "mocap/core/scene.h"
#include "mocap/eval/body_scale_undo.h"
#include "mocap/eval/evidence_sim.h"

namespace mocap::eval {

// What the decoder is given at the start: the first true pose (lengths and signs), the link
// lengths only (what the box's calibration pose measures: every link in the image plane, so no
// sign), or nothing (lengths estimated online from the 2D).
enum class InitMode { truth, lengths, none };
const char* init_name(InitMode init);
std::optional<InitMode> init_from_name(std::string_view name);
enum class EvidenceMode { none, occlusion };

struct EvalOptions {
  std::string clip_name;                                 // reported only
  std::vector<std::pair<std::string, std::string>> map;  // model joint -> BVH joint overrides
  SceneOptions scene{};
  DecoderConfig decoder{};
  InitMode init = InitMode::none;
  // With InitMode::lengths: each calibrated length off by a random share of this std. dev.
  // (0.03: 3 %), for how much the calibration's precision matters.
  double length_error = 0;
  // With InitMode::none: decode the clip a second time, the first pass's final lengths known
  // from the first frame; what decoding an uncalibrated take again at its end would give (the
  // box does not). Ignored with the other inits.
  bool second_pass = false;
  // With a pinhole camera (SceneOptions::perspective_distance_px): the body's scale undone in
  // each frame's 2D, from its true depth or from its feet (body_scale_undo.h).
  BodyScaleOptions body_scale{};
  // Simulated image evidence pushed with every frame (evidence_sim.h): an idealised tracker.
  EvidenceMode evidence = EvidenceMode::none;
  EvidenceSimOptions evidence_sim{};
  bool scale_evidence = false;  // scale cues under weak perspective, besides any occlusion cues
  ScaleSimOptions scale_sim{};
  bool baselines = true;
  // Adds "sign_timeline": per frame, the online decoder's signs (sign_timeline_entry, metrics.h).
  bool sign_timeline = false;
  // Pose costs (priors) added to every candidate of the decoder and of the batch baseline; not
  // owned, they must outlive run_eval.
  std::vector<const UnaryCost*> unary_costs;
  // The learned prior among unary_costs (null: none). With InitMode::truth it is adapted to the
  // first pose (adapted_prior.h) unless adapt_prior is false.
  const PosePriorCost* learned_prior = nullptr;
  bool adapt_prior = true;
  PriorAdaptOptions prior_adapt{};
};

// Runs the evaluation on the text of a BVH file. Errors: bad BVH, unmappable skeleton, bad
// scene. Allocates (it is a host tool); the decoder inside allocates only at start-up.
Result<nlohmann::json> run_eval(std::string_view bvh_text, const EvalOptions& options);

}  // namespace mocap::eval
