// The transition cost over windows of layers (flip_decoder_graph.h).
#include "flip_decoder_graph.h"

namespace mocap::flip {

WindowCost::WindowCost(const DecoderConfig& c)
    : cost_(make_cost(c.cost, CostParams{1.0f / c.fps, c.noise_px, 0.6f, 6.0f})),
      order_(cost_->order()) {
  for (int b = 0; b < kBranchCount; ++b) {
    spans_[b] = branch_span(static_cast<Branch>(b), c.body);
    for (int i = 0; i < spans_[b].count; ++i) {
      const Joint parent = kLinks[spans_[b].first + i].parent;
      const int parent_link = link_to(parent);
      local_parent_[b][i] =
          static_cast<std::int8_t>(parent_link < 0 ? -1 : parent_link - spans_[b].first);
    }
  }
}

int WindowCost::sum_order(const Layer& prev, std::array<int, kBranchCount>& branches) const {
  int fixed = 0;
  int n = 0;
  for (int pass = 0; pass < 2; ++pass) {
    for (int b = 0; b < kBranchCount; ++b) {
      if (spans_[b].count == 0) continue;
      const bool varies = order_ == 2 && prev.in.width[b] > 0;
      if (varies == (pass == 1)) branches[n++] = b;
    }
    if (pass == 0) fixed = n;
  }
  for (int i = n; i < kBranchCount; ++i) branches[i] = -1;
  return fixed;
}

}  // namespace mocap::flip
