// `mocap eval`'s simulated image evidence (see eval_evidence.h).
#include "eval_evidence.h"

#include <algorithm>

#include "mocap/eval/evidence_sim.h"

namespace mocap::eval {

SimulatedEvidence simulate_evidence(const Scene& scene, const EvalOptions& options,
                                    float scale_evidence_weight) {
  SimulatedEvidence out;
  std::vector<ImageEvidence>& evidence = out.frames;
  nlohmann::json& evidence_report = out.report;
  const BodyKind body = options.scene.body;
  const bool occlusion = options.evidence == EvidenceMode::occlusion;
  if (occlusion || options.scale_evidence) {
    OcclusionSimulator sim(body, options.evidence_sim);
    // The size errors change with the noise seed, so --seed shows their spread too.
    ScaleSimOptions scale_options = options.scale_sim;
    scale_options.seed += 1000003 * options.scene.seed;
    if (scene.camera_distance_px > 0)  // the pinhole camera's own distance
      scale_options.camera_distance_m = scene.camera_distance_px * scene.mm_per_px / 1000;
    ScaleSimulator scale(body, scale_options, scene.mm_per_px, scene.fps);
    evidence.resize(scene.observed.size());
    for (std::size_t i = 0; i < scene.observed.size(); ++i) {
      if (occlusion) evidence[i] = sim.frame(scene.truth[i], scene.observed[i]);
      if (options.scale_evidence) scale.add_frame(scene.truth[i], evidence[i]);
    }
    const double frames = static_cast<double>(std::max<std::size_t>(evidence.size(), 1));
    if (occlusion)
      evidence_report = {{"kind", "occlusion (simulated from the truth)"},
                         {"cues_per_frame", static_cast<double>(sim.cues()) / frames},
                         {"reversed_share", sim.cues() ? static_cast<double>(sim.reversed()) /
                                                             static_cast<double>(sim.cues())
                                                       : 0.0},
                         {"error_rate", options.evidence_sim.error_rate}};
    if (options.scale_evidence)
      evidence_report["scale"] = {{"kind", "part size against the belt's, weak perspective"},
                                  {"camera_distance_m", scale_options.camera_distance_m},
                                  {"size_error", options.scale_sim.size_error},
                                  {"size_drift", options.scale_sim.size_drift},
                                  {"drift_seconds", options.scale_sim.drift_seconds},
                                  {"elbows", options.scale_sim.elbows},
                                  {"weight", scale_evidence_weight},
                                  {"cues_per_frame", static_cast<double>(scale.cues()) / frames}};
  }

  return out;
}

}  // namespace mocap::eval
