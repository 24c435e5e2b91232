// Anatomical priors as soft costs (nats) on single poses: the published normal ranges of motion,
// where the hard constraints (constraints.h) hold the widened, never-exceeded limits. A pose
// inside the normal range costs nothing; past it the cost rises quadratically, so that a pose
// near a hard limit is possible but must be paid for by the evidence. Each term names its source.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "mocap/core/body_model.h"
#include "mocap/core/factored_cost.h"
#include "mocap/core/flip_decoder.h"
#include "mocap/core/frame_geometry.h"

namespace mocap {

enum class AnatomyTerm : std::uint8_t {
  knee_forward,     // a knee bent the wrong way (shank ahead of the thigh line), both sides
  elbow_backward,   // a forearm bent toward the back of its upper arm, both sides
  head_tilt,        // head link past the normal cervical range from the trunk
  trunk_lean_back,  // the trunk leaning back past the normal spinal extension
  collision,        // limb capsules overlapping past what pressed-together limbs do
  facing,           // the trunk turned further from the camera than a rehearsal does
};
inline constexpr int kAnatomyTermCount = 6;
std::string_view anatomy_term_name(AnatomyTerm t);

struct AnatomyOptions {
  BodyKind body = BodyKind::upper;
  float weight = 1.0f;  // multiplies every term
  std::array<float, kAnatomyTermCount> term_weight{1, 1, 1, 1, 1, 1};
};

// Every term of a pose (camera frame, px), unweighted, nats. `height_px` (body height in px;
// <= 0 unknown) scales the collision capsules; unknown scale: no collision cost. Degenerate
// geometry (a frame that cannot be built, zero-length links) costs nothing. No allocation.
std::array<float, kAnatomyTermCount> anatomy_terms(const Joints3& pose, BodyKind body,
                                                   float height_px);

// The weighted sum as a decoder cost. Each part of it (a joint, a pair of capsules) reads the
// signs of at most 7 links, so the candidates of a frame are served from per-frame tables
// (factored_cost.h), bit for bit the direct sum. Not thread safe; no allocation.
class AnatomicalPrior final : public UnaryCost {
 public:
  explicit AnatomicalPrior(const AnatomyOptions& options);
  float cost(const Joints3& pose, const FrameGeometry& g) const override;
  bool by_mask() const override { return true; }
  void prepare(const FrameGeometry& g) const override;
  float mask_cost(FlipMask mask) const override { return options_.weight * tables_.sum(mask); }
  // The same, evaluated directly (no tables).
  float direct(const Joints3& pose, float height_px) const;
  const AnatomyOptions& options() const { return options_; }

 private:
  AnatomyOptions options_;
  mutable FactoredTables tables_;
};

}  // namespace mocap
