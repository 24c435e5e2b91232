// A pose prior learned from motion capture: for every link, how often its direction points each
// way in its parent's frame, as a smoothed histogram on the sphere (a cube map) holding -log
// density in nats. Added to every candidate pose of every frame by the decoder (a UnaryCost), so
// it must be cheap: one frame or two per body half, a cube-map look-up per link, no trigonometry.
// Why this form rather than a mixture model or a network, and how it is trained: docs/PRIOR.md.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "mocap/core/body_model.h"
#include "mocap/core/factored_cost.h"
#include "mocap/core/flip_decoder.h"
#include "mocap/core/frame_geometry.h"
#include "mocap/core/result.h"

namespace mocap {

// One term per link, indexed like kLinks, except that the torso link's slot holds the lean: the
// world's up direction (+y of the camera frame; the camera is level) seen in the trunk's frame.
// Every direction is expressed in a frame that depends only on the signs of its link's ancestors
// (and the clavicles, which fix the trunk's left-right line):
//  - trunk frame T (axes lateral = person's left, up = waist -> neck, forward = lateral x up) from
//    the shoulder line: head, clavicles, upper arms, pelvis links, lean;
//  - pelvis frame P (the same from the hip line): thighs;
//  - a forearm in its upper arm's carried frame: T swung by the smallest rotation that takes the
//    trunk's down direction onto the upper arm (so a hanging arm's frame is T); a shank likewise
//    in P carried onto its thigh. Flexion and its direction (an elbow or knee bent backward)
//    read directly in this frame.
inline constexpr int kPriorTerms = kMaxLinks;
inline constexpr int kLeanTerm = link::torso;

// Which links' signs each term reads (bit l = link l): what a decoder exploiting the factored
// form needs. Every term reads the trunk frame's links (torso, both clavicles).
std::uint16_t prior_term_links(int term);

// The directions the prior scores, for one pose: per term a direction (any length > 0) in its
// frame, or valid = false where a frame cannot be built (a degenerate pose) or the body lacks
// the term. Shared by training and look-up, so both see exactly the same geometry. No allocation.
struct PriorDirections {
  std::array<Eigen::Vector3f, kPriorTerms> dir{};
  std::uint16_t valid = 0;
};
PriorDirections prior_directions(const Joints3& pose, BodyKind body);
// One term's direction alone (what prior_directions gives for it, bit for bit); false if invalid.
bool prior_term_direction(const Joints3& pose, BodyKind body, int term, Eigen::Vector3f& out);

// Cube-map binning of directions: 6 faces of n x n bins. bin() needs no normalisation.
struct CubeMap {
  int n = 12;
  int bins() const { return 6 * n * n; }
  int bin(const Eigen::Vector3f& d) const;
  Eigen::Vector3f centre(int bin) const;  // unit
};

class PosePrior {
 public:
  // Nats charged for a term whose frame is degenerate: the uniform density's, log(4 pi).
  static constexpr float kUnknownCost = 2.5310242f;
  static constexpr std::uint32_t kFormatVersion = 1;

  PosePrior() = default;
  // table: kPriorTerms x cube.bins() values of -log density (nats, density per steradian).
  PosePrior(CubeMap cube, std::vector<float> table);

  // Reads the binary file format (see docs/PRIOR.md): magic, version, bins per face, term count,
  // the table, an FNV-1a checksum. Errors name what is wrong (truncated, corrupt, wrong version,
  // wrong shape, values out of range).
  static Result<PosePrior> parse(std::span<const std::uint8_t> bytes);
  std::vector<std::uint8_t> serialize() const;

  // -log density of one term's direction (nats).
  float term_cost(int term, const Eigen::Vector3f& dir) const {
    return table_[static_cast<std::size_t>(term * cube_.bins() + cube_.bin(dir))];
  }
  // Every term of a pose (kUnknownCost where invalid, 0 for terms the body lacks).
  std::array<float, kPriorTerms> term_costs(const Joints3& pose, BodyKind body) const;
  // Their sum. Allocates nothing.
  float cost(const Joints3& pose, BodyKind body) const;

  const CubeMap& cube() const { return cube_; }
  const std::vector<float>& table() const { return table_; }

 private:
  CubeMap cube_{};
  std::vector<float> table_;
};

// What a known first pose (paper §4, assumption 3) tells beyond its signs and lengths: where this
// dancer's head, shoulders and hips sit in the trunk's frame. Those directions differ from
// skeleton to skeleton (and dancer to dancer) more than within a take, which is why the
// population's terms for them carry over worst (docs/PRIOR.md). Each chosen term's density
// becomes share x a von Mises-Fisher kernel around the first pose's direction plus (1 - share) x
// the population's. Defaults chosen on the training split (docs/PRIOR.md, "Adapted to a known
// first pose").
struct PriorAdaptOptions {
  std::uint16_t terms = (1U << link::head) | (1U << link::left_clavicle) |
                        (1U << link::right_clavicle) | (1U << link::left_pelvis) |
                        (1U << link::right_pelvis);
  float kappa = 120.0f;  // about 5 degrees s.d.
  float share = 0.6f;
};

// The prior adapted to one pose (camera frame, any scale). Terms the body lacks, or whose frame
// the pose cannot build, stay as they were. Errors: kappa not > 0, share outside [0, 1], an empty
// prior. Allocates (once, before decoding).
Result<PosePrior> adapt_prior_to_pose(const PosePrior& prior, const Joints3& pose, BodyKind body,
                                      const PriorAdaptOptions& options = {});

// The prior as a decoder cost: weight x PosePrior::cost for the given body. Not owning.
// Factored evaluation (factored_cost.h): each term reads the signs of prior_term_links(term)
// only (at most 5 links), so a frame's first candidate fills a table per term (about 140 term
// evaluations for the upper body, 270 for the full body) and every candidate then costs a check
// that it is that frame's pose and one look-up per term; the result is bit for bit
// PosePrior::cost, and any other pose is evaluated directly. Not thread safe; no allocation.
class PosePriorCost final : public UnaryCost {
 public:
  PosePriorCost(const PosePrior& prior, BodyKind body, float weight = 1.0f);
  float cost(const Joints3& pose, const FrameGeometry& g) const override;
  bool by_mask() const override { return true; }
  void prepare(const FrameGeometry& g) const override;
  float mask_cost(FlipMask mask) const override { return weight_ * tables_.sum(mask); }
  const PosePrior& prior() const { return *prior_; }
  BodyKind body() const { return body_; }
  float weight() const { return weight_; }

 private:
  void fill(const FrameGeometry& g) const;

  const PosePrior* prior_;
  BodyKind body_;
  float weight_;
  mutable FactoredTables tables_;
};

struct PriorTrainOptions {
  int face_bins = 12;   // bins per cube face side (about 7.5 deg at a face centre)
  float kappa = 25.0f;  // von Mises-Fisher smoothing concentration (about 11 deg s.d.)
  float floor = 0.01f;  // share of the uniform density mixed in: bounds the cost at -log(floor/4pi)
  // Pool left and right: each side also learns from the other side's mirror image.
  bool mirror = true;
};

// Accumulates true poses (camera frame, any scale) and builds the prior: counts per bin, then a
// kernel density estimate (von Mises-Fisher kernel, samples at their bin centres) evaluated at
// every bin centre, mixed with the floor. Allocates (host-side training).
class PosePriorTrainer {
 public:
  explicit PosePriorTrainer(const PriorTrainOptions& options = {});
  void add(const Joints3& pose, BodyKind body = BodyKind::full);
  std::int64_t samples(int term) const { return samples_[static_cast<std::size_t>(term)]; }
  // Errors: bad options, or a term with no samples.
  Result<PosePrior> build() const;

 private:
  PriorTrainOptions options_;
  CubeMap cube_;
  std::vector<double> counts_;  // kPriorTerms x bins
  std::array<std::int64_t, kPriorTerms> samples_{};
};

}  // namespace mocap
