// `mocap eval`'s baselines, measured in the same run as the decoder: the batch decoder, the best
// feasible pose per frame, every link toward the camera, the true signs (clamped and with
// continuous depth) and, with a known first pose, its signs kept.
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "mocap/core/flip_decoder.h"
#include "mocap/core/image_evidence.h"
#include "mocap/core/scene.h"
#include "mocap/eval/eval_run.h"

namespace mocap::eval {

// What the online run had: its config, start (init, known lengths), evidence and costs, its
// poses and final lengths.
struct BaselineInputs {
  const Scene* scene = nullptr;
  DecoderConfig config;
  InitMode init = InitMode::none;
  LinkLengths known, lengths;
  const std::vector<ImageEvidence>* evidence = nullptr;
  const std::vector<const UnaryCost*>* unary = nullptr;
  const std::vector<PoseEstimate>* online = nullptr;
};

// Adds j["baselines"] and j["truth_infeasible_share"] (the share of frames whose true signs the
// candidate generator prunes).
void add_baselines(const BaselineInputs& in, nlohmann::json& j);

}  // namespace mocap::eval
