// The path readout (flip_decoder_readout.h).
#include "flip_decoder_readout.h"

#include <algorithm>
#include <cmath>

namespace mocap::flip {
namespace {

// Nodes further than this above the best are left out of the confidence (their odds are < 1e-9).
constexpr float kConfidenceMargin = 20.0f;
// Batch decoding smooths depth over at most this many frames ahead (the rest adds nothing).
constexpr int kBatchDepthWindow = 32;

// The confidence table (DecoderConfig::confidence_by_margin) at a margin: linear between knots,
// the last value beyond the last knot (and for an infinite margin).
float confidence_at(const std::array<float, 8>& table, float margin) {
  const auto& k = kConfidenceMarginKnots;
  if (!(margin < k.back())) return table.back();
  if (margin <= k.front()) return table.front();
  std::size_t i = 1;
  while (margin > k[i]) ++i;
  const float t = (margin - k[i - 1]) / (k[i] - k[i - 1]);
  return table[i - 1] + t * (table[i] - table[i - 1]);
}

}  // namespace

PathReadout::PathReadout(const DecoderConfig& c, int node_cap)
    : config_(c),
      links_(link_count(c.body)),
      depth_(link_count(c.body), c.batch ? kBatchDepthWindow : std::max(c.lag + 1, 1),
             DepthModelParams{c.noise_px, 1.0f / c.fps, 45.0f, 3}) {
  trace_.reserve(static_cast<std::size_t>(node_cap));
  trace_cost_.reserve(static_cast<std::size_t>(node_cap));
  depth_obs_.resize(static_cast<std::size_t>(depth_.window() * links_));
  path_masks_.resize(static_cast<std::size_t>(depth_.window()));
}

// The pose of `frame` on the best path into layer `newest`, with per-link confidences.
void PathReadout::finalize(const LayerRing& ring, std::int64_t newest, std::int64_t frame,
                           const LinkLengths& len, bool reacquire, PoseEstimate& out) {
  const Layer& last = ring.at(newest);
  float best = kInf;
  std::int32_t best_index = -1;
  for (std::size_t i = 0; i < last.nodes.size(); ++i)
    relax(last.nodes[i].cost, static_cast<std::int32_t>(i), best, best_index);
  // Trace the best node and every node within the margin back to `frame`, together.
  trace_.clear();
  trace_cost_.clear();
  trace_.push_back(best_index);
  trace_cost_.push_back(best);
  for (std::size_t i = 0; i < last.nodes.size() && best < kInf; ++i) {
    const float c = last.nodes[i].cost;
    if (static_cast<std::int32_t>(i) != best_index && c <= best + kConfidenceMargin &&
        trace_.size() < trace_.capacity()) {
      trace_.push_back(static_cast<std::int32_t>(i));
      trace_cost_.push_back(c);
    }
  }
  // The best path's masks over the depth window (frame .. frame + window - 1).
  const int window = static_cast<int>(std::min<std::int64_t>(newest - frame + 1, depth_.window()));
  for (std::int64_t k = newest; k >= frame; --k) {
    const Layer& L = ring.at(k);
    const std::int64_t f = k - frame;
    if (f < window)
      path_masks_[static_cast<std::size_t>(f)] =
          trace_[0] >= 0 ? L.masks[static_cast<std::size_t>(trace_[0] / L.block)] : FlipMask{0};
    if (k == frame) break;
    for (std::int32_t& t : trace_)
      if (t >= 0) t = L.nodes[static_cast<std::size_t>(t)].back;
  }
  const Layer& F = ring.at(frame);
  const auto mask_of = [&](std::int32_t node) {
    return node >= 0 ? F.masks[static_cast<std::size_t>(node / F.block)] : FlipMask{0};
  };
  out.frame = frame;
  out.geometry = F.g;
  // One-state links have no sign of their own in the graph: they keep the one they had last
  // (continuity), which is also what the next two-state frame starts from.
  const std::uint16_t two = F.g.two_state_mask;
  out.mask = static_cast<FlipMask>((mask_of(trace_[0]) & two) | (carried_signs & ~two));
  out.variable = F.in.bits[(1 << F.in.count) - 1];
  if (reacquire) out.variable = static_cast<FlipMask>(out.variable | F.in.same | F.in.forgotten);
  out.sign_confidence.fill(0.5f);
  out.dz_sigma.fill(0.0f);
  out.sign_z.fill(0.0f);
  out.dz.fill(0.0f);
  if (config_.continuous_depth) {
    // Every link's depth from the smoother, given the best path's signs where it chose them.
    for (int f = 0; f < window; ++f) {
      const Layer& L = ring.at(frame + f);
      const FlipMask m = path_masks_[static_cast<std::size_t>(f)];
      for (int l = 0; l < links_; ++l) {
        LinkDepthObservation& o = depth_obs_[static_cast<std::size_t>(f * links_ + l)];
        o.seen_px = L.g.d2[l].norm();
        o.length_px = len.px[l];
        o.sign = !(L.g.two_state_mask >> l & 1U) ? std::int8_t{0}
                 : (m >> l & 1U)                 ? std::int8_t{1}
                                                 : std::int8_t{-1};
      }
    }
    depth_.finalize(depth_obs_, window, depth_out_);
    FlipMask signs = 0;
    for (int l = 0; l < links_; ++l) {
      out.dz[l] = depth_out_[l].dz;
      out.dz_sigma[l] = depth_out_[l].sigma;
      if (depth_out_[l].dz > 0) signs = static_cast<FlipMask>(signs | 1U << l);
      if (!(two >> l & 1U)) {
        // In the plane: the smoother's own probability that the sign is right.
        const float z = std::abs(depth_out_[l].dz) / std::max(depth_out_[l].sigma, 1e-3f);
        out.sign_z[l] = z;
        out.sign_confidence[l] = confidence_at(config_.confidence_in_plane, z);
      }
    }
    out.mask = static_cast<FlipMask>((out.mask & two) | (signs & ~two));
    out.joints = pose_from_depths(F.g, out.dz, config_.body);
  } else {
    out.joints = pose_from_signs(F.g, out.mask, config_.body);
    for (int l = 0; l < links_; ++l)
      out.dz[l] = (out.mask >> l & 1U) ? F.g.dz_seen[l] : -F.g.dz_seen[l];
  }
  carried_signs = out.mask;
  out.sign_margin.fill(-1.0f);
  for (int l = 0; l < links_; ++l) {
    if (!(F.g.two_state_mask >> l & 1U) || trace_[0] < 0) continue;
    const unsigned chosen = out.mask >> l & 1U;
    float alt = kInf;
    for (std::size_t i = 1; i < trace_.size(); ++i)
      if ((mask_of(trace_[i]) >> l & 1U) != chosen) alt = std::min(alt, trace_cost_[i]);
    out.sign_margin[l] = alt - best;
    out.sign_confidence[l] =
        alt - best < kConfidenceMarginKnots.back()
            ? confidence_at(config_.confidence_by_margin, alt - best)
            : config_.confidence_by_link[static_cast<std::size_t>(config_.body)]
                                        [static_cast<std::size_t>(l)];
  }
}

}  // namespace mocap::flip
