// `mocap bench`: decode cost per frame, fast vs exhaustive, allocations per frame.
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "cli_support.h"
#include "command.h"
#include "mocap/core/anatomical_prior.h"
#include "mocap/core/pose_prior.h"
#include "mocap/eval/bench_run.h"
#include "mocap/eval/keypoints_bench.h"
#include "mocap/eval/prior_file.h"
#include "mocap/eval/skin_eval.h"
#include "mocap/eval/tracking_bench.h"
#include "network_options.h"

namespace mocap::cli {

namespace {
struct BenchArgs {
  std::string bvh = default_clip(), cost = "velocity";
  eval::BenchOptions bo;
  bool json = false;
  std::string prior_path;
  bool anatomy = false;
  PosePrior prior;
  std::vector<std::unique_ptr<UnaryCost>> costs;
  NetworkOptions network;
  int keypoint_frames = 90;
  BenchArgs() { network.keypoints.threads = 1; }  // the bench's figures are one thread's
};

int run_bench_command(BenchArgs& a) {
  std::string text, error;
  if (!read_file(a.bvh, text, error)) return fail(error);
  a.bo.cost = *cost_from_name(a.cost);
  if (!a.prior_path.empty()) {
    auto prior = eval::load_pose_prior(a.prior_path);
    if (!prior) return fail(prior.error());
    a.prior = std::move(*prior);
  }
  for (BodyKind body : {BodyKind::upper, BodyKind::full}) {
    auto& list = body == BodyKind::upper ? a.bo.unary_upper : a.bo.unary_full;
    if (!a.prior_path.empty()) {
      a.costs.push_back(std::make_unique<PosePriorCost>(a.prior, body, 32.0f));  // eval's default
      list.push_back(a.costs.back().get());
    }
    if (a.anatomy) {
      AnatomyOptions options;
      options.body = body;
      a.costs.push_back(std::make_unique<AnatomicalPrior>(options));
      list.push_back(a.costs.back().get());
    }
  }
  auto result = eval::run_bench(text, a.bo);
  if (!result) return fail(a.bvh + ": " + result.error());
  auto skin = eval::load_skin_model(eval::default_skin_model_path());
  if (!skin) return fail(skin.error());
  auto tracking = eval::run_tracking_bench(text, *skin, {90, a.bo.repeats, a.bo.lag});
  if (!tracking) return fail(a.bvh + ": tracking: " + tracking.error());
  result->update(*tracking);
  auto net = a.network.load(BodyKind::full, a.bo.lag);
  if (!net) return fail(net.error());
  eval::KeypointsBenchOptions ko;
  ko.frames = a.keypoint_frames;
  ko.repeats = a.bo.repeats;
  ko.lag = a.bo.lag;
  ko.unary_full = a.bo.unary_full;
  auto keypoints = eval::run_keypoints_bench(text, *net, ko);
  if (!keypoints) return fail(a.bvh + ": keypoints: " + keypoints.error());
  result->update(*keypoints);
  print(*result, a.json);
  return 0;
}
}  // namespace

Command add_bench_command(CLI::App& app) {
  auto* bench = app.add_subcommand("bench",
                                   "Performance report: the pose network's and the "
                                   "decoder's cost per frame (one thread unless "
                                   "--threads), fast vs exhaustive, allocations per frame");
  auto a = std::make_shared<BenchArgs>();
  bench
      ->add_option("--bvh", a->bvh,
                   "BVH clip to decode (default: the bundled CMU 05_02 dance clip)")
      ->check(CLI::ExistingFile);
  bench->add_option("--cost", a->cost, "depth_change | velocity | angular | hmm")
      ->check(CLI::IsMember({"depth_change", "velocity", "angular", "hmm"}));
  bench->add_option("--lag", a->bo.lag, "decoder lag, frames")->check(CLI::Range(0, 100000));
  bench->add_option("--repeats", a->bo.repeats, "best of N runs")->check(CLI::Range(1, 1000));
  bench
      ->add_option("--exhaustive-frames", a->bo.exhaustive_frames,
                   "frames on which the exhaustive decoder is timed")
      ->check(CLI::Range(1, 1000000));
  bench
      ->add_option("--prior", a->prior_path,
                   "learned pose prior file (e.g. data/prior/cmu_pose_prior.bin)")
      ->check(CLI::ExistingFile);
  bench->add_flag("--anatomy", a->anatomy, "add the anatomical priors");
  bench->add_flag(
      "--no-evidence", [a](std::int64_t) { a->bo.evidence = false; },
      "push no simulated occlusion cues");
  bench->add_flag("--scale-evidence", a->bo.scale_evidence,
                  "also push simulated scale cues (head, hands, feet against the belt; 3 m, 5%)");
  bench->add_flag(
      "--clamp", [a](std::int64_t) { a->bo.continuous_depth = false; },
      "the paper's clamped depth instead of the depth smoother");
  bench
      ->add_option("--reacquire", a->bo.reacquire_nats,
                   "nats for a link to change sign in any transition (inf: off)")
      ->check(CLI::Range(0.0, std::numeric_limits<double>::infinity()));
  bench
      ->add_option("--max-flips", a->bo.max_flips_per_transition,
                   "links that may change sign in one transition (0-8)")
      ->check(CLI::Range(0, 8));
  bench
      ->add_option_function<float>(
          "--resolution", [a](float share) { a->bo.resolution_share = share; }, resolution_help())
      ->check(CLI::Range(0.0, 4.0));
  a->network.add_to(*bench, false);
  bench
      ->add_option("--keypoint-frames", a->keypoint_frames,
                   "simulated-camera frames the pose network is timed on")
      ->check(CLI::Range(2, 100000));
  bench->add_flag("--json", a->json, "print JSON");
  return {bench, [a] { return run_bench_command(*a); }};
}

}  // namespace mocap::cli
