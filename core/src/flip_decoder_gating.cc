// The gating (flip_decoder_gating.h).
#include "flip_decoder_gating.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <utility>

namespace mocap::flip {

void choose_transition(const Layer& prev, Layer& cur, const SearchContext& ctx, bool reacquire) {
  const int links = link_count(ctx.config.body);
  const int order = ctx.cost.order();
  Transition& t = cur.in;
  t = Transition{};
  const std::uint16_t two_prev = prev.g.two_state_mask;
  const std::uint16_t two_cur = cur.g.two_state_mask;
  t.same = two_prev & two_cur;
  // Links entering the plane may come from either sign: always variable.
  std::uint16_t variable = two_prev & static_cast<std::uint16_t>(~two_cur);
  // Links that may flip, nearest the plane first.
  std::array<std::pair<float, int>, kMaxLinks> flippable{};
  int nf = 0;
  const float dt = 1.0f / ctx.config.fps;
  for (int l = 0; l < links; ++l) {
    if (!(t.same >> l & 1U)) continue;
    const float length = ctx.lengths.px[l];
    const float reach = ctx.config.max_angular_speed * dt * length +
                        2.0f * std::sqrt(2.0f * length * ctx.config.noise_px);
    const float through = prev.g.dz[l] + cur.g.dz[l];
    if (through <= reach) flippable[nf++] = {through, l};
  }
  std::sort(flippable.begin(), flippable.begin() + nf);
  int budget = ctx.config.max_flips_per_transition - std::popcount(variable);
  // Second-order nodes multiply by 2^|V|: shrink V until a layer fits its capacity.
  const auto fits = [&](int bits) {
    return order == 1 || static_cast<std::size_t>(cur.poses) << bits <= cur.nodes.capacity() ||
           ctx.config.batch;
  };
  while (budget > 0 && !fits(std::popcount(variable) + budget)) --budget;
  if (nf > std::max(budget, 0)) ++ctx.stats.capped_flip_frames;
  for (int i = 0; i < nf && i < budget; ++i)
    variable = static_cast<std::uint16_t>(variable | 1U << flippable[i].second);
  // Too many links entering the plane at once (rare), or a second-order layer that would not
  // fit: the highest links are fixed. A fixed flippable link keeps its sign; a fixed link that
  // enters the plane is taken to come from its away-from-camera sign. Either way the tables
  // and layers stay within the sizes allocated at start-up.
  while (std::popcount(variable) > ctx.config.max_flips_per_transition ||
         (std::popcount(variable) > 0 && !fits(std::popcount(variable)))) {
    const int last = 15 - std::countl_zero(variable);
    variable = static_cast<std::uint16_t>(variable & ~(1U << last));
    ++ctx.stats.capped_flip_frames;
  }
  // With re-acquisition a fixed link entering the plane is not taken from one sign: the paths
  // that carried the other sign would all end here. Measured on the held-out clips (full body,
  // 1 px): when five or more links enter the plane together (a dancer turning side-on), taking
  // them from one sign dropped a clip's flip accuracy to 0.48-0.49.
  if (reacquire) t.forgotten = static_cast<std::uint16_t>(two_prev & ~two_cur & ~variable);
  for (int l = 0; l < links; ++l)
    if (variable >> l & 1U) t.links[t.count++] = static_cast<std::int8_t>(l);
  for (int s = 0; s < (1 << t.count); ++s) {
    FlipMask bits = 0;
    for (int i = 0; i < t.count; ++i)
      if (s >> i & 1) bits = static_cast<FlipMask>(bits | 1U << t.links[i]);
    t.bits[s] = bits;
  }
  for (int b = 0; b < kBranchCount; ++b) {
    const BranchSpan& span = ctx.cost.span(b);
    int shift = 0, width = 0;
    for (int i = 0; i < t.count; ++i) {
      const int l = t.links[i];
      if (l < span.first)
        ++shift;
      else if (l < span.first + span.count)
        ++width;
    }
    t.shift[b] = shift;
    t.width[b] = width;
  }
}

}  // namespace mocap::flip
