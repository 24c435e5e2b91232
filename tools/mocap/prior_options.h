// The --prior / --prior-weight / --anatomy / --anatomy-weight options shared by `mocap eval` and
// `mocap track-eval`: the learned prior (weight 64, chosen on training clips, docs/PRIOR.md) and
// the anatomical priors, owned here and handed to the decoders as unary costs. With the box's
// defaults (`mocap eval`) both are on as the box ships them (firmware BoxConfig: the installed
// prior, its weight, the anatomical priors) unless --paper: then only what the flags name.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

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
  bool box_defaults = false;  // set by add_to(command, true)
  bool paper = false;         // --paper: the paper's decoder, no prior unless named
  PosePrior prior;
  std::unique_ptr<PosePriorCost> prior_cost;
  std::unique_ptr<AnatomicalPrior> anatomy_cost;

  // `box_defaults`: the box's priors unless --paper (which this adds).
  void add_to(CLI::App& command, bool box_defaults = false);
  // Loads what was asked for and appends it to `costs`; false (with `error`) on a bad prior file.
  bool load(BodyKind body, std::vector<const UnaryCost*>& costs, std::string& error);
  // What load() added: {"configuration": "box" | "paper", "priors": {...}}, for the report.
  nlohmann::json report() const;
};

}  // namespace mocap::cli
