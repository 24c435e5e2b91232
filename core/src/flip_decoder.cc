// FlipDecoder: layered-graph Viterbi over flip masks (paper §4.3), online with a fixed lag.
//
// Layer k holds the candidate poses of frame k. For a first-order cost a node is a pose; for a
// second-order cost a node is a pose together with the flips that led into it from frame k-1,
// which makes the second-order cost an exact first-order one over nodes.
//
// Transitions. A link's sign can only change between two frames if it passes near the image
// plane, so the predecessor of a pose differs from it only in a few "variable" links V: links
// allowed to flip (both frames two-state, |dz(k-1)| + |dz(k)| within reach of one frame's motion)
// and links that were two-state in frame k-1 but lie in the plane in frame k (any sign may enter
// the plane). pred = (mask & A) ^ s with A the links two-state in both frames and s a subset of V.
// The fast decoder visits only those 2^|V| predecessors and adds up per-branch cost tables; the
// exhaustive one scores every pair of nodes in full. Both use the same gating, so they solve the
// same problem and, with the same tie-break (lowest predecessor index), return the same path.
//
// The parts, a file each: flip_decoder_graph.h (layers, nodes, the cost over a window of layers,
// the tie-break), flip_decoder_gating.cc (the variable links V of a transition),
// flip_decoder_fast.cc and flip_decoder_exhaustive.cc (the two searches),
// flip_decoder_reacquire.cc (the re-acquisition layer) and flip_decoder_readout.cc (a final
// frame's pose, confidences and depths). This file: the public class and the online step.
#include "mocap/core/flip_decoder.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "flip_decoder_exhaustive.h"
#include "flip_decoder_fast.h"
#include "flip_decoder_gating.h"
#include "flip_decoder_graph.h"
#include "flip_decoder_reacquire.h"
#include "flip_decoder_readout.h"
#include "mocap/core/candidates.h"
#include "mocap/core/check.h"
#include "mocap/core/evidence_cost.h"
#include "mocap/core/link_lengths.h"

namespace mocap {
namespace {

using flip::kInf;
using flip::kMaxPoses;

constexpr int kMaxUnary = 8;

// The configuration as the decoder keeps it: checked before any buffer is sized, the geometry
// told the body and the noise.
DecoderConfig checked(const DecoderConfig& c) {
  MOCAP_CHECK(c.lag >= 0, "lag must be >= 0");
  MOCAP_CHECK(c.fps > 0, "fps must be > 0");
  MOCAP_CHECK(c.max_flips_per_transition >= 0 && c.max_flips_per_transition <= flip::kMaxVariable,
              "max_flips_per_transition out of range");
  MOCAP_CHECK(c.reacquire_nats >= 0, "reacquire_nats must be >= 0 (infinity: off)");
  DecoderConfig out = c;
  out.geometry.body = c.body;
  out.geometry.noise_px = c.noise_px;
  return out;
}

int node_cap(const DecoderConfig& c) { return std::max(c.max_layer_nodes, 1); }
int pose_cap(const DecoderConfig& c) { return std::min(kMaxPoses, node_cap(c)); }
// Nodes per pose at most: 2^max_flips_per_transition for second-order costs.
int block_max(const DecoderConfig& c, int order) {
  return order == 2 ? 1 << c.max_flips_per_transition : 1;
}

}  // namespace

struct FlipDecoder::Impl {
  explicit Impl(const DecoderConfig& c);

  void push_frame(const Joints2& px, const ImageEvidence* evidence);
  void build_layer(flip::Layer& L, const Joints2& px, const ImageEvidence* evidence);
  void finalize(std::int64_t newest, std::int64_t frame, PoseEstimate& out) {
    readout.finalize(ring, newest, frame, lengths.lengths(), reach.on, out);
  }
  flip::SearchContext context() { return {config, cost, ring, lengths.lengths(), stats}; }

  DecoderConfig config;
  LinkLengthEstimator lengths;

  // A frame's candidate poses, and the costs on single poses added to each.
  struct Candidates {
    CandidateGenerator generator;
    std::vector<FlipMask> scratch;  // sized once
  } candidates;
  struct PoseCosts {
    std::array<const UnaryCost*, kMaxUnary> list{};
    int count = 0;
    ScaleCueCost scale_cues;  // the frame's scale cues, tabulated per mask
  } pose_costs;
  // The known first pose (set_initial_pose).
  struct KnownStart {
    bool set = false;
    FlipMask mask = 0;
    std::uint16_t known = 0;  // links whose initial sign is known (out of the plane)
  } start;

  // The graph: the last layers, and the transition cost over their windows.
  flip::WindowCost cost;
  flip::LayerRing ring;
  std::int64_t pushed = 0;     // frames pushed
  std::int64_t finalized = 0;  // frames handed out
  DecoderStats stats;

  // The searches and the readout, each with buffers of its own, sized once.
  flip::Reacquisition reach;
  flip::FastSearch fast;
  flip::PathReadout readout;
};

FlipDecoder::Impl::Impl(const DecoderConfig& c)
    : config(checked(c)),
      lengths(c.body, c.noise_px),
      candidates{CandidateGenerator(CandidateOptions{c.body, c.joint_limits, c.collisions}),
                 std::vector<FlipMask>(static_cast<std::size_t>(pose_cap(c)))},
      cost(config),
      reach(config, block_max(config, cost.order()), node_cap(config)),
      fast(config, cost),
      readout(config, node_cap(config)) {
  const std::size_t ring_layers = c.batch ? 3 : static_cast<std::size_t>(std::max(c.lag + 1, 3));
  ring.layers.resize(ring_layers);
  const int nodes = std::min(node_cap(c), pose_cap(c) * block_max(c, cost.order()));
  for (flip::Layer& L : ring.layers) {
    L.masks.reserve(static_cast<std::size_t>(pose_cap(c)));
    L.unary.reserve(static_cast<std::size_t>(pose_cap(c)));
    L.nodes.reserve(static_cast<std::size_t>(nodes));
  }
}

void FlipDecoder::Impl::build_layer(flip::Layer& L, const Joints2& px,
                                    const ImageEvidence* evidence) {
  if (!lengths.known()) lengths.observe(px);
  L.frame = pushed;
  L.g = make_geometry(px, lengths.lengths(), config.geometry);
  bool truncated = false;
  bool relaxed = false;
  int n = candidates.generator.generate(L.g, L.g.height_px, candidates.scratch, truncated, relaxed);
  if (truncated) ++stats.overflow_frames;
  if (relaxed) ++stats.relaxed_frames;
  if (pushed == 0 && start.set) {
    // Keep only the poses that agree with the known signs.
    const std::uint16_t known = start.known & L.g.two_state_mask;
    int kept = 0;
    for (int i = 0; i < n; ++i)
      if (((candidates.scratch[i] ^ start.mask) & known) == 0)
        candidates.scratch[kept++] = candidates.scratch[i];
    if (kept == 0) {  // the known pose breaks a constraint: trust the known pose
      candidates.scratch[0] = static_cast<FlipMask>(start.mask & L.g.two_state_mask);
      kept = 1;
    }
    n = kept;
  }
  L.masks.assign(candidates.scratch.begin(), candidates.scratch.begin() + n);
  L.poses = n;
  L.unary.assign(static_cast<std::size_t>(n), 0.0f);
  const bool cues = evidence != nullptr && evidence->cue_count > 0;
  const bool scale = evidence != nullptr && evidence->scale_cue_count > 0;
  if (scale)
    pose_costs.scale_cues.prepare(L.g, *evidence, config.body, std::sqrt(2.0f) * config.noise_px);
  if (pose_costs.count > 0 || cues || scale) {
    // Tabulated costs need no pose per candidate; build it only for the others and the cues.
    bool need_pose = cues;
    for (int i = 0; i < pose_costs.count; ++i) {
      if (pose_costs.list[i]->by_mask()) {
        pose_costs.list[i]->prepare(L.g);
      } else {
        need_pose = true;
      }
    }
    Joints3 pose{};
    for (int p = 0; p < n; ++p) {
      if (need_pose) pose = pose_from_mask(L.g, L.masks[p], config.body);
      float u = 0;
      for (int i = 0; i < pose_costs.count; ++i)
        u += pose_costs.list[i]->by_mask() ? pose_costs.list[i]->mask_cost(L.masks[p])
                                           : pose_costs.list[i]->cost(pose, L.g);
      if (cues) u += occlusion_cost(pose, *evidence, config.body, config.evidence_softness_px);
      if (scale) u += config.scale_evidence_weight * pose_costs.scale_cues.cost(L.masks[p]);
      L.unary[p] = u;
    }
  }
}

void FlipDecoder::Impl::push_frame(const Joints2& px, const ImageEvidence* evidence) {
  if (config.batch && pushed >= ring.size()) ring.layers.emplace_back();
  flip::Layer& cur = ring.at(pushed);
  build_layer(cur, px, evidence);
  cur.nodes.clear();
  if (pushed == 0) {
    cur.in = flip::Transition{};
    cur.block = 1;
    for (int p = 0; p < cur.poses; ++p) cur.nodes.push_back({cur.unary[p], -1});
  } else {
    const flip::SearchContext ctx = context();
    flip::choose_transition(ring.at(pushed - 1), cur, ctx, reach.on);
    cur.block = cost.order() == 2 ? 1 << cur.in.count : 1;
    if (config.batch) cur.nodes.reserve(static_cast<std::size_t>(cur.poses * cur.block));
    if (config.decoder == DecoderKind::fast) {
      fast.score(cur, ctx, reach);
    } else {
      flip::score_exhaustive(cur, ctx, reach);
    }
  }
  // Costs relative to the layer's cheapest node: sums over a long take would otherwise grow
  // until float steps swamp one frame's costs (and the re-acquisition keys need them bounded).
  float lowest = kInf;
  for (const flip::Node& n : cur.nodes) lowest = std::min(lowest, n.cost);
  if (lowest < kInf) {
    for (flip::Node& n : cur.nodes) n.cost -= lowest;
    stats.path_cost += lowest;
  }
  stats.nodes += static_cast<std::int64_t>(cur.nodes.size());
  ++stats.frames;
  ++pushed;
}

FlipDecoder::FlipDecoder(const DecoderConfig& config) : impl_(std::make_unique<Impl>(config)) {}
FlipDecoder::~FlipDecoder() = default;

void FlipDecoder::set_initial_pose(const Joints3& pose) {
  MOCAP_CHECK(impl_->pushed == 0, "set_initial_pose() after push()");
  impl_->lengths.set_known(pose);
  auto& start = impl_->start;
  start.set = true;
  start.mask = mask_from_pose(pose, impl_->config.body);
  impl_->readout.carried_signs = start.mask;
  start.known = 0;
  for (int l = 0; l < link_count(impl_->config.body); ++l) {
    const float dz = pose[index(kLinks[l].child)].z() - pose[index(kLinks[l].parent)].z();
    const float length = impl_->lengths.lengths().px[l];
    if (std::abs(dz) >= impl_->config.geometry.plane_fraction * length)
      start.known = static_cast<std::uint16_t>(start.known | 1U << l);
  }
}

void FlipDecoder::set_known_lengths(const LinkLengths& lengths) {
  MOCAP_CHECK(impl_->pushed == 0, "set_known_lengths() after push()");
  impl_->lengths.set_known(lengths);
}

void FlipDecoder::add_unary_cost(const UnaryCost* cost) {
  MOCAP_CHECK(impl_->pushed == 0, "add_unary_cost() after push()");
  auto& costs = impl_->pose_costs;
  MOCAP_CHECK(costs.count < kMaxUnary, "too many unary costs");
  costs.list[static_cast<std::size_t>(costs.count++)] = cost;
}

bool FlipDecoder::push(const Joints2& px, PoseEstimate& out) { return push(px, nullptr, out); }

bool FlipDecoder::push(const Joints2& px, const ImageEvidence* evidence, PoseEstimate& out) {
  impl_->push_frame(px, evidence);
  if (impl_->config.batch) return false;
  const std::int64_t newest = impl_->pushed - 1;
  if (newest - impl_->finalized < impl_->config.lag) return false;
  impl_->finalize(newest, impl_->finalized++, out);
  return true;
}

bool FlipDecoder::flush(PoseEstimate& out) {
  if (impl_->finalized >= impl_->pushed) return false;
  impl_->finalize(impl_->pushed - 1, impl_->finalized++, out);
  return true;
}

const DecoderConfig& FlipDecoder::config() const { return impl_->config; }
const DecoderStats& FlipDecoder::stats() const { return impl_->stats; }
const LinkLengths& FlipDecoder::lengths() const { return impl_->lengths.lengths(); }

std::optional<CostKind> cost_from_name(std::string_view name) {
  for (CostKind c : {CostKind::depth_change, CostKind::velocity, CostKind::angular, CostKind::hmm})
    if (cost_name(c) == name) return c;
  return std::nullopt;
}

std::string_view cost_name(CostKind cost) {
  switch (cost) {
    case CostKind::depth_change: return "depth_change";
    case CostKind::velocity: return "velocity";
    case CostKind::angular: return "angular";
    case CostKind::hmm: return "hmm";
  }
  return "?";
}

std::optional<DecoderKind> decoder_from_name(std::string_view name) {
  if (name == "fast") return DecoderKind::fast;
  if (name == "exhaustive") return DecoderKind::exhaustive;
  return std::nullopt;
}

}  // namespace mocap
