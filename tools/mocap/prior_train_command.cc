// `mocap prior-train`: learn the pose prior (core/pose_prior.h) from BVH clips, in the same camera
// frame and scale as `mocap eval` and the box see (the scene protocol, core/scene.h).
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "cli_support.h"
#include "command.h"
#include "mocap/core/pose_prior.h"
#include "mocap/core/scene.h"
#include "mocap/core/scene_from_bvh.h"
#include "mocap/eval/prior_file.h"

namespace mocap::cli {

namespace {
struct PriorTrainArgs {
  std::vector<std::string> dirs, files;
  std::string out;
  PriorTrainOptions options;
  double fps = 30;
  int skip_first = 1;
};

int run_prior_train(PriorTrainArgs& a) {
  std::vector<std::string> clips;
  if (std::string error; !bvh_files(a.dirs, a.files, clips, error)) return fail(error);
  if (clips.empty()) return fail("no BVH clips given (--bvh-dir DIR or --bvh FILE)");

  PosePriorTrainer trainer(a.options);
  nlohmann::json report;
  std::int64_t frames = 0;
  for (const std::string& path : clips) {
    std::string text, error;
    if (!read_file(path, text, error)) return fail(error);
    SceneOptions so;
    so.body = BodyKind::full;
    so.fps = a.fps;
    so.noise_px = 0;
    BvhSceneOptions bo;
    bo.source = path;
    bo.skip_first = std::max(a.skip_first, 0);  // cgspeed conversions start with an added T-pose
    auto loaded = scene_from_bvh(text, so, bo);
    if (!loaded) return fail(loaded.error());
    // The Bandai-Namco clips are non-commercial (CC BY-NC): nothing derived from them may ship.
    if (loaded->skeleton == "Bandai-Namco")
      return fail(path + ": a Bandai-Namco skeleton; those clips are for evaluation only");
    const Scene* scene = &loaded->scene;
    for (const Joints3& pose : scene->truth) trainer.add(pose, BodyKind::full);
    frames += static_cast<std::int64_t>(scene->truth.size());
    report["clips"].push_back({{"clip", std::filesystem::path(path).filename().string()},
                               {"skeleton", std::string(loaded->skeleton)},
                               {"frames", scene->truth.size()}});
  }
  auto prior = trainer.build();
  if (!prior) return fail(prior.error());
  if (auto saved = eval::save_pose_prior(*prior, a.out); !saved) return fail(saved.error());
  report["out"] = a.out;
  report["frames"] = frames;
  report["face_bins"] = a.options.face_bins;
  report["kappa"] = a.options.kappa;
  report["floor"] = a.options.floor;
  report["fps"] = a.fps;
  report["mirror"] = a.options.mirror;
  for (int t = 0; t < kPriorTerms; ++t)
    report["samples"][t == kLeanTerm ? std::string("lean") : link_name(t)] = trainer.samples(t);
  print(report, true);
  return 0;
}
}  // namespace

Command add_prior_train_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("prior-train", "Learn the pose prior from BVH motion capture");
  auto a = std::make_shared<PriorTrainArgs>();
  cmd->add_option("--bvh-dir", a->dirs, "folder of BVH clips (every *.bvh in it)")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--bvh", a->files, "a BVH clip")->check(CLI::ExistingFile);
  cmd->add_option("--out", a->out, "the prior file to write")->required();
  cmd->add_option("--face-bins", a->options.face_bins, "cube-map bins per face side")
      ->check(CLI::Range(1, 64));
  cmd->add_option("--kappa", a->options.kappa, "smoothing (von Mises-Fisher concentration)")
      ->check(CLI::Range(0.1, 10000.0));
  cmd->add_option("--floor", a->options.floor, "share of the uniform density mixed in")
      ->check(CLI::Range(1e-6, 1.0));
  cmd->add_option("--fps", a->fps, "rate to resample the clips to")->check(CLI::Range(1.0, 1000.0));
  cmd->add_option("--skip-first", a->skip_first, "frames to drop at the start of each clip")
      ->check(CLI::Range(0, 1000));
  cmd->add_flag(
      "--no-mirror", [a](std::int64_t) { a->options.mirror = false; },
      "do not pool left and right");
  return {cmd, [a] { return run_prior_train(*a); }};
}

}  // namespace mocap::cli
