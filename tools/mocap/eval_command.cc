// `mocap eval`: reconstruct a BVH clip from its 2D projection and score it against the clip.
#include <memory>
#include <string>

#include "cli_support.h"
#include "command.h"
#include "mocap/core/anatomical_prior.h"
#include "mocap/core/pose_prior.h"
#include "mocap/eval/eval_run.h"
#include "mocap/eval/prior_file.h"

namespace mocap::cli {

namespace {
struct EvalArgs {
  std::string bvh, map_path, body = "upper", init = "none", cost = "velocity", decoder = "fast";
  eval::EvalOptions eo;
  bool json = false;
  std::string prior_path;
  // Chosen on training clips only (docs/PRIOR.md: cmu_more split by subject, cross-fitted):
  // flip accuracy rises from weight 1 to 8 and is flat beyond.
  float prior_weight = 8.0f;
  PosePrior prior;
  std::unique_ptr<PosePriorCost> prior_cost;
  bool anatomy = false;
  float anatomy_weight = 1.0f;
  std::unique_ptr<AnatomicalPrior> anatomy_cost;
};

int run_eval_command(EvalArgs& a) {
  std::string text, error;
  if (!read_file(a.bvh, text, error)) return fail(error);
  if (!a.map_path.empty() && !read_map(a.map_path, a.eo.map, error)) return fail(error);
  a.eo.clip_name = a.bvh.substr(a.bvh.find_last_of('/') + 1);
  a.eo.scene.body = *body_from_name(a.body);
  a.eo.init = a.init == "truth" ? eval::InitMode::truth : eval::InitMode::none;
  a.eo.decoder.cost = *cost_from_name(a.cost);
  a.eo.decoder.decoder = *decoder_from_name(a.decoder);
  a.eo.decoder.noise_px = static_cast<float>(a.eo.scene.noise_px);
  if (!a.prior_path.empty()) {
    auto prior = eval::load_pose_prior(a.prior_path);
    if (!prior) return fail(prior.error());
    a.prior = std::move(*prior);
    a.prior_cost = std::make_unique<PosePriorCost>(a.prior, a.eo.scene.body, a.prior_weight);
    a.eo.unary_costs.push_back(a.prior_cost.get());
  }
  if (a.anatomy) {
    AnatomyOptions options;
    options.body = a.eo.scene.body;
    options.weight = a.anatomy_weight;
    a.anatomy_cost = std::make_unique<AnatomicalPrior>(options);
    a.eo.unary_costs.push_back(a.anatomy_cost.get());
  }
  auto result = eval::run_eval(text, a.eo);
  if (!result) return fail(a.bvh + ": " + result.error());
  print(*result, a.json);
  return 0;
}
}  // namespace

Command add_eval_command(CLI::App& app) {
  auto* eval = app.add_subcommand("eval", "Reconstruct a BVH clip from its 2D projection and "
                                          "measure the result against the clip");
  auto a = std::make_shared<EvalArgs>();
  auto& eo = a->eo;
  eval->add_option("--bvh", a->bvh, "BVH file")->required()->check(CLI::ExistingFile);
  eval->add_option("--map", a->map_path, "JSON object: model joint name -> BVH joint name "
                                         "(\"X:end\" = End Site of X)")
      ->check(CLI::ExistingFile);
  eval->add_option("--body", a->body, "upper | full")->check(CLI::IsMember({"upper", "full"}));
  eval->add_option("--noise", eo.scene.noise_px, "2D noise, px (std. dev.)")
      ->check(CLI::Range(0.0, 100.0));
  eval->add_option("--yaw", eo.scene.yaw_deg, "camera yaw about the vertical, degrees");
  eval->add_option("--fps", eo.scene.fps, "frame rate to resample to")
      ->check(CLI::Range(1.0, 1000.0));
  eval->add_option("--lag", eo.decoder.lag, "decoder lag, frames")->check(CLI::Range(0, 100000));
  eval->add_option("--init", a->init, "truth (first pose known) | none")
      ->check(CLI::IsMember({"truth", "none"}));
  eval->add_option("--cost", a->cost, "depth_change | velocity | angular | hmm")
      ->check(CLI::IsMember({"depth_change", "velocity", "angular", "hmm"}));
  eval->add_option("--decoder", a->decoder, "fast | exhaustive")
      ->check(CLI::IsMember({"fast", "exhaustive"}));
  eval->add_option("--seed", eo.scene.seed, "noise seed");
  eval->add_option("--max-flips", eo.decoder.max_flips_per_transition,
                   "links that may change sign in one transition (0-8)")
      ->check(CLI::Range(0, 8));
  eval->add_option("--angular-speed", eo.decoder.max_angular_speed,
                   "fastest a link turns (rad/s): bounds which signs may change between frames")
      ->check(CLI::Range(0.1, 1000.0));
  eval->add_option("--plane", eo.decoder.geometry.plane_fraction,
                   "depth offsets below this share of the link length count as in the plane")
      ->check(CLI::Range(0.0, 1.0));
  eval->add_option("--prior", a->prior_path,
                   "learned pose prior file (e.g. data/prior/cmu_pose_prior.bin); default none")
      ->check(CLI::ExistingFile);
  eval->add_option("--prior-weight", a->prior_weight, "weight of the learned prior's nats")
      ->check(CLI::Range(0.0, 100.0));
  eval->add_flag("--anatomy", a->anatomy,
                 "add the anatomical priors (soft costs past the normal ranges of motion)");
  eval->add_option("--anatomy-weight", a->anatomy_weight, "weight of the anatomical priors")
      ->check(CLI::Range(0.0, 100.0));
  eval->add_flag("--no-baselines", [a](std::int64_t) { a->eo.baselines = false; },
                 "skip the baselines");
  eval->add_flag("--json", a->json, "print the full result as JSON");
  return {eval, [a] { return run_eval_command(*a); }};
}

}  // namespace mocap::cli
