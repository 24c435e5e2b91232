// The fast search (flip_decoder_fast.h).
#include "flip_decoder_fast.h"

#include <cstddef>

namespace mocap::flip {

FastSearch::FastSearch(const DecoderConfig& c, const WindowCost& cost)
    : order_(cost.order()), max_flips_(c.max_flips_per_transition) {
  const std::size_t width = std::size_t{1} << c.max_flips_per_transition;
  for (int b = 0; b < kBranchCount; ++b)
    tables_[b].resize((std::size_t{1} << cost.span(b).count) * width * (order_ == 2 ? width : 1));
  pose_index_.resize(kMaxPoses);
  pose_stamp_.resize(kMaxPoses, 0);
  sub_offset_.resize(std::size_t{kBranchCount} << kMaxVariable);
}

void FastSearch::build_tables(const Layer& cur, const SearchContext& ctx) {
  const Layer* p1 = nullptr;
  const Layer* p2 = nullptr;
  const int count = ctx.cost.window(ctx.ring, cur, p1, p2);
  const Layer& prev = *p1;
  for (int b = 0; b < kBranchCount; ++b) {
    const BranchSpan span = ctx.cost.span(b);
    if (span.count == 0) continue;
    const auto local_mask = static_cast<std::uint16_t>((1U << span.count) - 1);
    const auto two = static_cast<std::uint16_t>((cur.g.two_state_mask >> span.first) & local_mask);
    const int ws = 1 << cur.in.width[b];
    const int wp = order_ == 2 ? 1 << prev.in.width[b] : 1;
    // Every local mask the branch can take in this frame: the sub-masks of its two-state bits.
    std::uint16_t m = 0;
    while (true) {
      const auto full = static_cast<FlipMask>(m << span.first);
      for (int sb = 0; sb < ws; ++sb) {
        const FlipMask m1 = pred_mask(cur, full, sb << cur.in.shift[b]);
        std::array<float, 1 << kMaxVariable> by_pb{};
        for (int pb = 0; pb < wp; ++pb) {
          if (order_ == 1) {
            const Layer* ls[3] = {&prev, &cur, nullptr};
            const FlipMask ms[3] = {m1, full, 0};
            by_pb[pb] = ctx.cost.branch_cost(b, ls, ms, count, ctx.lengths);
          } else {
            const FlipMask m2 = count ? pred_mask(prev, m1, pb << prev.in.shift[b]) : 0;
            const Layer* ls[3] = {p2, &prev, &cur};
            const FlipMask ms[3] = {m2, m1, full};
            by_pb[pb] = ctx.cost.branch_cost(b, ls, ms, count, ctx.lengths);
          }
        }
        // A branch whose links changed in the previous transition: its row is laid out by the
        // previous node's whole subset, so that the search reads it in order (contiguous).
        float* row = &tables_[b][table_index(m, sb, 0)];
        if (wp == 1) {
          row[0] = by_pb[0];
        } else {
          for (int sp = 0; sp < prev.block; ++sp) row[sp] = by_pb[prev.in.sub(sp, b)];
        }
      }
      if (m == two) break;
      m = static_cast<std::uint16_t>(((m | ~two) + 1) & two);  // next sub-mask of `two`
    }
  }
}

std::size_t FastSearch::table_index(int m, int sb, int pb) const {
  const std::size_t width = std::size_t{1} << max_flips_;
  return (static_cast<std::size_t>(m) * width + static_cast<std::size_t>(sb)) *
             (order_ == 2 ? width : 1) +
         static_cast<std::size_t>(pb);
}

void FastSearch::index_poses(const Layer& L) {
  ++stamp_;
  for (int p = 0; p < L.poses; ++p) {
    pose_index_[L.masks[p]] = p;
    pose_stamp_[L.masks[p]] = stamp_;
  }
}

int FastSearch::find_pose(FlipMask mask) const {
  return pose_stamp_[mask] == stamp_ ? pose_index_[mask] : -1;
}

void FastSearch::score(Layer& cur, const SearchContext& ctx, Reacquisition& reach) {
  const bool reacquire = reach.on;
  DecoderStats& stats = ctx.stats;
  const Layer& prev = ctx.ring.at(cur.frame - 1);
  build_tables(cur, ctx);
  if (reacquire) {
    reach.build(prev, cur);
  } else {
    index_poses(prev);
  }
  std::array<int, kBranchCount> branches{};
  const int fixed = ctx.cost.sum_order(prev, branches);
  int varying = 0;
  while (fixed + varying < kBranchCount && branches[fixed + varying] >= 0) ++varying;
  const int bp = prev.block;
  const int n_sub = 1 << cur.in.count;
  // Table rows without multiplications in the loops: a pose's row start per branch, and per
  // subset each branch's offset within it.
  const std::size_t width = std::size_t{1} << max_flips_;
  const std::size_t inner = order_ == 2 ? width : 1;
  for (int sb = 0; sb < n_sub; ++sb)
    for (int b = 0; b < kBranchCount; ++b)
      sub_offset_[static_cast<std::size_t>(sb * kBranchCount + b)] =
          static_cast<std::uint32_t>(static_cast<std::size_t>(cur.in.sub(sb, b)) * inner);
  std::array<const float*, kBranchCount> rows{};
  std::array<const float*, kBranchCount> pose_rows{};
  std::array<float, 1 << kMaxVariable> t{};  // per predecessor subset: the transition's cost
  for (int p = 0; p < cur.poses; ++p) {
    const FlipMask mask = cur.masks[p];
    for (int b = 0; b < kBranchCount; ++b) {
      const auto mb = static_cast<std::size_t>((mask >> ctx.cost.span(b).first) &
                                               ((1 << ctx.cost.span(b).count) - 1));
      pose_rows[b] = tables_[b].data() + mb * width * inner;
    }
    // First order: one node per pose, best over every subset. Second order: one node per subset.
    float best1 = kInf;
    std::int64_t best1_key = reach_key::kNone;
    std::int32_t best1_index = -1;
    for (int s = 0; s < n_sub; ++s) {
      const FlipMask named = pred_mask(cur, mask, s);
      // The predecessor's row: its slot in the re-acquisition layer, or its pose index.
      const int q = reacquire ? reach.slot[named] : find_pose(named);
      float best = kInf;
      std::int64_t best_key = reach_key::kNone;
      std::int32_t best_index = -1;
      if (q >= 0) {
        const std::uint32_t* offset = &sub_offset_[static_cast<std::size_t>(s * kBranchCount)];
        float base = 0;
        for (int i = 0; i < fixed; ++i) {
          const int b = branches[i];
          base += pose_rows[b][offset[b]];
        }
        for (int i = 0; i < varying; ++i) {
          const int b = branches[fixed + i];
          rows[i] = pose_rows[b] + offset[b];
        }
        // Each subset's sum in the branch order that the exhaustive decoder adds in. The
        // varying branches' rows are laid out by predecessor subset (build_tables).
        if (varying == 0) {
          for (int sp = 0; sp < bp; ++sp) t[sp] = base;
        } else if (varying == 1) {
          for (int sp = 0; sp < bp; ++sp) t[sp] = base + rows[0][sp];
        } else {
          for (int sp = 0; sp < bp; ++sp) t[sp] = (base + rows[0][sp]) + rows[1][sp];
          for (int i = 2; i < varying; ++i)
            for (int sp = 0; sp < bp; ++sp) t[sp] += rows[i][sp];
        }
        const auto row = static_cast<std::size_t>(q) * static_cast<std::size_t>(bp);
        if (!reacquire) {
          // Predecessors of one node are contiguous and visited in increasing index, so a
          // strict comparison keeps the lowest index on ties, as relax() does.
          const Node* pred = &prev.nodes[row];
          int arg = -1;
          for (int sp = 0; sp < bp; ++sp) {
            const float c = pred[sp].cost + t[sp];
            if (c < best) best = c, arg = sp;
          }
          if (arg >= 0) best_index = static_cast<std::int32_t>(row) + arg;
        } else {
          // The lowest total, ties to the lowest key (the order relax_key() gives), in one pass
          // (two passes, the first branch-free, measured 10-20% slower for the full body).
          const float* reached = &reach.cost[row];
          const std::int64_t* keys = &reach.keys[row];
          float low = kInf;
          std::int64_t low_key = reach_key::kNone;
          for (int sp = 0; sp < bp; ++sp) {
            const float c = t[sp] + reached[sp];
            if (c < low) {
              low = c;
              low_key = keys[sp];
            } else if (c == low && keys[sp] < low_key) {
              low_key = keys[sp];
            }
          }
          if (low < kInf) {
            best = low;
            best_key = low_key;
            best_index = reach_key::node(best_key);
          }
        }
        stats.transitions += bp;
      }
      if (order_ == 2) {
        cur.nodes.push_back({best + cur.unary[p], best_index});
      } else if (reacquire) {
        relax_key(best, best_key, best1, best1_key);
        best1_index = reach_key::node(best1_key);
      } else {
        relax(best, best_index, best1, best1_index);
      }
    }
    if (order_ == 1) cur.nodes.push_back({best1 + cur.unary[p], best1_index});
  }
}

}  // namespace mocap::flip
