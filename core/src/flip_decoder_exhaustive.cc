// The exhaustive reference search (flip_decoder_exhaustive.h).
#include "flip_decoder_exhaustive.h"

#include <array>
#include <bit>

namespace mocap::flip {

void score_exhaustive(Layer& cur, const SearchContext& ctx, const Reacquisition& reach) {
  const Layer* p1 = nullptr;
  const Layer* p2 = nullptr;
  const int count = ctx.cost.window(ctx.ring, cur, p1, p2);
  const Layer& prev = *p1;
  const int order = ctx.cost.order();
  const int n_sub = order == 2 ? 1 << cur.in.count : 1;
  const auto prev_nodes = static_cast<std::int32_t>(prev.nodes.size());
  std::array<int, kBranchCount> branches{};
  ctx.cost.sum_order(prev, branches);
  const auto variable = cur.in.bits[(1 << cur.in.count) - 1];
  // The cost of every pair, in full, for predecessor pose m1 read as `named` (the same pose
  // unless links were re-acquired) and previous subset sp.
  const auto pair_cost = [&](FlipMask named, int sp, FlipMask mask) {
    float t = 0;
    const Layer* ls[3];
    FlipMask ms[3];
    if (order == 1) {
      ls[0] = &prev;
      ls[1] = &cur;
      ms[0] = named;
      ms[1] = mask;
    } else {
      ls[0] = p2;
      ls[1] = &prev;
      ls[2] = &cur;
      ms[0] = count ? pred_mask(prev, named, sp) : 0;
      ms[1] = named;
      ms[2] = mask;
    }
    for (int b : branches)
      if (b >= 0) t += ctx.cost.branch_cost(b, ls, ms, count, ctx.lengths);
    ++ctx.stats.transitions;
    return t;
  };
  for (int p = 0; p < cur.poses; ++p) {
    const FlipMask mask = cur.masks[p];
    for (int s = 0; s < n_sub; ++s) {
      float best = kInf;
      std::int64_t best_key = reach_key::kNone;
      std::int32_t best_index = -1;
      if (!reach.on) {
        for (std::int32_t pi = 0; pi < prev_nodes; ++pi) {  // every node of the previous layer
          const float v = prev.nodes[static_cast<std::size_t>(pi)].cost;
          if (!(v < kInf)) continue;
          const FlipMask m1 = prev.masks[static_cast<std::size_t>(pi / prev.block)];
          // A second-order node is a pair of poses: only nodes that share the middle pose are
          // joined by an edge at all.
          if (order == 2 && m1 != pred_mask(cur, mask, s)) continue;
          const float t = pair_cost(m1, pi % prev.block, mask);
          // Gating, applied after the cost as the plain algorithm would: outside the variable
          // links a predecessor must be what pred_mask() makes of this pose.
          if (((m1 ^ (mask & cur.in.same)) & ~variable) != 0) continue;
          relax(v + t, pi, best, best_index);
        }
      } else {
        // Every node of the previous layer against every predecessor the gating names (the
        // node's own one for second order): joined if they differ only in links two-state in
        // both frames, at reacquire_nats per differing link.
        // The transition's cost depends on the named predecessor and the previous subset only,
        // so it is evaluated (in full) once for each of them.
        const int named_lo = order == 2 ? s : 0;
        const int named_hi = order == 2 ? s + 1 : 1 << cur.in.count;
        for (int sv = named_lo; sv < named_hi; ++sv) {
          const FlipMask named = pred_mask(cur, mask, sv);
          std::array<float, 1 << kMaxVariable> t_of{};
          for (int sp = 0; sp < prev.block; ++sp) t_of[sp] = pair_cost(named, sp, mask);
          for (std::int32_t pi = 0; pi < prev_nodes; ++pi) {
            const float v = prev.nodes[static_cast<std::size_t>(pi)].cost;
            if (!(v < kInf)) continue;
            const FlipMask m1 = prev.masks[static_cast<std::size_t>(pi / prev.block)];
            const float t = t_of[static_cast<std::size_t>(pi % prev.block)];
            const unsigned changed = m1 ^ named;
            if ((changed & ~static_cast<unsigned>(cur.in.same | cur.in.forgotten)) != 0) continue;
            const std::int64_t key =
                reach_key::make(v, pi) + std::popcount(changed & cur.in.same) * reach.step;
            relax_key(reach_key::cost(key) + t, key, best, best_key);
          }
        }
        best_index = reach_key::node(best_key);
      }
      cur.nodes.push_back({best + cur.unary[p], best_index});
    }
  }
}

}  // namespace mocap::flip
