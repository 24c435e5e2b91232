// `mocap skin-eval`: scores a skin-colour model on labelled samples.
#include <memory>
#include <string>

#include "cli_support.h"
#include "command.h"
#include "mocap/eval/skin_eval.h"

namespace mocap::cli {

namespace {
struct SkinEvalArgs {
  std::string csv, model = eval::default_skin_model_path();
  int held_out_of = 0;
};

int run_skin_eval(const SkinEvalArgs& a) {
  std::string text, error;
  if (!read_file(a.csv, text, error)) return fail(error);
  auto samples = tracking::parse_skin_samples(text);
  if (!samples) return fail(a.csv + ": " + samples.error());
  auto model = eval::load_skin_model(a.model);
  if (!model) return fail(model.error());
  std::vector<tracking::SkinSample> rows = *samples, train;
  if (a.held_out_of > 1) tracking::split_samples(*samples, a.held_out_of, train, rows);
  nlohmann::json j = eval::score_skin(*model, rows);
  j["model"] = a.model;
  print(j, true);
  return 0;
}
}  // namespace

Command add_skin_eval_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("skin-eval",
                                 "Score a skin-colour model on labelled samples: "
                                 "JSON precision, recall, f1, samples");
  auto a = std::make_shared<SkinEvalArgs>();
  cmd->add_option("--csv", a->csv,
                  "samples: CSV r,g,b,label (1 skin, 0 not) with a header, or "
                  "the UCI Skin_NonSkin.txt format")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--model", a->model, "model file (default: the shipped data/skin/default.skin)");
  cmd->add_option("--held-out-of", a->held_out_of,
                  "score only every k-th row (index % k == k-1): the rows skin-train --hold-out k "
                  "kept aside")
      ->check(CLI::Range(0, 1000));
  return {cmd, [a] { return run_skin_eval(*a); }};
}

}  // namespace mocap::cli
