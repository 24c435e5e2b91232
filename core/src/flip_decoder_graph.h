// FlipDecoder's layered graph (flip_decoder.cc says how the search works): nodes, layers, the
// transition between two layers, the ring of the last layers, the transition cost over a window
// of layers, and the rules both searches share (the order branch costs are added in, ties to the
// lowest index), so that the fast and the exhaustive search return the same path. Internal.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "mocap/core/body_model.h"
#include "mocap/core/costs.h"
#include "mocap/core/flip_decoder.h"
#include "mocap/core/frame_geometry.h"

namespace mocap::flip {

inline constexpr float kInf = std::numeric_limits<float>::infinity();
inline constexpr int kMaxVariable = 8;  // hard bound on |V| (tables and blocks are sized by it)
inline constexpr int kMaxPoses = 1 << kMaxLinks;

struct Node {
  float cost;
  std::int32_t back;  // node index in the previous layer, -1 for the first layer
};

// The links whose bits may differ from a node's predecessor, and how to expand a subset index.
struct Transition {
  std::uint16_t same = 0;  // A: two-state in both frames
  // Links entering the plane beyond max_flips_per_transition (with re-acquisition): their sign
  // before the plane is forgotten, so a predecessor of either sign joins at no cost.
  std::uint16_t forgotten = 0;
  int count = 0;                                  // |V|
  std::array<std::int8_t, kMaxVariable> links{};  // V, in increasing link order
  // Subset index -> flip bits, for every subset of V.
  std::array<FlipMask, 1 << kMaxVariable> bits{};
  // Per branch: where its links sit in a subset index (V is sorted, branches are contiguous).
  std::array<int, kBranchCount> shift{};
  std::array<int, kBranchCount> width{};
  int sub(int s, int b) const { return (s >> shift[b]) & ((1 << width[b]) - 1); }
};

struct Layer {
  std::int64_t frame = -1;
  FrameGeometry g{};
  Transition in{};  // from the previous layer into this one
  int poses = 0;
  int block = 1;  // nodes per pose: 1, or 2^|V| for second-order costs
  std::vector<FlipMask> masks;
  std::vector<float> unary;
  std::vector<Node> nodes;  // pose p, incoming subset s -> node p * block + s
};

// The predecessor mask of `mask` under subset s of the transition into `cur`.
inline FlipMask pred_mask(const Layer& cur, FlipMask mask, int s) {
  return static_cast<FlipMask>((mask & cur.in.same) ^ cur.in.bits[s]);
}

// Relaxes `best` with predecessor `index` at `value`; ties go to the lowest index, in both
// decoders, so that they return the same path.
inline void relax(float value, std::int32_t index, float& best, std::int32_t& best_index) {
  if (value < best || (value == best && index < best_index && value < kInf)) {
    best = value;
    best_index = index;
  }
}

// With re-acquisition, ties in the total go to the lower key (the predecessor whose own cost is
// lower, then the lowest index): the order that taking the best predecessor of each named one
// first (the fast decoder) and comparing every pair at once (the exhaustive one) both give.
inline void relax_key(float value, std::int64_t key, float& best, std::int64_t& best_key) {
  if (value < best || (value == best && value < kInf && key < best_key)) {
    best = value;
    best_key = key;
  }
}

// The last layers: layer k at k % size() (lag + 1 of them; batch decoding grows it per frame).
struct LayerRing {
  std::vector<Layer> layers;

  Layer& at(std::int64_t k) { return layers[static_cast<std::size_t>(k % size())]; }
  const Layer& at(std::int64_t k) const { return layers[static_cast<std::size_t>(k % size())]; }
  std::int64_t size() const { return static_cast<std::int64_t>(layers.size()); }
};

// The transition cost (costs.h) over a window of layers, branch by branch.
class WindowCost {
 public:
  explicit WindowCost(const DecoderConfig& c);

  int order() const { return order_; }  // 1: pairs of frames; 2: triples
  const BranchSpan& span(int b) const { return spans_[b]; }

  // One branch's share of the cost of poses masks[0..count) (oldest first) in layers[0..count).
  float branch_cost(int b, const Layer* const ls[3], const FlipMask masks[3], int count,
                    const LinkLengths& lengths) const {
    const BranchSpan span = spans_[b];
    if (span.count == 0 || count < order_ + 1) return 0.0f;  // no history yet for this cost
    std::array<std::array<Eigen::Vector3f, kMaxBranchLinks>, 3> vec;
    BranchWindow w;
    w.links = span.count;
    w.parent = local_parent_[b].data();
    w.length = &lengths.px[span.first];
    w.frame_count = count;
    w.height_px = ls[count - 1]->g.height_px;
    for (int f = 0; f < count; ++f) {
      for (int i = 0; i < span.count; ++i) {
        const int l = span.first + i;
        vec[f][i] = Eigen::Vector3f(ls[f]->g.d2[l].x(), ls[f]->g.d2[l].y(),
                                    signed_dz(ls[f]->g, masks[f], l));
      }
      w.frames[f] = vec[f].data();
    }
    return cost_->branch_cost(w);
  }

  // The window of a transition into `cur`: two layers for first order, three for second order.
  // Returns how many there are (0 before the window is full).
  int window(const LayerRing& ring, const Layer& cur, const Layer*& p1, const Layer*& p2) const {
    p1 = cur.frame >= 1 ? &ring.at(cur.frame - 1) : nullptr;
    p2 = cur.frame >= 2 ? &ring.at(cur.frame - 2) : nullptr;
    return order_ == 1 ? (p1 ? 2 : 0) : (p2 ? 3 : 0);
  }

  // Branches in the order their costs are added up, in both decoders (so that both get the same
  // floating-point sums): those whose links cannot change in the previous transition first, as
  // their terms do not depend on the predecessor node and can be added once per node. Returns
  // how many come first; unused entries are -1.
  int sum_order(const Layer& prev, std::array<int, kBranchCount>& branches) const;

 private:
  std::unique_ptr<TransitionCost> cost_;
  int order_ = 0;
  std::array<BranchSpan, kBranchCount> spans_{};
  // Per branch and link: its parent link's index within the branch, -1 for none.
  std::array<std::array<std::int8_t, kMaxBranchLinks>, kBranchCount> local_parent_{};
};

// What a search reads of the decoder, and the counters it adds to.
struct SearchContext {
  const DecoderConfig& config;
  const WindowCost& cost;
  const LayerRing& ring;
  const LinkLengths& lengths;
  DecoderStats& stats;
};

}  // namespace mocap::flip
