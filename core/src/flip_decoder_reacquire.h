// Re-acquisition (DecoderConfig::reacquire_nats finite): a layer of the search that holds, for
// every predecessor the transition into the current layer can name, the cheapest previous node
// seen through any set of sign changes of links two-state in both frames, at reacquire_nats per
// changed link. Built by a distance transform on the hypercube of those signs. Internal.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "flip_decoder_graph.h"

namespace mocap::flip {

// Re-acquisition keys. A predecessor's cost (in steps of 2^-16 nats; layers are kept with their
// cheapest node at 0, and costs past 2^21 nats are clamped there, far beyond any that can win)
// and its node index, packed into one integer: the lowest key is the cheapest predecessor, ties
// to the lowest index, and re-acquiring a link adds its cost to the cost bits alone. Both
// decoders compare these keys, so they break ties alike; the transform becomes plain integer
// minimums.
namespace reach_key {
constexpr int kNodeBits = 24;  // node indices below 2^24 (max_layer_nodes is checked)
constexpr double kScale = 65536.0;
constexpr float kMaxCost = 2097152.0f;                 // 2^21 nats
constexpr float kMaxReacquire = 16384.0f;              // 2^14 nats: dearer is never taken anyway
constexpr std::int64_t kNone = std::int64_t{1} << 62;  // + 14 re-acquisitions stays < 2^63
inline std::int64_t make(float cost, std::int32_t node) {
  const auto q = static_cast<std::int64_t>(
      std::llround(static_cast<double>(std::min(cost, kMaxCost)) * kScale));
  return q << kNodeBits | node;
}
inline std::int64_t step(float nats) {
  return static_cast<std::int64_t>(
             std::llround(static_cast<double>(std::min(nats, kMaxReacquire)) * kScale))
         << kNodeBits;
}
inline float cost(std::int64_t key) {
  return key >= kNone ? kInf : static_cast<float>(static_cast<double>(key >> kNodeBits) / kScale);
}
inline std::int32_t node(std::int64_t key) {
  return key >= kNone ? -1 : static_cast<std::int32_t>(key & ((std::int64_t{1} << kNodeBits) - 1));
}
}  // namespace reach_key

struct Reacquisition {
  // `block_max`: the most nodes per pose; `node_cap`: the most nodes per layer.
  Reacquisition(const DecoderConfig& c, int block_max, int node_cap);

  // The layer for the transition prev -> cur: every entry (slot * prev.block + subset) is the
  // cheapest previous node that differs from the slot's mask only in links two-state in both
  // frames (at reacquire_nats each) and in forgotten links (at no cost: Transition::forgotten).
  void build(const Layer& prev, const Layer& cur);

  bool on = false;  // reacquire_nats finite
  int links = 0;
  // A mask's slot is its two-state bits packed together (bit j: the j-th two-state link of the
  // previous frame), so that each pass of the transform runs over contiguous blocks.
  std::vector<std::int32_t> slot;  // mask -> slot, for the sub-masks of the two-state links
  std::vector<std::int64_t> keys;  // reach_key: cost and node, kNone for none
  std::vector<float> cost;         // the cost of each key, as the search adds it up
  std::int64_t step = 0;           // reach_key::step(reacquire_nats)
};

}  // namespace mocap::flip
