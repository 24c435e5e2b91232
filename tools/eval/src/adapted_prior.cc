// The learned prior adapted to a known first pose (see adapted_prior.h).
#include "mocap/eval/adapted_prior.h"

#include <algorithm>
#include <cmath>

namespace mocap::eval {

Result<AdaptedPrior> adapt_learned_prior(std::vector<const UnaryCost*> costs,
                                         const PosePriorCost* learned, const Joints3& first_pose,
                                         const PriorAdaptOptions& options) {
  AdaptedPrior out;
  out.costs = std::move(costs);
  if (!learned) return out;
  auto adapted = adapt_prior_to_pose(learned->prior(), first_pose, learned->body(), options);
  if (!adapted) return Error{adapted.error()};
  out.prior = std::make_unique<PosePrior>(std::move(*adapted));
  out.cost = std::make_unique<PosePriorCost>(*out.prior, learned->body(), learned->weight());
  std::replace(out.costs.begin(), out.costs.end(), static_cast<const UnaryCost*>(learned),
               static_cast<const UnaryCost*>(out.cost.get()));
  return out;
}

nlohmann::json prior_adapt_report(const PriorAdaptOptions& options, BodyKind body) {
  nlohmann::json terms = nlohmann::json::array();
  for (int t = 0; t < link_count(body); ++t)
    if (options.terms >> t & 1U) terms.push_back(link_name(t));  // neck-waist: the lean
  const auto rounded = [](float x) { return std::round(static_cast<double>(x) * 1e4) / 1e4; };
  return {{"terms", terms}, {"kappa", rounded(options.kappa)}, {"share", rounded(options.share)}};
}

}  // namespace mocap::eval
