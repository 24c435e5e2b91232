// One `mocap eval` run: a BVH clip through the scene protocol, the decoder online with its lag,
// the baselines in the same run, and the metrics as JSON.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "mocap/core/flip_decoder.h"
#include "mocap/core/result.h"
#include "mocap/core/scene.h"

namespace mocap::eval {

enum class InitMode { truth, none };

struct EvalOptions {
  std::string clip_name;  // reported only
  std::vector<std::pair<std::string, std::string>> map;  // model joint -> BVH joint overrides
  SceneOptions scene{};
  DecoderConfig decoder{};
  InitMode init = InitMode::none;
  bool baselines = true;
  // Pose costs (priors) added to every candidate of the decoder and of the batch baseline; not
  // owned, they must outlive run_eval.
  std::vector<const UnaryCost*> unary_costs;
};

// Runs the evaluation on the text of a BVH file. Errors: bad BVH, unmappable skeleton, bad
// scene. Allocates (it is a host tool); the decoder inside allocates only at start-up.
Result<nlohmann::json> run_eval(std::string_view bvh_text, const EvalOptions& options);

}  // namespace mocap::eval
