// `mocap prior-score`: how much a prior knows about depth signs on its own, without a decoder:
// on each clip's true, noise-free 3D poses (the scene protocol), per frame,
//  - one_link (one_link_by_link: per link): share of link-frames where the true pose costs less
//    than the true pose with only that link's sign flipped (the prior's answer when every other
//    sign is known);
//  - argmax: share of link-frames whose sign is right in the cheapest of all 2^links sign
//    combinations (the prior alone, every sign unknown; ties go to the lowest mask).
// Counted over link-frames at least kFlipMinDepthShare of their length out of the image plane, as
// in mocap eval.
#include <array>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "cli_support.h"
#include "command.h"
#include "mocap/core/anatomical_prior.h"
#include "mocap/core/pose_prior.h"
#include "mocap/core/scene.h"
#include "mocap/core/scene_from_bvh.h"
#include "mocap/eval/metrics.h"
#include "mocap/eval/prior_file.h"

namespace mocap::cli {

namespace {
struct PriorScoreArgs {
  std::vector<std::string> clips;
  std::string prior_path, body = "upper";
  bool anatomy = false;
  double yaw = 0;
};

int run_prior_score(PriorScoreArgs& a) {
  const BodyKind body = *body_from_name(a.body);
  PosePrior prior;
  std::unique_ptr<PosePriorCost> learned;
  if (!a.prior_path.empty()) {
    auto p = eval::load_pose_prior(a.prior_path);
    if (!p) return fail(p.error());
    prior = std::move(*p);
    learned = std::make_unique<PosePriorCost>(prior, body);
  }
  AnatomyOptions ao;
  ao.body = body;
  const AnatomicalPrior anatomy(ao);
  if (!learned && !a.anatomy) return fail("nothing to score: give --prior FILE and/or --anatomy");
  const int links = link_count(body);
  nlohmann::json report;
  double sum_one = 0, sum_arg = 0;
  for (const std::string& path : a.clips) {
    std::string text, error;
    if (!read_file(path, text, error)) return fail(error);
    SceneOptions so;
    so.body = body;
    so.noise_px = 0;
    so.yaw_deg = a.yaw;
    BvhSceneOptions bo;
    bo.source = path;
    auto loaded = scene_from_bvh(text, so, bo);
    if (!loaded) return fail(loaded.error());
    const Scene* scene = &loaded->scene;
    std::int64_t arg_right = 0;
    std::array<std::int64_t, kMaxLinks> link_one{}, link_counted{};
    for (const Joints3& t : scene->truth) {
      FrameGeometry g;
      g.height_px = static_cast<float>(kSubjectHeightPx);
      g.neck_px = {t[index(Joint::neck)].x(), -t[index(Joint::neck)].y()};
      std::uint16_t out_of_plane = 0;
      for (int l = 0; l < links; ++l) {
        const Eigen::Vector3f d = t[index(kLinks[l].child)] - t[index(kLinks[l].parent)];
        g.d2[l] = d.head<2>();
        g.dz[l] = g.dz_seen[l] = std::abs(d.z());
        if (g.dz[l] >= eval::kFlipMinDepthShare * d.norm())
          out_of_plane = static_cast<std::uint16_t>(out_of_plane | 1U << l);
      }
      const auto cost = [&](FlipMask m) {
        const Joints3 pose = pose_from_mask(g, m, body);
        return (learned ? learned->cost(pose, g) : 0.0f) +
               (a.anatomy ? anatomy.cost(pose, g) : 0.0f);
      };
      const FlipMask truth = mask_from_pose(t, body);
      const float true_cost = cost(truth);
      FlipMask best = 0;
      float best_cost = cost(0);
      for (unsigned m = 1; m < 1U << links; ++m) {
        const float c = cost(static_cast<FlipMask>(m));
        if (c < best_cost) best_cost = c, best = static_cast<FlipMask>(m);
      }
      for (int l = 0; l < links; ++l) {
        if (!(out_of_plane >> l & 1U)) continue;
        ++link_counted[l];
        if (true_cost < cost(static_cast<FlipMask>(truth ^ 1U << l))) ++link_one[l];
        if (!((best ^ truth) >> l & 1U)) ++arg_right;
      }
    }
    const std::int64_t counted =
        std::accumulate(link_counted.begin(), link_counted.end(), std::int64_t{0});
    const std::int64_t one_right =
        std::accumulate(link_one.begin(), link_one.end(), std::int64_t{0});
    const double n = static_cast<double>(std::max<std::int64_t>(counted, 1));
    const double one = static_cast<double>(one_right) / n, arg = static_cast<double>(arg_right) / n;
    sum_one += one;
    sum_arg += arg;
    nlohmann::json by_link = nlohmann::json::object();
    for (int l = 0; l < links; ++l) {
      if (link_counted[l] == 0) continue;
      by_link[link_name(l)] =
          static_cast<double>(link_one[l]) / static_cast<double>(link_counted[l]);
    }
    report["clips"].push_back({{"clip", path.substr(path.find_last_of('/') + 1)},
                               {"one_link", one},
                               {"one_link_by_link", by_link},
                               {"argmax", arg},
                               {"link_frames", counted}});
  }
  const auto clips = static_cast<double>(a.clips.size());
  report["mean_one_link"] = sum_one / clips;
  report["mean_argmax"] = sum_arg / clips;
  report["body"] = a.body;
  report["yaw_deg"] = a.yaw;
  print(report, true);
  return 0;
}
}  // namespace

Command add_prior_score_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "prior-score", "How well a prior alone tells depth signs on clips' true poses (no decoder)");
  auto a = std::make_shared<PriorScoreArgs>();
  cmd->add_option("--bvh", a->clips, "BVH clips")->required()->check(CLI::ExistingFile);
  cmd->add_option("--prior", a->prior_path, "learned pose prior file")->check(CLI::ExistingFile);
  cmd->add_flag("--anatomy", a->anatomy, "add the anatomical priors");
  cmd->add_option("--body", a->body, "upper | full")->check(CLI::IsMember({"upper", "full"}));
  cmd->add_option("--yaw", a->yaw, "camera yaw about the vertical, degrees");
  return {cmd, [a] { return run_prior_score(*a); }};
}

}  // namespace mocap::cli
