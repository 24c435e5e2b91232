// Reports on a clip's true motion against what the decoder assumed and saw: its link lengths,
// the sign changes its gating ruled out, how fast the links really turn, and which constraints
// the real poses break. Each adds keys to a `mocap eval` result.
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "mocap/core/flip_decoder.h"
#include "mocap/core/scene.h"

namespace mocap::eval {

// "link_lengths_px": the decoder's lengths at the end against the clip's first frame.
void report_lengths(const Scene& scene, const LinkLengths& lengths, BodyKind body,
                    nlohmann::json& out);
// "true_sign_changes", "true_sign_changes_gated_share": true sign changes between consecutive
// frames (links out of the plane on both sides, in truth and as seen) the decoder did not allow.
void report_gating(const Scene& scene, const std::vector<PoseEstimate>& online, BodyKind body,
                   nlohmann::json& out);
// "truth_link_speed_rad_s": p50, p99 and max of the links' angular speed: what the decoder's
// max_angular_speed must cover.
void report_link_speeds(const Scene& scene, BodyKind body, nlohmann::json& out);
// "truth_violations", "seen_truth_violations": per constraint, the share of frames the true pose
// breaks as it is, and as the decoder sees it with the true signs (after 2D noise and the
// length estimate). A constraint that rejects true poses misleads every decoder.
void report_violations(const Scene& scene, const std::vector<PoseEstimate>& online, BodyKind body,
                       nlohmann::json& out);

}  // namespace mocap::eval
