// `mocap track-eval`: film a BVH clip, track it, reconstruct it, and score every stage.
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "cli_support.h"
#include "command.h"
#include "mocap/eval/skin_eval.h"
#include "mocap/eval/track_eval.h"
#include "network_options.h"
#include "prior_options.h"

namespace mocap::cli {

namespace {
struct TrackEvalArgs {
  std::string bvh, map_path, body = "upper", init = "none",
                             skin_model = eval::default_skin_model_path();
  std::string input = "bgr", camera = "sim";
  eval::TrackEvalOptions o;
  bool json = false;
  PriorOptions priors;
  NetworkOptions network;
};

int run_track_eval_command(TrackEvalArgs& a) {
  std::string text, error;
  if (!read_file(a.bvh, text, error)) return fail(error);
  if (!a.map_path.empty() && !read_map(a.map_path, a.o.map, error)) return fail(error);
  auto skin = eval::load_skin_model(a.skin_model);
  if (!skin) return fail(skin.error());
  a.o.clip_name = a.bvh.substr(a.bvh.find_last_of('/') + 1);
  a.o.body = *body_from_name(a.body);
  a.o.init = *eval::init_from_name(a.init);
  a.o.i420 = a.input == "i420";
  a.o.drawn = a.camera == "drawn";
  if (!a.priors.load(a.o.body, a.o.unary_costs, error)) return fail(error);
  std::optional<eval::NetworkTracking> network;
  if (!a.network.skin()) {
    auto n = a.network.load(a.o.body, a.o.lag);
    if (!n) return fail(n.error());
    network.emplace(std::move(*n));
    a.o.network = &*network;
  }
  auto result = eval::run_track_eval(text, *skin, a.o);
  if (!result) return fail(a.bvh + ": " + result.error());
  print(*result, a.json);
  return 0;
}
}  // namespace

Command add_track_eval_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("track-eval",
                                 "Film a BVH clip, track the dancer (the pose network, "
                                 "or --tracker skin), reconstruct, and score: 2D "
                                 "joint error, frames found, depth cues, mpjpe_mm, "
                                 "flip_accuracy");
  auto a = std::make_shared<TrackEvalArgs>();
  cmd->add_option("--bvh", a->bvh, "BVH file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--map", a->map_path, "JSON object: model joint name -> BVH joint name")
      ->check(CLI::ExistingFile);
  cmd->add_option("--body", a->body, "upper | full")->check(CLI::IsMember({"upper", "full"}));
  cmd->add_option("--init", a->init,
                  "truth (first pose known: calibrates the tracker and the decoder) | lengths "
                  "(the box's take: the calibration pose filmed first, the box's calibration "
                  "gives the decoder the lengths; the clip's frames scored) | none")
      ->check(CLI::IsMember({"truth", "lengths", "none"}));
  cmd->add_option("--lag", a->o.lag, "smoother and decoder lag, frames")
      ->check(CLI::Range(0, 1000));
  cmd->add_option("--frames", a->o.max_frames, "track only the first N frames (0: all)")
      ->check(CLI::Range(0, 10000000));
  cmd->add_option("--input", a->input, "pixel format fed to the tracker: bgr | i420")
      ->check(CLI::IsMember({"bgr", "i420"}));
  cmd->add_option("--camera", a->camera, "sim (the simulated camera) | drawn (plain 2D stand-in)")
      ->check(CLI::IsMember({"sim", "drawn"}));
  cmd->add_option("--skin", a->o.skin_tone, "dancer's skin: light | medium | dark | palette index");
  cmd->add_option("--costume", a->o.costume,
                  "dress colour: magenta, maroon, red, green, blue, ...");
  cmd->add_option("--light", a->o.light_level, "lighting level (1 = normal)")
      ->check(CLI::Range(0.05, 4.0));
  cmd->add_option("--pinhole", a->o.pinhole_distance_m,
                  "film through a pinhole camera this many metres from the nearest the dancer "
                  "comes (default 0: the protocol's orthographic camera)")
      ->check(CLI::Range(0.0, 100.0));
  cmd->add_flag("--follow-scale", a->o.follow_scale,
                "with --init lengths: follow the body's scale from the tracked feet (full body) "
                "or face (upper body), as the box does");
  cmd->add_flag("--second-pass", a->o.second_pass,
                "with --init none: decode again with the first pass's final lengths known from "
                "frame 0 (as `mocap redecode`); reported under second_pass");
  cmd->add_option("--skin-model", a->skin_model,
                  "with --tracker skin: its colour model file (default: the shipped one)");
  cmd->add_option("--snapshot", a->o.snapshot_path, "write a PNG of one tracked frame");
  cmd->add_option("--frame", a->o.snapshot_frame, "the frame for --snapshot")
      ->check(CLI::Range(0, 10000000));
  cmd->add_option("--trace", a->o.trace_path,
                  "write a CSV per frame: part states, raw joint errors");
  a->priors.add_to(*cmd);
  a->network.add_to(*cmd, true);
  cmd->add_flag("--json", a->json, "print JSON");
  return {cmd, [a] { return run_track_eval_command(*a); }};
}

}  // namespace mocap::cli
