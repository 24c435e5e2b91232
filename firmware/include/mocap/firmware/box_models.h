// The data files the box loads once at start-up: the tracker's skin colour model and the pose
// priors the decoder adds to every candidate pose (the learned prior at the config's weight, the
// anatomical priors). Paths come from the config; "" means the installed share/mocapbox/ copy
// or, in a build tree, the source tree's data/.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mocap/core/anatomical_prior.h"
#include "mocap/core/pose_prior.h"
#include "mocap/core/result.h"
#include "mocap/core/tracking/skin_model.h"
#include "mocap/firmware/config.h"

namespace mocap::firmware {

struct BoxModels {
  std::string skin_path, prior_path;
  std::optional<tracking::SkinModel> skin;
  PosePrior prior;
  std::unique_ptr<PosePriorCost> prior_cost;
  std::unique_ptr<AnatomicalPrior> anatomy;
  std::vector<const UnaryCost*> unary_costs;  // what the decoder adds (owned above)
};

// `configured` if set, else share/mocapbox/<relative> if installed, else the source tree's.
std::string data_file_path(const std::string& configured, const std::string& relative);

// Errors name the file and what is wrong with it (missing, truncated, corrupt).
Result<std::unique_ptr<BoxModels>> load_box_models(const BoxConfig& config);

}  // namespace mocap::firmware
