// Per-frame tables for a pose cost that is a sum of parts, each part reading the depth signs of a
// few links only (the priors of pose_prior.h and anatomical_prior.h). The decoder evaluates a
// cost on every candidate of a frame; with the tables it costs one look-up per part.
//
// Exactness: a pose is served from the tables only if it is exactly pose_from_mask(g, mask) of the
// frame the tables were filled for (checked link by link with pose_from_mask's own float
// operations), and each entry is the part's value on pose_from_mask(g, entry's signs) itself. A
// part reads only its links' signs, so the served sum is bit for bit the direct sum of the parts
// (summed in the same order). Not thread safe; fixed memory.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "mocap/core/body_model.h"
#include "mocap/core/frame_geometry.h"

namespace mocap {

class FactoredTables {
 public:
  static constexpr int kMaxParts = 16;
  static constexpr int kMaxPartLinks = 7;

  // Each part's links (bit l = link l), at most kMaxPartLinks each.
  FactoredTables(std::span<const std::uint16_t> part_links, BodyKind body);

  // Whether the tables hold this frame (every pose of it, and its scale, are what they were
  // filled for).
  bool holds(const FrameGeometry& g) const;
  // The mask of `pose` if it is exactly a pose of the frame the tables hold.
  bool lookup(const Joints3& pose, FlipMask& mask) const;
  // Fills the tables for `g`: value(part, pose) on each part's sign combinations.
  template <typename PartValue>
  void fill(const FrameGeometry& g, PartValue value);
  // Sum over parts, in part order, for a mask of the held frame.
  float sum(FlipMask mask) const;

 private:
  int index(int part, FlipMask mask) const;

  BodyKind body_;
  int parts_ = 0;
  std::array<std::array<std::int8_t, kMaxPartLinks>, kMaxParts> links_{};
  std::array<int, kMaxParts> link_count_{};
  bool filled_ = false;
  FrameGeometry g_{};
  std::array<std::array<float, 1 << kMaxPartLinks>, kMaxParts> table_{};
};

template <typename PartValue>
void FactoredTables::fill(const FrameGeometry& g, PartValue value) {
  g_ = g;
  filled_ = true;
  for (int p = 0; p < parts_; ++p) {
    const auto& links = links_[static_cast<std::size_t>(p)];
    const int n = link_count_[static_cast<std::size_t>(p)];
    for (int s = 0; s < 1 << n; ++s) {
      FlipMask mask = 0;
      for (int i = 0; i < n; ++i)
        if (s >> i & 1)
          mask = static_cast<FlipMask>(mask | 1U << links[static_cast<std::size_t>(i)]);
      table_[static_cast<std::size_t>(p)][static_cast<std::size_t>(s)] =
          value(p, pose_from_mask(g, mask, body_));
    }
  }
}

}  // namespace mocap
