// The data files the box loads once at start-up: the pose networks (with `tracker: network`,
// model_files.h) or the skin tracker's colour model (`tracker: skin`), and the pose priors the
// decoder adds to every candidate pose (the learned prior at the config's weight, the anatomical
// priors). Paths come from the config; "" means the installed share/mocapbox/ copy or, in a
// build tree, the source tree's data/.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mocap/core/anatomical_prior.h"
#include "mocap/core/keypoints/tflite_graph.h"
#include "mocap/core/pose_prior.h"
#include "mocap/core/result.h"
#include "mocap/core/tracking/skin_model.h"
#include "mocap/firmware/config.h"

namespace mocap::firmware {

struct BoxModels {
  std::string skin_path, prior_path;
  std::optional<tracking::SkinModel> skin;  // tracker: skin
  // tracker: network. The graphs are handed to the tracker (moved out) when it is made.
  std::string detector_path, landmarks_path;
  std::optional<keypoints::Graph> detector, landmarks;
  PosePrior prior;
  std::unique_ptr<PosePriorCost> prior_cost;
  std::unique_ptr<AnatomicalPrior> anatomy;
  std::vector<const UnaryCost*> unary_costs;  // what the decoder adds (owned above)
};

// `configured` if set, else share/mocapbox/<relative> if installed, else the source tree's.
std::string data_file_path(const std::string& configured, const std::string& relative);
// The folder of the pose networks: keypoints.models_dir, or data_file_path's "models".
std::string models_dir(const BoxConfig& config);

// Errors name the file and what is wrong with it (missing, truncated, corrupt). Without
// `with_tracker`, the priors only (a second pass over a take's recorded 2D joints).
Result<std::unique_ptr<BoxModels>> load_box_models(const BoxConfig& config,
                                                   bool with_tracker = true);

}  // namespace mocap::firmware
