// The fast search (flip_decoder.cc): each node's predecessors are the 2^|V| masks the gating
// names, and a transition's cost is the sum of per-branch tables filled once per frame for every
// local mask, subset and (second order) previous subset. Internal.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "flip_decoder_graph.h"
#include "flip_decoder_reacquire.h"

namespace mocap::flip {

class FastSearch {
 public:
  FastSearch(const DecoderConfig& c, const WindowCost& cost);

  // Appends the nodes of `cur` (its masks, unary costs and transition set; the previous layer
  // scored), each with its cheapest predecessor; with re-acquisition over reach's layer, which
  // it builds first.
  void score(Layer& cur, const SearchContext& ctx, Reacquisition& reach);

 private:
  void build_tables(const Layer& cur, const SearchContext& ctx);
  std::size_t table_index(int m, int sb, int pb) const;
  void index_poses(const Layer& L);
  int find_pose(FlipMask mask) const;

  int order_ = 0;
  int max_flips_ = 0;
  // Per branch: [local mask][subset at k][second order: the previous node's subset].
  std::array<std::vector<float>, kBranchCount> tables_;
  std::vector<std::uint32_t> sub_offset_;  // per subset and branch: offset in a table row
  // Without re-acquisition: mask -> pose index in the previous layer, valid where its stamp is.
  std::vector<std::int32_t> pose_index_;
  std::vector<std::uint32_t> pose_stamp_;
  std::uint32_t stamp_ = 0;
};

}  // namespace mocap::flip
