// With a known first pose (`--init truth`), the decoders' learned prior swapped for a copy adapted
// to that pose (adapt_prior_to_pose, pose_prior.h): where this dancer's head, shoulders and hips
// sit in the trunk's frame. The box never knows its first pose, so only the evaluations do this.
#pragma once

#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "mocap/core/flip_decoder.h"
#include "mocap/core/pose_prior.h"
#include "mocap/core/result.h"

namespace mocap::eval {

struct AdaptedPrior {
  std::vector<const UnaryCost*> costs;  // the costs given, the learned prior's entry replaced
  std::unique_ptr<PosePrior> prior;     // null when nothing was adapted
  std::unique_ptr<PosePriorCost> cost;
};

// `learned` must be one of `costs`; null adapts nothing (and owns nothing). Errors: those of
// adapt_prior_to_pose.
Result<AdaptedPrior> adapt_learned_prior(std::vector<const UnaryCost*> costs,
                                         const PosePriorCost* learned, const Joints3& first_pose,
                                         const PriorAdaptOptions& options);

// What adapt_learned_prior adapts for this body, for a report: terms (link names, as
// --prior-adapt-terms takes them), kappa, share.
nlohmann::json prior_adapt_report(const PriorAdaptOptions& options, BodyKind body);

}  // namespace mocap::eval
