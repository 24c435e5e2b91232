// The path readout: a frame's pose once it is final (lag frames later, or at flush), read from
// the best path into the newest layer, with per link the cost margin to the best path with its
// sign the other way (and the confidence measured at that margin) and, with continuous depth,
// every link's depth from the smoother along the path. Internal.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "flip_decoder_graph.h"
#include "mocap/core/depth_model.h"

namespace mocap::flip {

class PathReadout {
 public:
  // `c` must outlive the readout (the decoder's own copy).
  PathReadout(const DecoderConfig& c, int node_cap);

  // Writes the pose of `frame` on the best path into layer `newest` (both in `ring`) to `out`.
  // `len`: the link lengths; `reacquire`: re-acquisition on (every link two-state in both
  // frames is variable).
  void finalize(const LayerRing& ring, std::int64_t newest, std::int64_t frame,
                const LinkLengths& len, bool reacquire, PoseEstimate& out);

  // The last output sign of every link, for links that lie in the plane in a frame. Without a
  // known first pose, links start toward the camera.
  FlipMask carried_signs = static_cast<FlipMask>((1U << kMaxLinks) - 1);

 private:
  const DecoderConfig& config_;
  int links_;
  std::vector<std::int32_t> trace_;  // current ancestor of each node traced for the confidence
  std::vector<float> trace_cost_;
  // Continuous depth: the smoother and its window of observations along the best path.
  DepthSmoother depth_;
  std::vector<LinkDepthObservation> depth_obs_;
  std::vector<FlipMask> path_masks_;  // best path's mask per frame, frame .. newest
  std::array<LinkDepth, kMaxLinks> depth_out_{};
};

}  // namespace mocap::flip
