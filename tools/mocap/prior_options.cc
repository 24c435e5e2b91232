// The prior options shared by `mocap eval` and `mocap track-eval`.
#include "prior_options.h"

#include "mocap/eval/prior_file.h"
#include "mocap/firmware/box_models.h"
#include "mocap/firmware/config.h"

namespace mocap::cli {

void PriorOptions::add_to(CLI::App& command, bool with_box_defaults) {
  box_defaults = with_box_defaults;
  const firmware::BoxConfig box;
  if (box_defaults) prior_weight = static_cast<float>(box.prior_weight);
  command
      .add_option("--prior", prior_path,
                  box_defaults ? "learned pose prior file; default the box's (the installed "
                                 "share/mocapbox/prior/cmu_pose_prior.bin or data/prior/)"
                               : "learned pose prior file (e.g. data/prior/cmu_pose_prior.bin); "
                                 "default none")
      ->check(CLI::ExistingFile);
  command.add_option("--prior-weight", prior_weight, "weight of the learned prior's nats")
      ->check(CLI::Range(0.0, 100.0));
  command.add_flag(
      "--anatomy", anatomy,
      box_defaults ? "the anatomical priors (soft costs past the normal ranges of motion): on by "
                     "default; with --paper, adds them"
                   : "add the anatomical priors (soft costs past the normal ranges of motion)");
  command.add_option("--anatomy-weight", anatomy_weight, "weight of the anatomical priors")
      ->check(CLI::Range(0.0, 100.0));
  if (!box_defaults) return;
  command.add_flag("--paper", paper,
                   "the paper's decoder: no learned prior and no anatomical priors (unless "
                   "--prior or --anatomy name them); by default both are on, as in the box");
}

bool PriorOptions::load(BodyKind body, std::vector<const UnaryCost*>& costs, std::string& error) {
  if (box_defaults && !paper) {
    const firmware::BoxConfig box;
    if (prior_path.empty())
      prior_path = firmware::data_file_path(box.prior, "prior/cmu_pose_prior.bin");
    anatomy = anatomy || box.anatomical_prior;
  }
  if (!prior_path.empty()) {
    auto loaded = eval::load_pose_prior(prior_path);
    if (!loaded) {
      error = loaded.error();
      return false;
    }
    prior = std::move(*loaded);
    prior_cost = std::make_unique<PosePriorCost>(prior, body, prior_weight);
    costs.push_back(prior_cost.get());
  }
  if (anatomy) {
    AnatomyOptions options;
    options.body = body;
    options.weight = anatomy_weight;
    anatomy_cost = std::make_unique<AnatomicalPrior>(options);
    costs.push_back(anatomy_cost.get());
  }
  return true;
}

nlohmann::json PriorOptions::report() const {
  nlohmann::json priors = {{"pose_prior", prior_cost ? nlohmann::json(prior_path) : nullptr},
                           {"anatomy", anatomy_cost != nullptr}};
  if (prior_cost) priors["prior_weight"] = prior_weight;
  if (anatomy_cost) priors["anatomy_weight"] = anatomy_weight;
  return {{"configuration", box_defaults && !paper ? "box" : "paper"}, {"priors", priors}};
}

}  // namespace mocap::cli
