// `mocap keypoint-fit`: learns the fixed offsets between the pose network's points and the body
// model's joints, and the scale and spread of the network's depths (core keypoint_joints.h), from
// training clips filmed by the simulated camera (`mocap track-eval`'s filming, the whole body,
// no calibration pose). Prints the fit and its initializers for KeypointJointModel's defaults.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "cli_support.h"
#include "command.h"
#include "mocap/eval/skin_eval.h"
#include "mocap/eval/track_eval.h"
#include "network_options.h"

namespace mocap::cli {

namespace {
struct KeypointFitArgs {
  std::vector<std::string> dirs, files;
  int frames = 0, jobs = 1;
  bool limbs = false;
  NetworkOptions network;
};

std::string cpp_initializers(const keypoints::KeypointJointModel& m) {
  std::string s = "{{";
  char item[64];
  for (int j = 0; j < kJointCount; ++j) {
    std::snprintf(item, sizeof item, "%s{%.4ff, %.4ff}", j ? ", " : "",
                  m.offset[static_cast<std::size_t>(j)].a, m.offset[static_cast<std::size_t>(j)].b);
    s += item;
  }
  std::snprintf(item, sizeof item, "}}; depth {%.4ff, %.2ff}", m.depth.scale, m.depth.sigma_px);
  return s + item;
}

int run_keypoint_fit(KeypointFitArgs& a) {
  std::vector<std::string> clips;
  if (std::string error; !bvh_files(a.dirs, a.files, clips, error)) return fail(error);
  if (clips.empty()) return fail("no BVH clips given (--bvh-dir DIR or --bvh FILE)");
  // Raw offsets: the fit starts from none, so the clips' tracks do not depend on the defaults.
  auto loaded = a.network.load(BodyKind::full, 10);
  if (!loaded) return fail(loaded.error());
  eval::NetworkTracking network = std::move(*loaded);
  network.config.joints.offset = {};
  const tracking::SkinModel unused_skin;

  keypoints::KeypointJointFit total;
  nlohmann::json per_clip = nlohmann::json::object();
  std::string first_error;
  std::mutex mutex;
  std::size_t next = 0;
  const auto worker = [&] {
    for (;;) {
      std::size_t i;
      {
        std::lock_guard lock(mutex);
        if (next >= clips.size() || !first_error.empty()) return;
        i = next++;
      }
      std::string text, error;
      keypoints::KeypointJointFit fit;
      eval::TrackEvalOptions o;
      o.clip_name = clips[i].substr(clips[i].find_last_of('/') + 1);
      o.body = BodyKind::full;
      o.max_frames = a.frames;
      o.network = &network;
      o.fit = &fit;
      nlohmann::json result;
      if (read_file(clips[i], text, error)) {
        auto r = eval::run_track_eval(text, unused_skin, o);
        if (!r)
          error = clips[i] + ": " + r.error();
        else
          result = std::move(*r);
      }
      std::lock_guard lock(mutex);
      if (!error.empty()) {
        if (first_error.empty()) first_error = error;
        return;
      }
      total.merge(fit);
      per_clip[o.clip_name] = {{"frames", fit.frames()},
                               {"found_fraction", result["found_fraction"]},
                               {"error_px_mean", result["raw"]["error_px_mean"]}};
      std::fprintf(stderr, "keypoint-fit: %s (%lld frames)\n", o.clip_name.c_str(), fit.frames());
    }
  };
  std::vector<std::thread> threads;
  for (int t = 0; t < std::max(1, a.jobs); ++t) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  if (!first_error.empty()) return fail(first_error);

  const keypoints::KeypointJointModel fitted =
      total.solve(network.config.joints,
                  a.limbs ? (1U << kJointCount) - 1 : keypoints::KeypointJointFit::kDerivedJoints);
  nlohmann::json offsets;
  for (int j = 0; j < kJointCount; ++j)
    offsets[std::string(joint_name(static_cast<Joint>(j)))] = {
        fitted.offset[static_cast<std::size_t>(j)].a, fitted.offset[static_cast<std::size_t>(j)].b};
  const nlohmann::json out = {{"clips", per_clip},
                              {"frames", total.frames()},
                              {"rms_px_without_offsets", total.rms_without_offsets_px()},
                              {"rms_px", total.rms_px(fitted)},
                              {"offsets", offsets},
                              {"depth_from", network.config.world_depth ? "world" : "landmarks"},
                              {"depth_scale", fitted.depth.scale},
                              {"depth_sigma_px", fitted.depth.sigma_px},
                              {"cpp", cpp_initializers(fitted)}};
  std::printf("%s\n", out.dump(2).c_str());
  return 0;
}
}  // namespace

Command add_keypoint_fit_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("keypoint-fit",
                                 "Learn the offsets from the pose network's points to the body "
                                 "model's joints, and its depths' scale, from training clips");
  auto a = std::make_shared<KeypointFitArgs>();
  cmd->add_option("--bvh-dir", a->dirs, "folder of training BVH clips (every .bvh in it)");
  cmd->add_option("--bvh", a->files, "a training BVH clip")->check(CLI::ExistingFile);
  cmd->add_option("--frames", a->frames, "film only the first N frames of each clip (0: all)")
      ->check(CLI::Range(0, 10000000));
  cmd->add_option("-j", a->jobs, "clips filmed at once")->check(CLI::Range(1, 64));
  cmd->add_flag("--limbs", a->limbs,
                "fit the limb joints' offsets too (default: the head, neck and waist, the joints "
                "BlazePose has no point for, as the box uses)");
  a->network.add_to(*cmd, false);
  return {cmd, [a] { return run_keypoint_fit(*a); }};
}

}  // namespace mocap::cli
