// Idealised occlusion cues from the true pose (see evidence_sim.h).
#include "mocap/eval/evidence_sim.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "mocap/core/evidence_cost.h"

namespace mocap::eval {
namespace {

// Image radii of the parts, px of a 400 px body (ANSUR II circumferences / 2 pi, rounded):
// forearm 4 cm, upper pelvis 5 cm, head 9 cm.
constexpr float kForearmRadius = 10, kPelvisRadius = 12, kHeadRadius = 21;

Eigen::Vector2f at(const Joints2& px, Joint j) { return px[index(j)]; }

// Closest points of two image segments, by sampling (cheap and robust; 2D, host tool).
float closest(const Eigen::Vector2f& a0, const Eigen::Vector2f& a1, const Eigen::Vector2f& b0,
              const Eigen::Vector2f& b1, Eigen::Vector2f& mid) {
  float best = 1e30f;
  constexpr int kSteps = 12;
  for (int i = 0; i <= kSteps; ++i) {
    const Eigen::Vector2f p = a0 + (a1 - a0) * (static_cast<float>(i) / kSteps);
    const Eigen::Vector2f d = b1 - b0;
    const float len2 = d.squaredNorm();
    const float t = len2 > 1e-6f ? std::clamp((p - b0).dot(d) / len2, 0.0f, 1.0f) : 0.0f;
    const Eigen::Vector2f q = b0 + t * d;
    const float dist = (p - q).norm();
    if (dist < best) best = dist, mid = 0.5f * (p + q);
  }
  return best;
}

bool inside(const std::array<Eigen::Vector2f, 4>& poly, const Eigen::Vector2f& p) {
  bool in = false;  // crossing number
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Eigen::Vector2f& a = poly[i];
    const Eigen::Vector2f& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  return in;
}

}  // namespace

OcclusionSimulator::OcclusionSimulator(BodyKind body, const EvidenceSimOptions& options)
    : body_(body),
      options_(options),
      confidence_(static_cast<float>(
          options.confidence >= 0 ? options.confidence : std::min(1.0 - options.error_rate, 0.99))),
      rng_(options.seed) {}

void OcclusionSimulator::add(ImageEvidence& e, const Joints3& truth, int a, int b,
                             const Eigen::Vector2f& point) {
  const float gap = link_depth_at(truth, a, point) - link_depth_at(truth, b, point);
  if (std::abs(gap) < options_.min_gap_px) return;
  OcclusionCue cue;
  cue.front = static_cast<std::int8_t>(gap > 0 ? a : b);
  cue.back = static_cast<std::int8_t>(gap > 0 ? b : a);
  cue.at = point;
  cue.confidence = confidence_;
  if (std::uniform_real_distribution<double>(0, 1)(rng_) < options_.error_rate) {
    std::swap(cue.front, cue.back);
    ++reversed_;
  }
  if (e.add(cue)) ++cues_;
}

ImageEvidence OcclusionSimulator::frame(const Joints3& truth, const Joints2& px) {
  ImageEvidence e;
  ++frames_;
  const bool full = body_ == BodyKind::full;
  // The torso's image region: shoulders and hips, or (upper body) the waist widened like the
  // shoulders.
  const Eigen::Vector2f ls = at(px, Joint::left_shoulder), rs = at(px, Joint::right_shoulder);
  const Eigen::Vector2f half = 0.4f * (ls - rs);
  const Eigen::Vector2f w = at(px, Joint::waist);
  const std::array<Eigen::Vector2f, 4> torso =
      full ? std::array<Eigen::Vector2f, 4>{ls, rs, at(px, Joint::right_hip),
                                            at(px, Joint::left_hip)}
           : std::array<Eigen::Vector2f, 4>{ls, rs, w - half, w + half};
  for (int side = 0; side < 2; ++side) {
    const int fa = side == 0 ? link::left_forearm : link::right_forearm;
    const Eigen::Vector2f e0 = at(px, kLinks[fa].parent), e1 = at(px, kLinks[fa].child);
    Eigen::Vector2f mid;
    // Head: the face is around the head joint.
    if (closest(e0, e1, at(px, Joint::head), at(px, Joint::head), mid) <
        kForearmRadius + kHeadRadius)
      add(e, truth, fa, link::head, mid);
    if (side == 0 && closest(e0, e1, at(px, Joint::right_elbow), at(px, Joint::right_wrist), mid) <
                         2 * kForearmRadius)
      add(e, truth, fa, link::right_forearm, mid);
    // Torso: the forearm's points inside its region.
    Eigen::Vector2f sum(0, 0);
    int n = 0;
    for (int i = 0; i <= 4; ++i) {
      const Eigen::Vector2f p = e0 + (e1 - e0) * (static_cast<float>(i) / 4);
      if (inside(torso, p)) sum += p, ++n;
    }
    if (n > 0) add(e, truth, fa, link::torso, sum / static_cast<float>(n));
    if (full) {
      for (int pelvis : {link::left_pelvis, link::right_pelvis}) {
        if (closest(e0, e1, at(px, kLinks[pelvis].parent), at(px, kLinks[pelvis].child), mid) <
            kForearmRadius + kPelvisRadius)
          add(e, truth, fa, pelvis, mid);
      }
    }
  }
  return e;
}

ScaleSimulator::ScaleSimulator(BodyKind body, const ScaleSimOptions& options, double mm_per_px,
                               double fps)
    : body_(body),
      options_(options),
      distance_px_(options.camera_distance_m * 1000.0 / mm_per_px),
      drift_keep_(std::exp(-1.0 / std::max(options.drift_seconds * fps, 1e-6))),
      rng_(options.seed) {
  std::normal_distribution<double> unit(0.0, 1.0);
  std::generate(drift_.begin(), drift_.end(), [&] { return options.size_drift * unit(rng_); });
}

void ScaleSimulator::add_frame(const Joints3& truth, ImageEvidence& e) {
  std::normal_distribution<double> unit(0.0, 1.0);
  const double d = distance_px_;
  const double z_ref = truth[index(Joint::waist)].z();
  const double sigma = std::hypot(options_.size_error, options_.size_drift);
  const auto add = [&](Joint j) {
    double& drift = drift_[index(j)];
    drift = drift_keep_ * drift +
            std::sqrt(1 - drift_keep_ * drift_keep_) * options_.size_drift * unit(rng_);
    const double error = options_.size_error * unit(rng_) + drift;
    const double ratio = (d - z_ref) / (d - truth[index(j)].z()) * (1.0 + error);
    ScaleCue cue;
    cue.joint = static_cast<std::int8_t>(index(j));
    cue.reference = static_cast<std::int8_t>(index(Joint::waist));
    cue.depth_px = static_cast<float>(d * (1.0 - 1.0 / std::max(ratio, 1e-3)));
    cue.sigma_px = static_cast<float>(d * std::max(sigma, 1e-3));
    if (e.add(cue)) ++cues_;
  };
  for (Joint j : {Joint::head, Joint::left_wrist, Joint::right_wrist}) add(j);
  if (options_.elbows)
    for (Joint j : {Joint::left_elbow, Joint::right_elbow}) add(j);
  if (body_ == BodyKind::full)
    for (Joint j : {Joint::left_ankle, Joint::right_ankle}) add(j);
}

}  // namespace mocap::eval
