// The true 2D joints per frame that `mocap render --truth` writes beside a rendered video, and
// how far a take's joints2d.csv is from them (`mocap process --truth`).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mocap/core/body_model.h"
#include "mocap/core/result.h"

namespace mocap::cli {

struct TruthFrames {
  BodyKind body = BodyKind::upper;
  std::vector<Joints2> joints;  // by video frame
};

// Columns: frame,sequence,time_s,repeated, then <joint>_u,<joint>_v,<joint>_visible.
Result<TruthFrames> load_truth_csv(const std::string& path);

// Row N of the take's joints2d.csv against truth frame N, over the body's joints:
// {"frames", "error_px_mean", "error_px_p95", "error_px_max_frame_mean"}.
Result<nlohmann::json> compare_joints2d(const std::string& joints2d_csv, const TruthFrames& truth,
                                        BodyKind body);

}  // namespace mocap::cli
