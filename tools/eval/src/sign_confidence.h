// How well the online decoder's per-link sign confidence is calibrated (`mocap eval`'s
// "calibration"): predicted confidence against the observed share of right signs, in bins; and
// the share of right decided signs per cost-margin bin (the knots of kConfidenceMarginKnots), from
// which scripts/fit_confidence fits the decoder's confidence table.
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "mocap/core/flip_decoder.h"
#include "mocap/core/scene.h"

namespace mocap::eval {

nlohmann::json sign_confidence_json(const Scene& scene, const std::vector<PoseEstimate>& online,
                                    BodyKind body);

}  // namespace mocap::eval
