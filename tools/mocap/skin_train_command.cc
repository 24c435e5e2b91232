// `mocap skin-train`: fits the skin-colour model to labelled samples and writes the model file.
#include <fstream>
#include <memory>
#include <string>

#include "cli_support.h"
#include "command.h"
#include "mocap/eval/skin_eval.h"

namespace mocap::cli {

namespace {
struct SkinTrainArgs {
  std::string csv, out = "skin.model";
  int hold_out = 0;
  bool json = false;
};

int run_skin_train(const SkinTrainArgs& a) {
  std::string text, error;
  if (!read_file(a.csv, text, error)) return fail(error);
  auto samples = tracking::parse_skin_samples(text);
  if (!samples) return fail(a.csv + ": " + samples.error());
  std::vector<tracking::SkinSample> train = *samples, held_out;
  if (a.hold_out > 1) tracking::split_samples(*samples, a.hold_out, train, held_out);
  auto model = tracking::SkinModel::train(train);
  if (!model) return fail(model.error());
  const std::string name = a.csv.substr(a.csv.find_last_of('/') + 1);
  model->set_note("trained by mocap skin-train on " + name +
                  (a.hold_out > 1 ? ", every " + std::to_string(a.hold_out) +
                                        "th row (index % k == k-1) held out"
                                  : ", all rows"));
  std::ofstream out(a.out, std::ios::binary);
  out << model->save();
  if (!out) return fail("cannot write " + a.out);
  nlohmann::json j;
  j["model"] = a.out;
  j["threshold"] = model->threshold();
  j["train"] = eval::score_skin(*model, train);
  if (!held_out.empty()) j["held_out"] = eval::score_skin(*model, held_out);
  print(j, a.json);
  return 0;
}
}  // namespace

Command add_skin_train_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("skin-train",
                                 "Fit the skin-colour model to labelled colour "
                                 "samples and write the model file");
  auto a = std::make_shared<SkinTrainArgs>();
  cmd->add_option("--csv", a->csv,
                  "samples: CSV r,g,b,label (1 skin, 0 not) with a header, or "
                  "the UCI Skin_NonSkin.txt format (B G R label, 1 skin, 2 not)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", a->out, "model file to write");
  cmd->add_option("--hold-out", a->hold_out,
                  "hold out every k-th row (index % k == k-1) and score on it")
      ->check(CLI::Range(0, 1000));
  cmd->add_flag("--json", a->json, "print JSON");
  return {cmd, [a] { return run_skin_train(*a); }};
}

}  // namespace mocap::cli
