// Reading and writing the learned pose prior's file (the format itself is core's, pose_prior.h).
#pragma once

#include <string>

#include "mocap/core/pose_prior.h"
#include "mocap/core/result.h"

namespace mocap::eval {

// Errors name the file: missing or unreadable, then whatever PosePrior::parse finds wrong.
Result<PosePrior> load_pose_prior(const std::string& path);
Status save_pose_prior(const PosePrior& prior, const std::string& path);

}  // namespace mocap::eval
