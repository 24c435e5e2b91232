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
#include "mocap/core/flip_decoder.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <vector>

#include "mocap/core/candidates.h"
#include "mocap/core/check.h"
#include "mocap/core/costs.h"
#include "mocap/core/depth_model.h"
#include "mocap/core/evidence_cost.h"
#include "mocap/core/link_lengths.h"

namespace mocap {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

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
constexpr int kMaxVariable = 8;  // hard bound on |V| (tables and blocks are sized by it)
constexpr int kMaxPoses = 1 << kMaxLinks;
constexpr int kMaxUnary = 8;
// Nodes further than this above the best are left out of the confidence (their odds are < 1e-9).
constexpr float kConfidenceMargin = 20.0f;
// Batch decoding smooths depth over at most this many frames ahead (the rest adds nothing).
constexpr int kBatchDepthWindow = 32;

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

}  // namespace

// The confidence table (DecoderConfig::confidence_by_margin) at a margin: linear between knots,
// the last value beyond the last knot (and for an infinite margin).
static float confidence_at(const std::array<float, 8>& table, float margin) {
  const auto& k = kConfidenceMarginKnots;
  if (!(margin < k.back())) return table.back();
  if (margin <= k.front()) return table.front();
  std::size_t i = 1;
  while (margin > k[i]) ++i;
  const float t = (margin - k[i - 1]) / (k[i] - k[i - 1]);
  return table[i - 1] + t * (table[i] - table[i - 1]);
}

struct FlipDecoder::Impl {
  explicit Impl(const DecoderConfig& c);

  void push_frame(const Joints2& px, const ImageEvidence* evidence);
  void build_layer(Layer& L, const Joints2& px, const ImageEvidence* evidence);
  void choose_transition(const Layer& prev, Layer& cur);
  void score_fast(Layer& cur);
  void score_exhaustive(Layer& cur);
  void build_reach(const Layer& prev, const Layer& cur);
  void build_tables(const Layer& cur);
  std::size_t table_index(int m, int sb, int pb) const;
  int window(const Layer& cur, const Layer*& p1, const Layer*& p2) const;
  float branch_window_cost(int b, const Layer* const ls[3], const FlipMask masks[3],
                           int count) const;
  void index_poses(const Layer& L);
  int sum_order(const Layer& cur, std::array<int, kBranchCount>& branches) const;
  int find_pose(FlipMask mask) const;
  // The predecessor mask of `mask` under subset s of the transition into `cur`.
  static FlipMask pred_mask(const Layer& cur, FlipMask mask, int s) {
    return static_cast<FlipMask>((mask & cur.in.same) ^ cur.in.bits[s]);
  }
  void finalize(std::int64_t newest, std::int64_t frame, PoseEstimate& out);

  Layer& layer(std::int64_t k) { return ring[static_cast<std::size_t>(k % ring_size())]; }
  const Layer& layer(std::int64_t k) const {
    return ring[static_cast<std::size_t>(k % ring_size())];
  }
  std::int64_t ring_size() const { return static_cast<std::int64_t>(ring.size()); }

  DecoderConfig config;
  int order = 0;
  int links;
  std::unique_ptr<TransitionCost> cost;
  CandidateGenerator generator;
  LinkLengthEstimator lengths;
  std::array<const UnaryCost*, kMaxUnary> unary{};
  int unary_count = 0;
  ScaleCueCost scale_cues;  // the frame's scale cues, tabulated per mask
  bool has_initial = false;
  FlipMask initial_mask = 0;
  std::uint16_t initial_known = 0;  // links whose initial sign is known (out of the plane)
  // The last output sign of every link, for links that lie in the plane in a frame. Without a
  // known first pose, links start toward the camera.
  FlipMask carried_signs = static_cast<FlipMask>((1U << kMaxLinks) - 1);

  std::vector<Layer> ring;
  std::int64_t pushed = 0;     // frames pushed
  std::int64_t finalized = 0;  // frames handed out
  DecoderStats stats;

  // Scratch, sized once.
  std::vector<FlipMask> candidates;
  std::vector<std::int32_t> pose_index;  // mask -> pose index in the previous layer
  std::vector<std::uint32_t> pose_stamp;
  std::uint32_t stamp = 0;
  std::array<std::vector<float>, kBranchCount> tables;
  std::array<BranchSpan, kBranchCount> spans{};
  std::array<std::array<std::int8_t, kMaxBranchLinks>, kBranchCount> local_parent{};
  std::vector<std::uint32_t> sub_offset;  // per subset and branch: offset in a table row
  // Re-acquisition (config.reacquire_nats finite): every predecessor the transition into the
  // current layer can name (index slot * block + subset), seen through any set of sign changes
  // of links two-state in both frames: its cost and the actual node behind it, as one reach_key.
  // A mask's slot is its two-state bits packed together (bit j: the j-th two-state link of the
  // previous frame), so that each pass of the transform runs over contiguous blocks.
  bool reacquire = false;
  std::vector<std::int32_t> reach_slot;  // mask -> slot, for the sub-masks of the two-state links
  std::vector<std::int64_t> reach_keys;  // reach_key: cost and node, kNone for none
  std::vector<float> reach_cost;         // the cost of each key, as the search adds it up
  std::int64_t reacquire_step = 0;       // reach_key::step(reacquire_nats)
  std::vector<std::int32_t> trace;       // confidence: current ancestor of each candidate
  std::vector<float> trace_cost;
  // Continuous depth: the smoother and its window of observations along the best path.
  DepthSmoother depth;
  std::vector<LinkDepthObservation> depth_obs;
  std::vector<FlipMask> path_masks;  // best path's mask per frame, frame .. newest
  std::array<LinkDepth, kMaxLinks> depth_out{};
};

FlipDecoder::Impl::Impl(const DecoderConfig& c)
    : config(c),
      links(link_count(c.body)),
      cost(make_cost(c.cost, CostParams{1.0f / c.fps, c.noise_px, 0.6f, 6.0f})),
      generator(CandidateOptions{c.body, c.joint_limits, c.collisions}),
      lengths(c.body, c.noise_px),
      depth(link_count(c.body), c.batch ? kBatchDepthWindow : std::max(c.lag + 1, 1),
            DepthModelParams{c.noise_px, 1.0f / c.fps, 45.0f, 3}) {
  MOCAP_CHECK(c.lag >= 0, "lag must be >= 0");
  MOCAP_CHECK(c.fps > 0, "fps must be > 0");
  MOCAP_CHECK(c.max_flips_per_transition >= 0 && c.max_flips_per_transition <= kMaxVariable,
              "max_flips_per_transition out of range");
  MOCAP_CHECK(c.reacquire_nats >= 0, "reacquire_nats must be >= 0 (infinity: off)");
  order = cost->order();
  config.geometry.body = c.body;
  config.geometry.noise_px = c.noise_px;
  const int block_max = order == 2 ? 1 << c.max_flips_per_transition : 1;
  const int node_cap = std::max(c.max_layer_nodes, 1);
  const int pose_cap = std::min(kMaxPoses, node_cap);
  const std::size_t ring_layers = c.batch ? 3 : static_cast<std::size_t>(std::max(c.lag + 1, 3));
  ring.resize(ring_layers);
  for (Layer& L : ring) {
    L.masks.reserve(static_cast<std::size_t>(pose_cap));
    L.unary.reserve(static_cast<std::size_t>(pose_cap));
    L.nodes.reserve(static_cast<std::size_t>(std::min(node_cap, pose_cap * block_max)));
  }
  candidates.resize(static_cast<std::size_t>(pose_cap));
  pose_index.resize(kMaxPoses);
  pose_stamp.resize(kMaxPoses, 0);
  for (int b = 0; b < kBranchCount; ++b) {
    spans[b] = branch_span(static_cast<Branch>(b), c.body);
    for (int i = 0; i < spans[b].count; ++i) {
      const Joint parent = kLinks[spans[b].first + i].parent;
      const int parent_link = link_to(parent);
      local_parent[b][i] =
          static_cast<std::int8_t>(parent_link < 0 ? -1 : parent_link - spans[b].first);
    }
    // Table: [local mask][subset at k][second order: the previous node's subset (build_tables)].
    const std::size_t width = std::size_t{1} << c.max_flips_per_transition;
    tables[b].resize((std::size_t{1} << spans[b].count) * width * (order == 2 ? width : 1));
  }
  reacquire = std::isfinite(c.reacquire_nats);
  if (reacquire) {
    const std::size_t n = (std::size_t{1} << links) * static_cast<std::size_t>(block_max);
    reach_slot.resize(kMaxPoses);
    MOCAP_CHECK(node_cap < (1 << reach_key::kNodeBits), "max_layer_nodes must be < 2^24");
    reach_keys.resize(n);
    reach_cost.resize(n);
    reacquire_step = reach_key::step(c.reacquire_nats);
  }
  sub_offset.resize(std::size_t{kBranchCount} << kMaxVariable);
  trace.reserve(static_cast<std::size_t>(node_cap));
  trace_cost.reserve(static_cast<std::size_t>(node_cap));
  depth_obs.resize(static_cast<std::size_t>(depth.window() * links));
  path_masks.resize(static_cast<std::size_t>(depth.window()));
}

void FlipDecoder::Impl::build_layer(Layer& L, const Joints2& px, const ImageEvidence* evidence) {
  if (!lengths.known()) lengths.observe(px);
  L.frame = pushed;
  L.g = make_geometry(px, lengths.lengths(), config.geometry);
  bool truncated = false;
  bool relaxed = false;
  int n = generator.generate(L.g, L.g.height_px, candidates, truncated, relaxed);
  if (truncated) ++stats.overflow_frames;
  if (relaxed) ++stats.relaxed_frames;
  if (pushed == 0 && has_initial) {
    // Keep only the poses that agree with the known signs.
    const std::uint16_t known = initial_known & L.g.two_state_mask;
    int kept = 0;
    for (int i = 0; i < n; ++i)
      if (((candidates[i] ^ initial_mask) & known) == 0) candidates[kept++] = candidates[i];
    if (kept == 0) {  // the known pose breaks a constraint: trust the known pose
      candidates[0] = static_cast<FlipMask>(initial_mask & L.g.two_state_mask);
      kept = 1;
    }
    n = kept;
  }
  L.masks.assign(candidates.begin(), candidates.begin() + n);
  L.poses = n;
  L.unary.assign(static_cast<std::size_t>(n), 0.0f);
  const bool cues = evidence != nullptr && evidence->cue_count > 0;
  const bool scale = evidence != nullptr && evidence->scale_cue_count > 0;
  if (scale) scale_cues.prepare(L.g, *evidence, config.body, std::sqrt(2.0f) * config.noise_px);
  if (unary_count > 0 || cues || scale) {
    // Tabulated costs need no pose per candidate; build it only for the others and the cues.
    bool need_pose = cues;
    for (int i = 0; i < unary_count; ++i) {
      if (unary[i]->by_mask()) {
        unary[i]->prepare(L.g);
      } else {
        need_pose = true;
      }
    }
    Joints3 pose{};
    for (int p = 0; p < n; ++p) {
      if (need_pose) pose = pose_from_mask(L.g, L.masks[p], config.body);
      float u = 0;
      for (int i = 0; i < unary_count; ++i)
        u += unary[i]->by_mask() ? unary[i]->mask_cost(L.masks[p]) : unary[i]->cost(pose, L.g);
      if (cues) u += occlusion_cost(pose, *evidence, config.body, config.evidence_softness_px);
      if (scale) u += config.scale_evidence_weight * scale_cues.cost(L.masks[p]);
      L.unary[p] = u;
    }
  }
}

void FlipDecoder::Impl::choose_transition(const Layer& prev, Layer& cur) {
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
  const float dt = 1.0f / config.fps;
  for (int l = 0; l < links; ++l) {
    if (!(t.same >> l & 1U)) continue;
    const float length = lengths.lengths().px[l];
    const float reach =
        config.max_angular_speed * dt * length + 2.0f * std::sqrt(2.0f * length * config.noise_px);
    const float through = prev.g.dz[l] + cur.g.dz[l];
    if (through <= reach) flippable[nf++] = {through, l};
  }
  std::sort(flippable.begin(), flippable.begin() + nf);
  int budget = config.max_flips_per_transition - std::popcount(variable);
  // Second-order nodes multiply by 2^|V|: shrink V until a layer fits its capacity.
  const auto fits = [&](int bits) {
    return order == 1 || static_cast<std::size_t>(cur.poses) << bits <= cur.nodes.capacity() ||
           config.batch;
  };
  while (budget > 0 && !fits(std::popcount(variable) + budget)) --budget;
  if (nf > std::max(budget, 0)) ++stats.capped_flip_frames;
  for (int i = 0; i < nf && i < budget; ++i)
    variable = static_cast<std::uint16_t>(variable | 1U << flippable[i].second);
  // Too many links entering the plane at once (rare), or a second-order layer that would not
  // fit: the highest links are fixed. A fixed flippable link keeps its sign; a fixed link that
  // enters the plane is taken to come from its away-from-camera sign. Either way the tables
  // and layers stay within the sizes allocated at start-up.
  while (std::popcount(variable) > config.max_flips_per_transition ||
         (std::popcount(variable) > 0 && !fits(std::popcount(variable)))) {
    const int last = 15 - std::countl_zero(variable);
    variable = static_cast<std::uint16_t>(variable & ~(1U << last));
    ++stats.capped_flip_frames;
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
    int shift = 0, width = 0;
    for (int i = 0; i < t.count; ++i) {
      const int l = t.links[i];
      if (l < spans[b].first)
        ++shift;
      else if (l < spans[b].first + spans[b].count)
        ++width;
    }
    t.shift[b] = shift;
    t.width[b] = width;
  }
}

// One branch's share of the cost of poses masks[0..count) (oldest first) in layers[0..count).
float FlipDecoder::Impl::branch_window_cost(int b, const Layer* const ls[3],
                                            const FlipMask masks[3], int count) const {
  const BranchSpan span = spans[b];
  if (span.count == 0 || count < order + 1) return 0.0f;  // no history yet for this cost
  std::array<std::array<Eigen::Vector3f, kMaxBranchLinks>, 3> vec;
  BranchWindow w;
  w.links = span.count;
  w.parent = local_parent[b].data();
  w.length = &lengths.lengths().px[span.first];
  w.frame_count = count;
  w.height_px = ls[count - 1]->g.height_px;
  for (int f = 0; f < count; ++f) {
    for (int i = 0; i < span.count; ++i) {
      const int l = span.first + i;
      vec[f][i] =
          Eigen::Vector3f(ls[f]->g.d2[l].x(), ls[f]->g.d2[l].y(), signed_dz(ls[f]->g, masks[f], l));
    }
    w.frames[f] = vec[f].data();
  }
  return cost->branch_cost(w);
}

// The window of a transition into `cur`: two layers for first order, three for second order.
int FlipDecoder::Impl::window(const Layer& cur, const Layer*& p1, const Layer*& p2) const {
  p1 = cur.frame >= 1 ? &layer(cur.frame - 1) : nullptr;
  p2 = cur.frame >= 2 ? &layer(cur.frame - 2) : nullptr;
  return order == 1 ? (p1 ? 2 : 0) : (p2 ? 3 : 0);
}

void FlipDecoder::Impl::build_tables(const Layer& cur) {
  const Layer* p1 = nullptr;
  const Layer* p2 = nullptr;
  const int count = window(cur, p1, p2);
  const Layer& prev = *p1;
  for (int b = 0; b < kBranchCount; ++b) {
    const BranchSpan span = spans[b];
    if (span.count == 0) continue;
    const auto local_mask = static_cast<std::uint16_t>((1U << span.count) - 1);
    const auto two = static_cast<std::uint16_t>((cur.g.two_state_mask >> span.first) & local_mask);
    const int ws = 1 << cur.in.width[b];
    const int wp = order == 2 ? 1 << prev.in.width[b] : 1;
    // Every local mask the branch can take in this frame: the sub-masks of its two-state bits.
    std::uint16_t m = 0;
    while (true) {
      const auto full = static_cast<FlipMask>(m << span.first);
      for (int sb = 0; sb < ws; ++sb) {
        const FlipMask m1 = pred_mask(cur, full, sb << cur.in.shift[b]);
        std::array<float, 1 << kMaxVariable> by_pb{};
        for (int pb = 0; pb < wp; ++pb) {
          if (order == 1) {
            const Layer* ls[3] = {&prev, &cur, nullptr};
            const FlipMask ms[3] = {m1, full, 0};
            by_pb[pb] = branch_window_cost(b, ls, ms, count);
          } else {
            const FlipMask m2 = count ? pred_mask(prev, m1, pb << prev.in.shift[b]) : 0;
            const Layer* ls[3] = {p2, &prev, &cur};
            const FlipMask ms[3] = {m2, m1, full};
            by_pb[pb] = branch_window_cost(b, ls, ms, count);
          }
        }
        // A branch whose links changed in the previous transition: its row is laid out by the
        // previous node's whole subset, so that the search reads it in order (contiguous).
        float* row = &tables[b][table_index(m, sb, 0)];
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

std::size_t FlipDecoder::Impl::table_index(int m, int sb, int pb) const {
  const std::size_t width = std::size_t{1} << config.max_flips_per_transition;
  return (static_cast<std::size_t>(m) * width + static_cast<std::size_t>(sb)) *
             (order == 2 ? width : 1) +
         static_cast<std::size_t>(pb);
}

void FlipDecoder::Impl::index_poses(const Layer& L) {
  ++stamp;
  for (int p = 0; p < L.poses; ++p) {
    pose_index[L.masks[p]] = p;
    pose_stamp[L.masks[p]] = stamp;
  }
}

int FlipDecoder::Impl::find_pose(FlipMask mask) const {
  return pose_stamp[mask] == stamp ? pose_index[mask] : -1;
}

// Relaxes `best` with predecessor `index` at `value`; ties go to the lowest index, in both
// decoders, so that they return the same path.
static inline void relax(float value, std::int32_t index, float& best, std::int32_t& best_index) {
  if (value < best || (value == best && index < best_index && value < kInf)) {
    best = value;
    best_index = index;
  }
}

// With re-acquisition, ties in the total go to the lower key (the predecessor whose own cost is
// lower, then the lowest index): the order that taking the best predecessor of each named one
// first (the fast decoder) and comparing every pair at once (the exhaustive one) both give.
static inline void relax_key(float value, std::int64_t key, float& best, std::int64_t& best_key) {
  if (value < best || (value == best && value < kInf && key < best_key)) {
    best = value;
    best_key = key;
  }
}

// One step of the re-acquisition transform: entries a[i] and d[i] differ in one link's sign,
// so each may be reached from the other at c. It took about a quarter of a full-body frame
// (perf, share 0.5). The 64-bit minimum vectorises with AVX2 only, so x86-64 builds carry an
// AVX2 clone chosen at load time (baseline x86-64 has no 64-bit compare); aarch64's NEON has one.
#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target_clones("avx2", "default")))
#endif
static void
cross_relax(std::int64_t* a, std::int64_t* d, std::size_t n, std::int64_t c) {
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t xa = a[i], xd = d[i];
    a[i] = std::min(xa, xd + c);
    d[i] = std::min(xd, xa + c);
  }
}

// The re-acquisition layer: for every mask q over the previous frame's two-state links and
// every predecessor subset, the cheapest previous node that differs from q only in links
// two-state in both frames (at reacquire_nats per differing link) and in forgotten links (at no
// cost: Transition::forgotten), at its cost plus those. A distance
// transform on the hypercube, one pass per such link (in increasing order, as the exhaustive
// decoder adds the costs); ties to the lowest node index.
void FlipDecoder::Impl::build_reach(const Layer& prev, const Layer& cur) {
  const auto bp = static_cast<std::size_t>(prev.block);
  const unsigned two = prev.g.two_state_mask;
  const std::size_t slots = std::size_t{1} << std::popcount(two);
  // Sub-masks of `two` in increasing order get slots 0, 1, 2, ...: packing the bits keeps order.
  unsigned m = 0;
  for (std::size_t q = 0; q < slots; ++q, m = ((m | ~two) + 1) & two)
    reach_slot[m] = static_cast<std::int32_t>(q);
  std::fill_n(reach_keys.begin(), slots * bp, reach_key::kNone);
  for (int p = 0; p < prev.poses; ++p) {
    const std::size_t row =
        static_cast<std::size_t>(reach_slot[prev.masks[static_cast<std::size_t>(p)]]) * bp;
    for (std::size_t sp = 0; sp < bp; ++sp) {
      const std::size_t node = static_cast<std::size_t>(p) * bp + sp;
      if (!(prev.nodes[node].cost < kInf)) continue;
      reach_keys[row + sp] =
          reach_key::make(prev.nodes[node].cost, static_cast<std::int32_t>(node));
    }
  }
  for (int l = 0; l < links; ++l) {
    const bool forgotten = cur.in.forgotten >> l & 1U;
    if (!(cur.in.same >> l & 1U) && !forgotten) continue;
    const std::int64_t c = forgotten ? 0 : reacquire_step;
    // Link l is slot bit j: the pairs (q, q + 2^j) are two runs of 2^j * bp entries apart.
    const std::size_t run = (std::size_t{1} << std::popcount(two & ((1U << l) - 1))) * bp;
    for (std::size_t base = 0; base < slots * bp; base += 2 * run) {
      std::int64_t* a = &reach_keys[base];
      cross_relax(a, a + run, run, c);
    }
  }
  for (std::size_t i = 0; i < slots * bp; ++i) reach_cost[i] = reach_key::cost(reach_keys[i]);
}

// Branches in the order their costs are added up, in both decoders (so that both get the same
// floating-point sums): those whose links cannot change in the previous transition first, as
// their terms do not depend on the predecessor node and can be added once per node.
int FlipDecoder::Impl::sum_order(const Layer& cur, std::array<int, kBranchCount>& branches) const {
  const Layer& prev = layer(cur.frame - 1);
  int fixed = 0;
  int n = 0;
  for (int pass = 0; pass < 2; ++pass) {
    for (int b = 0; b < kBranchCount; ++b) {
      if (spans[b].count == 0) continue;
      const bool varies = order == 2 && prev.in.width[b] > 0;
      if (varies == (pass == 1)) branches[n++] = b;
    }
    if (pass == 0) fixed = n;
  }
  for (int i = n; i < kBranchCount; ++i) branches[i] = -1;
  return fixed;
}

void FlipDecoder::Impl::score_fast(Layer& cur) {
  const Layer& prev = layer(cur.frame - 1);
  build_tables(cur);
  if (reacquire) {
    build_reach(prev, cur);
  } else {
    index_poses(prev);
  }
  std::array<int, kBranchCount> branches{};
  const int fixed = sum_order(cur, branches);
  int varying = 0;
  while (fixed + varying < kBranchCount && branches[fixed + varying] >= 0) ++varying;
  const int bp = prev.block;
  const int n_sub = 1 << cur.in.count;
  // Table rows without multiplications in the loops: a pose's row start per branch, and per
  // subset each branch's offset within it.
  const std::size_t width = std::size_t{1} << config.max_flips_per_transition;
  const std::size_t inner = order == 2 ? width : 1;
  for (int sb = 0; sb < n_sub; ++sb)
    for (int b = 0; b < kBranchCount; ++b)
      sub_offset[static_cast<std::size_t>(sb * kBranchCount + b)] =
          static_cast<std::uint32_t>(static_cast<std::size_t>(cur.in.sub(sb, b)) * inner);
  std::array<const float*, kBranchCount> rows{};
  std::array<const float*, kBranchCount> pose_rows{};
  std::array<float, 1 << kMaxVariable> t{};  // per predecessor subset: the transition's cost
  for (int p = 0; p < cur.poses; ++p) {
    const FlipMask mask = cur.masks[p];
    for (int b = 0; b < kBranchCount; ++b) {
      const auto mb =
          static_cast<std::size_t>((mask >> spans[b].first) & ((1 << spans[b].count) - 1));
      pose_rows[b] = tables[b].data() + mb * width * inner;
    }
    // First order: one node per pose, best over every subset. Second order: one node per subset.
    float best1 = kInf;
    std::int64_t best1_key = reach_key::kNone;
    std::int32_t best1_index = -1;
    for (int s = 0; s < n_sub; ++s) {
      const FlipMask named = pred_mask(cur, mask, s);
      // The predecessor's row: its slot in the re-acquisition layer, or its pose index.
      const int q = reacquire ? reach_slot[named] : find_pose(named);
      float best = kInf;
      std::int64_t best_key = reach_key::kNone;
      std::int32_t best_index = -1;
      if (q >= 0) {
        const std::uint32_t* offset = &sub_offset[static_cast<std::size_t>(s * kBranchCount)];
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
          const float* reached = &reach_cost[row];
          const std::int64_t* keys = &reach_keys[row];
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
      if (order == 2) {
        cur.nodes.push_back({best + cur.unary[p], best_index});
      } else if (reacquire) {
        relax_key(best, best_key, best1, best1_key);
        best1_index = reach_key::node(best1_key);
      } else {
        relax(best, best_index, best1, best1_index);
      }
    }
    if (order == 1) cur.nodes.push_back({best1 + cur.unary[p], best1_index});
  }
}

void FlipDecoder::Impl::score_exhaustive(Layer& cur) {
  const Layer* p1 = nullptr;
  const Layer* p2 = nullptr;
  const int count = window(cur, p1, p2);
  const Layer& prev = *p1;
  const int n_sub = order == 2 ? 1 << cur.in.count : 1;
  const auto prev_nodes = static_cast<std::int32_t>(prev.nodes.size());
  std::array<int, kBranchCount> branches{};
  sum_order(cur, branches);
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
      if (b >= 0) t += branch_window_cost(b, ls, ms, count);
    ++stats.transitions;
    return t;
  };
  for (int p = 0; p < cur.poses; ++p) {
    const FlipMask mask = cur.masks[p];
    for (int s = 0; s < n_sub; ++s) {
      float best = kInf;
      std::int64_t best_key = reach_key::kNone;
      std::int32_t best_index = -1;
      if (!reacquire) {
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
                reach_key::make(v, pi) + std::popcount(changed & cur.in.same) * reacquire_step;
            relax_key(reach_key::cost(key) + t, key, best, best_key);
          }
        }
        best_index = reach_key::node(best_key);
      }
      cur.nodes.push_back({best + cur.unary[p], best_index});
    }
  }
}

void FlipDecoder::Impl::push_frame(const Joints2& px, const ImageEvidence* evidence) {
  if (config.batch && pushed >= ring_size()) ring.emplace_back();
  Layer& cur = layer(pushed);
  build_layer(cur, px, evidence);
  cur.nodes.clear();
  if (pushed == 0) {
    cur.in = Transition{};
    cur.block = 1;
    for (int p = 0; p < cur.poses; ++p) cur.nodes.push_back({cur.unary[p], -1});
  } else {
    choose_transition(layer(pushed - 1), cur);
    cur.block = order == 2 ? 1 << cur.in.count : 1;
    if (config.batch) cur.nodes.reserve(static_cast<std::size_t>(cur.poses * cur.block));
    if (config.decoder == DecoderKind::fast) {
      score_fast(cur);
    } else {
      score_exhaustive(cur);
    }
  }
  // Costs relative to the layer's cheapest node: sums over a long take would otherwise grow
  // until float steps swamp one frame's costs (and the re-acquisition keys need them bounded).
  float lowest = kInf;
  for (const Node& n : cur.nodes) lowest = std::min(lowest, n.cost);
  if (lowest < kInf)
    for (Node& n : cur.nodes) n.cost -= lowest;
  stats.nodes += static_cast<std::int64_t>(cur.nodes.size());
  ++stats.frames;
  ++pushed;
}

// The pose of `frame` on the best path into layer `newest`, with per-link confidences.
void FlipDecoder::Impl::finalize(std::int64_t newest, std::int64_t frame, PoseEstimate& out) {
  const Layer& last = layer(newest);
  float best = kInf;
  std::int32_t best_index = -1;
  for (std::size_t i = 0; i < last.nodes.size(); ++i)
    relax(last.nodes[i].cost, static_cast<std::int32_t>(i), best, best_index);
  // Trace the best node and every node within the margin back to `frame`, together.
  trace.clear();
  trace_cost.clear();
  trace.push_back(best_index);
  trace_cost.push_back(best);
  for (std::size_t i = 0; i < last.nodes.size() && best < kInf; ++i) {
    const float c = last.nodes[i].cost;
    if (static_cast<std::int32_t>(i) != best_index && c <= best + kConfidenceMargin &&
        trace.size() < trace.capacity()) {
      trace.push_back(static_cast<std::int32_t>(i));
      trace_cost.push_back(c);
    }
  }
  // The best path's masks over the depth window (frame .. frame + window - 1).
  const int window = static_cast<int>(std::min<std::int64_t>(newest - frame + 1, depth.window()));
  for (std::int64_t k = newest; k >= frame; --k) {
    const Layer& L = layer(k);
    const std::int64_t f = k - frame;
    if (f < window)
      path_masks[static_cast<std::size_t>(f)] =
          trace[0] >= 0 ? L.masks[static_cast<std::size_t>(trace[0] / L.block)] : FlipMask{0};
    if (k == frame) break;
    for (std::int32_t& t : trace)
      if (t >= 0) t = L.nodes[static_cast<std::size_t>(t)].back;
  }
  const Layer& F = layer(frame);
  const auto mask_of = [&](std::int32_t node) {
    return node >= 0 ? F.masks[static_cast<std::size_t>(node / F.block)] : FlipMask{0};
  };
  out.frame = frame;
  out.geometry = F.g;
  // One-state links have no sign of their own in the graph: they keep the one they had last
  // (continuity), which is also what the next two-state frame starts from.
  const std::uint16_t two = F.g.two_state_mask;
  out.mask = static_cast<FlipMask>((mask_of(trace[0]) & two) | (carried_signs & ~two));
  out.variable = F.in.bits[(1 << F.in.count) - 1];
  if (reacquire) out.variable = static_cast<FlipMask>(out.variable | F.in.same | F.in.forgotten);
  out.sign_confidence.fill(0.5f);
  out.dz_sigma.fill(0.0f);
  out.sign_z.fill(0.0f);
  out.dz.fill(0.0f);
  if (config.continuous_depth) {
    // Every link's depth from the smoother, given the best path's signs where it chose them.
    const LinkLengths& len = lengths.lengths();
    for (int f = 0; f < window; ++f) {
      const Layer& L = layer(frame + f);
      const FlipMask m = path_masks[static_cast<std::size_t>(f)];
      for (int l = 0; l < links; ++l) {
        LinkDepthObservation& o = depth_obs[static_cast<std::size_t>(f * links + l)];
        o.seen_px = L.g.d2[l].norm();
        o.length_px = len.px[l];
        o.sign = !(L.g.two_state_mask >> l & 1U) ? std::int8_t{0}
                 : (m >> l & 1U)                 ? std::int8_t{1}
                                                 : std::int8_t{-1};
      }
    }
    depth.finalize(depth_obs, window, depth_out);
    FlipMask signs = 0;
    for (int l = 0; l < links; ++l) {
      out.dz[l] = depth_out[l].dz;
      out.dz_sigma[l] = depth_out[l].sigma;
      if (depth_out[l].dz > 0) signs = static_cast<FlipMask>(signs | 1U << l);
      if (!(two >> l & 1U)) {
        // In the plane: the smoother's own probability that the sign is right.
        const float z = std::abs(depth_out[l].dz) / std::max(depth_out[l].sigma, 1e-3f);
        out.sign_z[l] = z;
        out.sign_confidence[l] = confidence_at(config.confidence_in_plane, z);
      }
    }
    out.mask = static_cast<FlipMask>((out.mask & two) | (signs & ~two));
    out.joints = pose_from_depths(F.g, out.dz, config.body);
  } else {
    out.joints = pose_from_signs(F.g, out.mask, config.body);
    for (int l = 0; l < links; ++l)
      out.dz[l] = (out.mask >> l & 1U) ? F.g.dz_seen[l] : -F.g.dz_seen[l];
  }
  carried_signs = out.mask;
  out.sign_margin.fill(-1.0f);
  for (int l = 0; l < links; ++l) {
    if (!(F.g.two_state_mask >> l & 1U) || trace[0] < 0) continue;
    const unsigned chosen = out.mask >> l & 1U;
    float alt = kInf;
    for (std::size_t i = 1; i < trace.size(); ++i)
      if ((mask_of(trace[i]) >> l & 1U) != chosen) alt = std::min(alt, trace_cost[i]);
    out.sign_margin[l] = alt - best;
    out.sign_confidence[l] = alt - best < kConfidenceMarginKnots.back()
                                 ? confidence_at(config.confidence_by_margin, alt - best)
                                 : config.confidence_by_link[static_cast<std::size_t>(config.body)]
                                                            [static_cast<std::size_t>(l)];
  }
}

FlipDecoder::FlipDecoder(const DecoderConfig& config) : impl_(std::make_unique<Impl>(config)) {}
FlipDecoder::~FlipDecoder() = default;

void FlipDecoder::set_initial_pose(const Joints3& pose) {
  MOCAP_CHECK(impl_->pushed == 0, "set_initial_pose() after push()");
  impl_->lengths.set_known(pose);
  impl_->has_initial = true;
  impl_->initial_mask = mask_from_pose(pose, impl_->config.body);
  impl_->carried_signs = impl_->initial_mask;
  impl_->initial_known = 0;
  for (int l = 0; l < impl_->links; ++l) {
    const float dz = pose[index(kLinks[l].child)].z() - pose[index(kLinks[l].parent)].z();
    const float length = impl_->lengths.lengths().px[l];
    if (std::abs(dz) >= impl_->config.geometry.plane_fraction * length)
      impl_->initial_known = static_cast<std::uint16_t>(impl_->initial_known | 1U << l);
  }
}

void FlipDecoder::set_known_lengths(const LinkLengths& lengths) {
  MOCAP_CHECK(impl_->pushed == 0, "set_known_lengths() after push()");
  impl_->lengths.set_known(lengths);
}

void FlipDecoder::add_unary_cost(const UnaryCost* cost) {
  MOCAP_CHECK(impl_->pushed == 0, "add_unary_cost() after push()");
  MOCAP_CHECK(impl_->unary_count < kMaxUnary, "too many unary costs");
  impl_->unary[impl_->unary_count++] = cost;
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
