// The box's joints source as its config asks for it (`tracker`): the pose network or the skin
// tracker, from the data files loaded at start-up (box_models.h). One place for the box, the
// simulated box and `mocap process`.
#pragma once

#include <memory>

#include "mocap/core/result.h"
#include "mocap/firmware/box_models.h"
#include "mocap/firmware/config.h"
#include "mocap/firmware/joints_source.h"

namespace mocap::firmware {

// Hands the network graphs over to the source (models.detector and .landmarks are emptied). A
// skin tracker still needs its background (SkinJointsSource::learn_background), or learns it
// from the first frame.
Result<std::unique_ptr<JointsSource>> make_joints_source(const BoxConfig& config,
                                                         BoxModels& models);

}  // namespace mocap::firmware
