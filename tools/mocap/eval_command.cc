// `mocap eval`: reconstruct a BVH clip from its 2D projection and score it against the clip.
#include <algorithm>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "cli_support.h"
#include "command.h"
#include "mocap/core/scene.h"
#include "mocap/eval/eval_run.h"
#include "prior_options.h"

namespace mocap::cli {

namespace {
struct EvalArgs {
  std::string bvh, map_path, body = "upper", init = "none", cost = "velocity", decoder = "fast",
                             depth = "continuous";
  std::vector<std::string> evidence, adapt_terms;
  eval::EvalOptions eo;
  bool json = false, perspective = false;
  PriorOptions priors;
};

int run_eval_command(EvalArgs& a) {
  std::string text, error;
  if (!read_file(a.bvh, text, error)) return fail(error);
  if (!a.map_path.empty() && !read_map(a.map_path, a.eo.map, error)) return fail(error);
  a.eo.clip_name = a.bvh.substr(a.bvh.find_last_of('/') + 1);
  a.eo.scene.body = *body_from_name(a.body);
  a.eo.init = *eval::init_from_name(a.init);
  a.eo.decoder.cost = *cost_from_name(a.cost);
  a.eo.decoder.decoder = *decoder_from_name(a.decoder);
  a.eo.decoder.noise_px = static_cast<float>(a.eo.scene.noise_px);
  a.eo.decoder.continuous_depth = a.depth == "continuous";
  const auto named = [&](const char* kind) {
    return std::find(a.evidence.begin(), a.evidence.end(), kind) != a.evidence.end();
  };
  a.eo.evidence = named("occlusion") ? eval::EvidenceMode::occlusion : eval::EvidenceMode::none;
  a.eo.scale_evidence = named("scale");
  if (a.perspective)
    a.eo.scene.perspective_distance_px = a.eo.scale_sim.camera_distance_m * 1000.0 / kMmPerPx;
  if (!a.priors.load(a.eo.scene.body, a.eo.unary_costs, error)) return fail(error);
  a.eo.learned_prior = a.priors.prior_cost.get();
  if (!a.adapt_terms.empty()) {
    a.eo.prior_adapt.terms = 0;
    for (const std::string& name : a.adapt_terms) {
      const std::optional<int> l = link_from_name(name);
      if (!l) return fail("--prior-adapt-terms: no link " + name);
      a.eo.prior_adapt.terms = static_cast<std::uint16_t>(a.eo.prior_adapt.terms | 1U << *l);
    }
  }
  auto result = eval::run_eval(text, a.eo);
  if (!result) return fail(a.bvh + ": " + result.error());
  result->update(a.priors.report());
  print(*result, a.json);
  return 0;
}
}  // namespace

Command add_eval_command(CLI::App& app) {
  auto* eval = app.add_subcommand("eval",
                                  "Reconstruct a BVH clip from its 2D projection with the box's "
                                  "decoder (its learned and anatomical pose priors; --paper for "
                                  "the paper's, without them) and measure the result against "
                                  "the clip");
  auto a = std::make_shared<EvalArgs>();
  auto& eo = a->eo;
  eval->add_option("--bvh", a->bvh, "BVH file")->required()->check(CLI::ExistingFile);
  eval->add_option("--map", a->map_path,
                   "JSON object: model joint name -> BVH joint name "
                   "(\"X:end\" = End Site of X)")
      ->check(CLI::ExistingFile);
  eval->add_option("--body", a->body, "upper | full")->check(CLI::IsMember({"upper", "full"}));
  eval->add_option("--noise", eo.scene.noise_px, "2D noise, px (std. dev.)")
      ->check(CLI::Range(0.0, 100.0));
  eval->add_option("--yaw", eo.scene.yaw_deg, "camera yaw about the vertical, degrees");
  eval->add_option("--fps", eo.scene.fps, "frame rate to resample to")
      ->check(CLI::Range(1.0, 1000.0));
  eval->add_option("--lag", eo.decoder.lag, "decoder lag, frames")->check(CLI::Range(0, 100000));
  eval->add_option("--init", a->init,
                   "truth (first pose known) | lengths (link lengths known, no sign: the box's "
                   "calibrated start) | none (nothing known)")
      ->check(CLI::IsMember({"truth", "lengths", "none"}));
  eval->add_option("--length-error", eo.length_error,
                   "with --init lengths: each calibrated length off by a random share of this "
                   "std. dev. (0.03 = 3 %)")
      ->check(CLI::Range(0.0, 0.5));
  eval->add_flag("--second-pass", eo.second_pass,
                 "with --init none: decode again with the first pass's final lengths known (a "
                 "take decoded again at its end; first_pass holds the first's figures)");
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
  eval->add_option("--reacquire", eo.decoder.reacquire_nats,
                   "nats for a link to change sign in any transition, far from the image plane "
                   "too (a re-acquisition); inf: only the gated flips")
      ->check(CLI::Range(0.0, std::numeric_limits<double>::infinity()));
  eval->add_option_function<float>(
          "--resolution", [a](float share) { a->eo.decoder.geometry.set_resolution_share(share); },
          resolution_help())
      ->check(CLI::Range(0.0, 4.0));
  eval->add_option("--plane", eo.decoder.geometry.plane_fraction,
                   "depth offsets below this share of the link length count as in the plane")
      ->check(CLI::Range(0.0, 1.0));
  eval->add_option("--depth", a->depth,
                   "continuous (smoothed signed depth per link) | clamp (the paper's)")
      ->check(CLI::IsMember({"continuous", "clamp"}));
  eval->add_option("--evidence", a->evidence,
                   "none | occlusion | scale, or both as occlusion,scale: cues simulated from the "
                   "true pose (an idealised tracker); scale: each part's size under weak "
                   "perspective")
      ->delimiter(',')
      ->check(CLI::IsMember({"none", "occlusion", "scale"}));
  eval->add_option("--evidence-error", eo.evidence_sim.error_rate,
                   "share of simulated cues whose order is reversed")
      ->check(CLI::Range(0.0, 0.49));
  eval->add_option("--evidence-confidence", eo.evidence_sim.confidence,
                   "confidence the simulated cues report (default: 1 - error, at most 0.99)")
      ->check(CLI::Range(0.5, 1.0));
  eval->add_option("--camera-distance", eo.scale_sim.camera_distance_m,
                   "metres from the camera to the body, for --evidence scale and --perspective")
      ->check(CLI::Range(1.0, 100.0));
  eval->add_flag("--perspective", a->perspective,
                 "see the 2D joints through a pinhole camera at --camera-distance (default: the "
                 "protocol's orthographic camera; the decoder still assumes it)");
  // The body's scale, undone one way at most.
  const struct {
    const char* name;
    eval::BodyScaleMode mode;
    const char* help;
  } scale_flags[] = {
      {"--known-scale", eval::BodyScaleMode::truth,
       "with --perspective: undo the body's scale in every frame from its true depth (an "
       "idealised tracker that knows its distance)"},
      {"--floor-scale", eval::BodyScaleMode::floor,
       "with --perspective, full body: undo the body's scale from the standing ankle's row (a "
       "level camera; the frames wait --scale-window more)"},
      {"--face-scale", eval::BodyScaleMode::face,
       "with --perspective: undo the body's scale from the face's size (simulated with "
       "--face-error; the frames wait --scale-window more)"},
  };
  std::vector<CLI::Option*> scale_options;
  for (const auto& f : scale_flags) {
    const eval::BodyScaleMode mode = f.mode;
    CLI::Option* o = eval->add_flag(
        f.name, [a, mode](std::int64_t) { a->eo.body_scale.mode = mode; }, f.help);
    for (CLI::Option* other : scale_options) o->excludes(other);
    scale_options.push_back(o);
  }
  eval->add_option("--face-error", eo.body_scale.face_error,
                   "relative error of the face's size a frame, for --face-scale")
      ->check(CLI::Range(0.0, 1.0));
  eval->add_option("--scale-window", eo.body_scale.half_window,
                   "frames each side whose scale ratios (ankle rows, face sizes) --floor-scale "
                   "and --face-scale take a quantile of")
      ->check(CLI::Range(0, 300));
  eval->add_option("--scale-quantile", eo.body_scale.quantile,
                   "quantile of those ratios taken (1: the largest, the lowest ankle)")
      ->check(CLI::Range(0.0, 1.0));
  eval->add_option("--size-error", eo.scale_sim.size_error,
                   "relative error of each simulated part size, for --evidence scale")
      ->check(CLI::Range(0.001, 1.0));
  eval->add_option("--size-drift", eo.scale_sim.size_drift,
                   "relative error of the simulated part sizes that drifts (1 s correlation)")
      ->check(CLI::Range(0.0, 1.0));
  eval->add_flag("--scale-elbows", eo.scale_sim.elbows,
                 "--evidence scale gives the elbows' depths too (the forearms' elbow ends)");
  eval->add_option("--scale-weight", eo.decoder.scale_evidence_weight,
                   "weight of the scale cues' cost in the decoder")
      ->check(CLI::Range(0.0, 1e6));
  eval->add_flag(
      "--no-limits", [a](std::int64_t) { a->eo.decoder.joint_limits = false; },
      "no joint-limit constraints");
  eval->add_flag(
      "--no-collisions", [a](std::int64_t) { a->eo.decoder.collisions = false; },
      "no collision constraints");
  a->priors.add_to(*eval, /*box_defaults=*/true);
  eval->add_flag(
      "--no-prior-adapt", [a](std::int64_t) { a->eo.adapt_prior = false; },
      "with --init truth: keep the learned prior as trained (by default it is adapted "
      "to the first pose's head, shoulders and hips)");
  eval->add_option("--prior-adapt-kappa", eo.prior_adapt.kappa,
                   "with --init truth: concentration of the first pose's kernel (120: about 5 deg)")
      ->check(CLI::PositiveNumber);
  eval->add_option("--prior-adapt-share", eo.prior_adapt.share,
                   "with --init truth: weight of the first pose's kernel against the learned "
                   "density")
      ->check(CLI::Range(0.0, 1.0));
  eval->add_option("--prior-adapt-terms", a->adapt_terms,
                   "with --init truth: the prior terms adapted, as link names (neck-head, "
                   "neck-left_shoulder, ...; neck-waist is the trunk's lean), comma-separated")
      ->delimiter(',');
  eval->add_flag(
      "--no-baselines", [a](std::int64_t) { a->eo.baselines = false; }, "skip the baselines");
  eval->add_flag("--sign-timeline", a->eo.sign_timeline,
                 "add sign_timeline to the JSON: per frame, one character per link ('.' near the "
                 "image plane, '+'/'-' right toward/away, 'X'/'x' wrong where the truth is "
                 "toward/away)");
  eval->add_flag("--json", a->json, "print the full result as JSON");
  return {eval, [a] { return run_eval_command(*a); }};
}

}  // namespace mocap::cli
