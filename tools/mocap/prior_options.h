// The --prior / --prior-weight / --anatomy / --anatomy-weight options shared by `mocap eval` and
// `mocap track-eval`: the learned prior (weight 64, chosen on training clips, docs/PRIOR.md) and
// the anatomical priors, owned here and handed to the decoders as unary costs.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "mocap/core/anatomical_prior.h"
#include "mocap/core/body_model.h"
#include "mocap/core/flip_decoder.h"
#include "mocap/core/pose_prior.h"

namespace mocap::cli {

struct PriorOptions {
  std::string prior_path;
  float prior_weight = 64.0f;  // with re-acquisition (DecoderConfig::reacquire_nats)
  bool anatomy = false;
  float anatomy_weight = 1.0f;
  PosePrior prior;
  std::unique_ptr<PosePriorCost> prior_cost;
  std::unique_ptr<AnatomicalPrior> anatomy_cost;

  void add_to(CLI::App& command);
  // Loads what was asked for and appends it to `costs`; false (with `error`) on a bad prior file.
  bool load(BodyKind body, std::vector<const UnaryCost*>& costs, std::string& error);
};

}  // namespace mocap::cli
