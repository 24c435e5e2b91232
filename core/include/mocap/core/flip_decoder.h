// FlipDecoder: the paper's reconstruction (§4) as an online, fixed-lag, fixed-memory Viterbi over
// per-frame candidate poses (flip masks), with exact batch decoding as the special case of a lag
// that covers the whole clip.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string_view>

#include "mocap/core/body_model.h"
#include "mocap/core/frame_geometry.h"
#include "mocap/core/image_evidence.h"

namespace mocap {

// The temporal costs of the paper. See costs.h for their definitions.
enum class CostKind : std::uint8_t {
  depth_change,  // §4.3: change in joint depths between consecutive frames (first order)
  velocity,      // §4.4 eqs. 4-5: error of the velocity-predicted joint positions (second order)
  angular,       // §4.3.2 eqs. 1-3: sum of link angular-acceleration magnitudes (second order)
  hmm,           // §4.5: MAP in a per-link HMM with a constant-velocity transition (second order)
};
std::optional<CostKind> cost_from_name(std::string_view name);
std::string_view cost_name(CostKind cost);

enum class DecoderKind : std::uint8_t {
  fast,        // sparse transitions (only near-plane links may flip), per-branch cost tables
  exhaustive,  // every pair of candidates, each cost evaluated in full: the reference
};
std::optional<DecoderKind> decoder_from_name(std::string_view name);

// Knots (nats) of the margin -> confidence table, and the tables fitted for the default
// configuration with the box's priors (scripts/fit_confidence --fold-priors build/prior-weight
// --extra '--anatomy --evidence occlusion': the 55 cmu_more/ clips, each scored by a learned
// prior trained on the other fold of scripts/prior-weight's split; upper and full body, init
// truth and none, 1 px; never on the held-out clips).
inline constexpr std::array<float, 8> kConfidenceMarginKnots{0, 0.5f, 1, 2, 4, 8, 16, 32};
// Measured: 99% of decided signs sit beyond the last knot (no path with the other sign within
// the trace's margin, as the prior's nats at weight 64 add up fast); the few at smaller margins
// are near chance. The smoother's signs in the plane grow from chance to 0.78 with |dz| / sigma.
inline constexpr std::array<float, 8> kConfidenceByMargin{0.500f, 0.500f, 0.500f, 0.500f,
                                                          0.500f, 0.518f, 0.518f, 0.811f};
inline constexpr std::array<float, 8> kConfidenceInPlane{0.500f, 0.559f, 0.602f, 0.693f,
                                                         0.774f, 0.774f, 0.774f, 0.774f};
// Per body (upper, full) and link, for decided signs beyond the last knot. Links differ more than
// margins do: the head's and the right clavicle's signs are right far less often than the
// forearms' or the shanks'. (The upper row's leg entries are never read.)
inline constexpr std::array<std::array<float, kMaxLinks>, 2> kConfidenceByLink{{
    {0.650f, 0.797f, 0.823f, 0.809f, 0.739f, 0.775f, 0.843f, 0.663f, 0.816f, 0.841f, 0.902f, 0.892f,
     0.933f, 0.914f},
    {0.604f, 0.824f, 0.830f, 0.806f, 0.757f, 0.781f, 0.852f, 0.718f, 0.816f, 0.841f, 0.902f, 0.892f,
     0.933f, 0.914f},
}};

struct DecoderConfig {
  BodyKind body = BodyKind::upper;
  // The default by measurement: docs/RECONSTRUCTION.md, "Decoding", Costs.
  CostKind cost = CostKind::velocity;
  DecoderKind decoder = DecoderKind::fast;
  int lag = 10;           // frames; a frame's pose is final `lag` frames after it arrives
  float fps = 30.0f;      // camera rate; dt = 1 / fps
  float noise_px = 1.0f;  // expected 2D joint noise (std. dev. per coordinate), pixels
  GeometryOptions geometry{};
  bool joint_limits = true;
  bool collisions = true;
  // A link may change sign between two frames only if it passes the image plane in between:
  // |dz(k)| + |dz(k+1)| <= max_angular_speed * dt * L + noise margin.
  // On the CMU dance clips the 99th percentile of link angular speed is 5-18 rad/s (mocap eval
  // reports truth_link_speed_rad_s); faster turns are rare and brief.
  float max_angular_speed = 15.0f;  // rad/s
  // At most this many links may change sign in one transition (the ones nearest the plane);
  // bounds the work and memory of a transition.
  int max_flips_per_transition = 4;
  // Re-acquisition: besides the gated flips above, any link two-state in both frames may change
  // sign in any transition at this cost (nats per link). The jump itself is not charged by the
  // smoothness term: it costs this instead, and the motion before and after is scored as usual,
  // with the link's earlier frames in the cost's window read with its new sign (the mirror
  // image that 2D alone cannot tell apart). This lets a prior that disagrees with the path for
  // several frames correct a sign far from the image plane. Exact: a layer of the search (every
  // previous node seen through any set of such changes), in fixed memory. Infinity: off.
  // The default is chosen jointly with the learned prior's weight (64) on training clips only:
  // docs/PRIOR.md, "The weight and the re-acquisition cost", has the sweep and its command.
  float reacquire_nats = 1024.0f;
  // Capacity of one layer (candidates of one frame, or pairs of them for second-order costs).
  int max_layer_nodes = 1 << 16;
  // Depth as a continuous signed quantity per link (depth_model.h): the output depth of every
  // link, in or out of the image plane, comes from a fixed-lag smoother given the chosen signs.
  // Off: the paper's clamp (dz = sqrt(L^2 - l^2), 0 when l >= L) and carried signs in the plane.
  bool continuous_depth = true;
  // Sign confidence of a decided link: the share of right signs measured at its cost margin
  // (nats to the best path with that sign the other way), interpolated between the knots of
  // kConfidenceMarginKnots. The costs are not true likelihoods, so the margin's meaning is
  // measured, on CMU training clips only (scripts/fit_confidence; docs/ACCURACY.md).
  std::array<float, 8> confidence_by_margin = kConfidenceByMargin;
  // Beyond the last knot the margin says no more, and the link does: the share measured per link.
  std::array<std::array<float, kMaxLinks>, 2> confidence_by_link = kConfidenceByLink;
  // The same for links in the plane, whose sign the depth smoother gives: the share measured at
  // |dz| / sigma of its posterior, on the same knots.
  std::array<float, 8> confidence_in_plane = kConfidenceInPlane;
  // Image evidence (occlusion cues, push() with evidence): a cue's order is scored as
  // -log(c sigmoid(dz / s) + (1 - c) sigmoid(-dz / s)), dz the candidate's depth difference at
  // the cue's point and s this softness (px): nearer than s both orders are plausible.
  float evidence_softness_px = 4.0f;
  // Scale cues carry their own sigma (evidence_cost.h); their cost is scaled by this weight,
  // chosen on the training split with simulated cues (3 m, 5% white error; 16-1024 tried,
  // docs/RECONSTRUCTION.md); to be chosen again with the tracker's real cues.
  float scale_evidence_weight = 256.0f;
  // Whole-clip decoding: the ring grows with the clip instead of holding lag+1 layers, and
  // layers are sized to what they hold. Allocates per frame; for offline use only.
  bool batch = false;
};

// A cost on single poses (posture priors, soft constraints), added to every candidate of every
// frame. Implementations must not allocate.
class UnaryCost {
 public:
  virtual ~UnaryCost() = default;
  // Nats, for a pose in the camera frame (px) with the frame's geometry.
  virtual float cost(const Joints3& pose, const FrameGeometry& g) const = 0;
  // Costs tabulated per frame (factored_cost.h) score a frame's candidates by their masks
  // alone, so that the decoder need not build each candidate's pose: prepare(g) once per frame,
  // then mask_cost(mask) equals cost(pose_from_mask(g, mask, body), g) bit for bit.
  virtual bool by_mask() const { return false; }
  virtual void prepare(const FrameGeometry& g) const { (void)g; }
  virtual float mask_cost(FlipMask mask) const {
    (void)mask;
    return 0.0f;
  }
};

// One frame's final pose.
struct PoseEstimate {
  std::int64_t frame = 0;    // index of the frame (0 = the first pushed)
  FlipMask mask = 0;         // the chosen signs (see FrameGeometry)
  Joints3 joints{};          // camera frame, px, neck at (u, -v, 0)
  FrameGeometry geometry{};  // what the decoder saw in this frame (for baselines and reports)
  // Links whose sign could differ from the previous frame's (flips the gating allowed, links
  // entering the image plane, and with re-acquisition every link two-state in both frames); all
  // others kept their sign from frame - 1.
  FlipMask variable = 0;
  // Per link: probability that its depth sign is right. Decided (two-state) links: from the
  // cost margin to the best solution with that link's sign the other way. In-plane links: from
  // the depth smoother's posterior (|dz| / sigma, through confidence_in_plane), or 0.5 without
  // continuous depth.
  std::array<float, kMaxLinks> sign_confidence{};
  // Per link: the cost margin behind a decided sign (nats; infinity if no path had it the other
  // way; -1 for links in the plane, whose sign the smoother gives, with sign_z = |dz| / sigma).
  std::array<float, kMaxLinks> sign_z{};
  std::array<float, kMaxLinks> sign_margin{};
  // Per link: the output signed depth offset (px) and its posterior std. dev. (0 if unknown).
  std::array<float, kMaxLinks> dz{};
  std::array<float, kMaxLinks> dz_sigma{};
};

struct DecoderStats {
  std::int64_t frames = 0;
  std::int64_t nodes = 0;               // layer nodes created, summed over frames
  std::int64_t transitions = 0;         // transitions scored, summed over frames
  std::int64_t overflow_frames = 0;     // frames whose layer hit max_layer_nodes (best kept)
  std::int64_t capped_flip_frames = 0;  // transitions limited by max_flips_per_transition
  std::int64_t relaxed_frames = 0;      // no feasible candidate: constraints were relaxed
  // The cheapest path's cost over the frames pushed (nats): each new layer's cheapest node,
  // summed (layers are kept relative to it).
  double path_cost = 0;
};

class FlipDecoder {
 public:
  // Allocates every buffer it will ever use (a ring of lag+1 layers sized for the worst case).
  explicit FlipDecoder(const DecoderConfig& config);
  ~FlipDecoder();
  FlipDecoder(const FlipDecoder&) = delete;
  FlipDecoder& operator=(const FlipDecoder&) = delete;

  // Paper's assumption 3: the first frame's 3D pose is known (camera frame, px). Gives the link
  // lengths and restricts the first frame to its signs. Call before the first push().
  void set_initial_pose(const Joints3& pose);
  // Fixes the link lengths (px), as a calibration pose measures them, with no sign known. Call
  // before the first push().
  void set_known_lengths(const LinkLengths& lengths);
  // Adds a pose cost (not owned; must outlive the decoder). Call before the first push().
  void add_unary_cost(const UnaryCost* cost);

  // Feeds the next frame's 2D joints (image px). When a frame becomes final (lag frames later)
  // writes it to `out` and returns true. Allocates nothing.
  bool push(const Joints2& px, PoseEstimate& out);
  // The same, with the frame's image evidence (may be null): each cue is a cost on every
  // candidate pose of this frame, inside the search (exact). Not kept after the call.
  bool push(const Joints2& px, const ImageEvidence* evidence, PoseEstimate& out);
  // After the last frame: finalizes the next pending frame; returns false when none is left.
  bool flush(PoseEstimate& out);

  const DecoderConfig& config() const;
  const DecoderStats& stats() const;
  const LinkLengths& lengths() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mocap
