// `mocap eval`'s simulated image evidence (evidence_sim.h): an idealised tracker's occlusion cues
// and scale cues for every frame of the scene, from its truth, and what they were.
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "mocap/core/image_evidence.h"
#include "mocap/core/scene.h"
#include "mocap/eval/eval_run.h"

namespace mocap::eval {

struct SimulatedEvidence {
  std::vector<ImageEvidence> frames;  // one per observed frame; empty: none asked for
  nlohmann::json report;              // null: none
};

// `scale_evidence_weight`: the decoder's weight of the scale cues, reported.
SimulatedEvidence simulate_evidence(const Scene& scene, const EvalOptions& options,
                                    float scale_evidence_weight);

}  // namespace mocap::eval
