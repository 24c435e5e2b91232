// `mocap bench`: decode cost per frame, fast vs exhaustive, allocations per frame.
#include <memory>
#include <string>

#include "cli_support.h"
#include "command.h"
#include "mocap/eval/bench_run.h"
#include "mocap/eval/skin_eval.h"
#include "mocap/eval/tracking_bench.h"

namespace mocap::cli {

namespace {
struct BenchArgs {
  std::string bvh = default_clip(), cost = "velocity";
  eval::BenchOptions bo;
  bool json = false;
};

int run_bench_command(BenchArgs& a) {
  std::string text, error;
  if (!read_file(a.bvh, text, error)) return fail(error);
  a.bo.cost = *cost_from_name(a.cost);
  auto result = eval::run_bench(text, a.bo);
  if (!result) return fail(a.bvh + ": " + result.error());
  auto skin = eval::load_skin_model(eval::default_skin_model_path());
  if (!skin) return fail(skin.error());
  auto tracking = eval::run_tracking_bench(text, *skin, {90, a.bo.repeats, a.bo.lag});
  if (!tracking) return fail(a.bvh + ": tracking: " + tracking.error());
  result->update(*tracking);
  print(*result, a.json);
  return 0;
}
}  // namespace

Command add_bench_command(CLI::App& app) {
  auto* bench = app.add_subcommand("bench", "Performance report: decode cost per frame, fast "
                                            "vs exhaustive, allocations per frame");
  auto a = std::make_shared<BenchArgs>();
  bench->add_option("--bvh", a->bvh,
                    "BVH clip to decode (default: the bundled CMU 05_02 dance clip)")
      ->check(CLI::ExistingFile);
  bench->add_option("--cost", a->cost, "depth_change | velocity | angular | hmm")
      ->check(CLI::IsMember({"depth_change", "velocity", "angular", "hmm"}));
  bench->add_option("--lag", a->bo.lag, "decoder lag, frames")->check(CLI::Range(0, 100000));
  bench->add_option("--repeats", a->bo.repeats, "best of N runs")->check(CLI::Range(1, 1000));
  bench->add_option("--exhaustive-frames", a->bo.exhaustive_frames,
                    "frames on which the exhaustive decoder is timed")
      ->check(CLI::Range(1, 1000000));
  bench->add_flag("--json", a->json, "print JSON");
  return {bench, [a] { return run_bench_command(*a); }};
}

}  // namespace mocap::cli
