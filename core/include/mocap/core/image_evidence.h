// Depth evidence from the image, per frame: the tracker fills it (which part hides which where
// two parts overlap, a forearm vanished into the costume); the decoder scores candidate poses
// against it. Fixed capacity: no allocation per frame.
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Core>

namespace mocap {

// "At image point `at`, link `front` is nearer the camera than link `back`." Links are body model
// link indices (body_model.h). A forearm hidden behind the torso is {front = torso link,
// back = forearm link, at = where the forearm was last seen or is predicted}.
struct OcclusionCue {
  std::int8_t front = -1;
  std::int8_t back = -1;
  Eigen::Vector2f at{0.0f, 0.0f};  // image px (x right, y down)
  float confidence = 0.5f;         // probability that the order is right, in [0.5, 1]
};

inline constexpr int kMaxOcclusionCues = 16;

struct ImageEvidence {
  std::array<OcclusionCue, kMaxOcclusionCues> cues{};
  int cue_count = 0;

  // Drops the cue when full (the tracker reports its most confident cues first).
  bool add(const OcclusionCue& cue) {
    if (cue_count >= kMaxOcclusionCues) return false;
    cues[static_cast<std::size_t>(cue_count++)] = cue;
    return true;
  }
  void clear() { cue_count = 0; }
};

}  // namespace mocap
