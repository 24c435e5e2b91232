// The re-acquisition layer (flip_decoder_reacquire.h): a distance transform on the hypercube of
// the previous frame's two-state signs.
#include "flip_decoder_reacquire.h"

#include <bit>

#include "mocap/core/check.h"

namespace mocap::flip {
namespace {

// One step of the re-acquisition transform: entries a[i] and d[i] differ in one link's sign,
// so each may be reached from the other at c. It took about a quarter of a full-body frame
// (perf, share 0.5). The 64-bit minimum vectorises with AVX2 only, so x86-64 builds carry an
// AVX2 clone chosen at load time (baseline x86-64 has no 64-bit compare); aarch64's NEON has one.
#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target_clones("avx2", "default")))
#endif
void cross_relax(std::int64_t* a, std::int64_t* d, std::size_t n, std::int64_t c) {
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t xa = a[i], xd = d[i];
    a[i] = std::min(xa, xd + c);
    d[i] = std::min(xd, xa + c);
  }
}

}  // namespace

Reacquisition::Reacquisition(const DecoderConfig& c, int block_max, int node_cap)
    : on(std::isfinite(c.reacquire_nats)), links(link_count(c.body)) {
  if (!on) return;
  const std::size_t n = (std::size_t{1} << links) * static_cast<std::size_t>(block_max);
  slot.resize(kMaxPoses);
  MOCAP_CHECK(node_cap < (1 << reach_key::kNodeBits), "max_layer_nodes must be < 2^24");
  keys.resize(n);
  cost.resize(n);
  step = reach_key::step(c.reacquire_nats);
}

// One pass per link two-state in both frames or forgotten, in increasing link order (as the
// exhaustive decoder adds the costs); ties to the lowest node index.
void Reacquisition::build(const Layer& prev, const Layer& cur) {
  const auto bp = static_cast<std::size_t>(prev.block);
  const unsigned two = prev.g.two_state_mask;
  const std::size_t slots = std::size_t{1} << std::popcount(two);
  // Sub-masks of `two` in increasing order get slots 0, 1, 2, ...: packing the bits keeps order.
  unsigned m = 0;
  for (std::size_t q = 0; q < slots; ++q, m = ((m | ~two) + 1) & two)
    slot[m] = static_cast<std::int32_t>(q);
  std::fill_n(keys.begin(), slots * bp, reach_key::kNone);
  for (int p = 0; p < prev.poses; ++p) {
    const std::size_t row =
        static_cast<std::size_t>(slot[prev.masks[static_cast<std::size_t>(p)]]) * bp;
    for (std::size_t sp = 0; sp < bp; ++sp) {
      const std::size_t node = static_cast<std::size_t>(p) * bp + sp;
      if (!(prev.nodes[node].cost < kInf)) continue;
      keys[row + sp] = reach_key::make(prev.nodes[node].cost, static_cast<std::int32_t>(node));
    }
  }
  for (int l = 0; l < links; ++l) {
    const bool forgotten = cur.in.forgotten >> l & 1U;
    if (!(cur.in.same >> l & 1U) && !forgotten) continue;
    const std::int64_t c = forgotten ? 0 : step;
    // Link l is slot bit j: the pairs (q, q + 2^j) are two runs of 2^j * bp entries apart.
    const std::size_t run = (std::size_t{1} << std::popcount(two & ((1U << l) - 1))) * bp;
    for (std::size_t base = 0; base < slots * bp; base += 2 * run) {
      std::int64_t* a = &keys[base];
      cross_relax(a, a + run, run, c);
    }
  }
  for (std::size_t i = 0; i < slots * bp; ++i) cost[i] = reach_key::cost(keys[i]);
}

}  // namespace mocap::flip
