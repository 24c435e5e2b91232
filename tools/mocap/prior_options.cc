// The prior options shared by `mocap eval` and `mocap track-eval`.
#include "prior_options.h"

#include "mocap/eval/prior_file.h"

namespace mocap::cli {

void PriorOptions::add_to(CLI::App& command) {
  command
      .add_option("--prior", prior_path,
                  "learned pose prior file (e.g. data/prior/cmu_pose_prior.bin); default none")
      ->check(CLI::ExistingFile);
  command.add_option("--prior-weight", prior_weight, "weight of the learned prior's nats")
      ->check(CLI::Range(0.0, 100.0));
  command.add_flag("--anatomy", anatomy,
                   "add the anatomical priors (soft costs past the normal ranges of motion)");
  command.add_option("--anatomy-weight", anatomy_weight, "weight of the anatomical priors")
      ->check(CLI::Range(0.0, 100.0));
}

bool PriorOptions::load(BodyKind body, std::vector<const UnaryCost*>& costs, std::string& error) {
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

}  // namespace mocap::cli
