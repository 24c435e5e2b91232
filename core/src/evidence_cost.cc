// Occlusion and scale cues as costs on candidate poses.
#include "mocap/core/evidence_cost.h"

#include <algorithm>
#include <cmath>

namespace mocap {
namespace {

Eigen::Vector2f image(const Eigen::Vector3f& p) { return {p.x(), -p.y()}; }

float segment_depth(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector2f& at) {
  const Eigen::Vector2f a2 = image(a), d = image(b) - a2;
  const float len2 = d.squaredNorm();
  const float t = len2 > 1e-6f ? std::clamp((at - a2).dot(d) / len2, 0.0f, 1.0f) : 0.0f;
  return a.z() + t * (b.z() - a.z());
}

}  // namespace

float link_depth_at(const Joints3& pose, int l, const Eigen::Vector2f& at_px) {
  const Link& k = kLinks[static_cast<std::size_t>(l)];
  if (l == link::torso) {
    const Eigen::Vector3f& p0 = pose[index(Joint::left_shoulder)];
    const Eigen::Vector3f& p1 = pose[index(Joint::right_shoulder)];
    const Eigen::Vector3f& p2 = pose[index(Joint::waist)];
    const Eigen::Vector2f e1 = image(p1) - image(p0), e2 = image(p2) - image(p0);
    const float det = e1.x() * e2.y() - e1.y() * e2.x();
    // Barycentric coordinates of `at` in the image triangle; z interpolates (extrapolates).
    if (std::abs(det) > 1e-3f * e1.squaredNorm() + 1e-6f) {
      const Eigen::Vector2f r = at_px - image(p0);
      const float u = (r.x() * e2.y() - r.y() * e2.x()) / det;
      const float v = (e1.x() * r.y() - e1.y() * r.x()) / det;
      return p0.z() + u * (p1.z() - p0.z()) + v * (p2.z() - p0.z());
    }
  }
  return segment_depth(pose[index(k.parent)], pose[index(k.child)], at_px);
}

float occlusion_cost(const Joints3& pose, const ImageEvidence& evidence, BodyKind body,
                     float softness_px) {
  const int links = link_count(body);
  const float s = std::max(softness_px, 1e-3f);
  float cost = 0;
  for (int i = 0; i < evidence.cue_count; ++i) {
    const OcclusionCue& c = evidence.cues[static_cast<std::size_t>(i)];
    if (c.front < 0 || c.back < 0 || c.front >= links || c.back >= links) continue;
    const float d = link_depth_at(pose, c.front, c.at) - link_depth_at(pose, c.back, c.at);
    const float conf = std::clamp(c.confidence, 0.5f, 1.0f);
    const float front = 1.0f / (1.0f + std::exp(-d / s));
    cost -= std::log(std::max(conf * front + (1.0f - conf) * (1.0f - front), 1e-12f));
  }
  return cost;
}

namespace {

// +1 for each link on the way from the neck to `j`.
void add_path(Joint j, int sign, std::array<int, kMaxLinks>& coefficient) {
  for (int l = link_to(j); l >= 0; l = link_to(kLinks[static_cast<std::size_t>(l)].parent))
    coefficient[static_cast<std::size_t>(l)] += sign;
}

}  // namespace

void ScaleCueCost::prepare(const FrameGeometry& g, const ImageEvidence& evidence, BodyKind body,
                           float length_sigma_px) {
  const int joints = joint_count(body);
  const float floor = std::log1p(kScaleOutlier);
  cues_ = 0;
  for (int i = 0; i < evidence.scale_cue_count; ++i) {
    const ScaleCue& c = evidence.scale_cues[static_cast<std::size_t>(i)];
    if (c.joint < 0 || c.reference < 0 || c.joint >= joints || c.reference >= joints) continue;
    if (!std::isfinite(c.depth_px) || !std::isfinite(c.sigma_px)) continue;
    // d = sum over links of coefficient * (+-offset): links shared by both paths cancel.
    std::array<int, kMaxLinks> coefficient{};
    add_path(static_cast<Joint>(c.joint), 1, coefficient);
    add_path(static_cast<Joint>(c.reference), -1, coefficient);
    Cue& cue = cue_[static_cast<std::size_t>(cues_++)];
    cue.count = 0;
    std::array<float, kMaxPathLinks> step{};  // offset * coefficient, two-state links first
    int hidden = 0;                           // one-state links, after them
    std::array<float, kMaxPathLinks> hidden_step{};
    float variance = c.sigma_px * c.sigma_px;
    for (int l = 0; l < kMaxLinks; ++l) {
      const int k = coefficient[static_cast<std::size_t>(l)];
      if (k == 0) continue;
      const auto li = static_cast<std::size_t>(l);
      // d(dz)/dl = l / dz: var = (l s)^2 / dz^2, bounded by l s as dz -> 0 (the resolution).
      const float ls = g.d2[li].norm() * length_sigma_px, dz = g.dz_seen[li];
      if (ls > 0) variance += static_cast<float>(k * k) * ls * ls / (dz * dz + ls);
      if (g.two_state_mask >> l & 1U) {
        step[static_cast<std::size_t>(cue.count)] = static_cast<float>(k) * g.dz[li];
        cue.links[static_cast<std::size_t>(cue.count++)] = static_cast<std::int8_t>(l);
      } else {
        hidden_step[static_cast<std::size_t>(hidden++)] = static_cast<float>(k) * g.dz_seen[li];
      }
    }
    const float s = std::max(std::sqrt(variance), 1e-3f);
    const float inv = 1.0f / (2 * s * s);
    const int entries = 1 << cue.count, hidden_combos = 1 << hidden;
    for (int e = 0; e < entries; ++e) {
      float d = -c.depth_px;  // bit set: the link's child nearer the camera (+offset)
      for (int b = 0; b < cue.count; ++b)
        d += (e >> b & 1) ? step[static_cast<std::size_t>(b)] : -step[static_cast<std::size_t>(b)];
      float likelihood = 0;
      for (int h = 0; h < hidden_combos; ++h) {
        float dh = d;
        for (int b = 0; b < hidden; ++b)
          dh += (h >> b & 1) ? hidden_step[static_cast<std::size_t>(b)]
                             : -hidden_step[static_cast<std::size_t>(b)];
        likelihood += std::exp(-dh * dh * inv);
      }
      cue.table[static_cast<std::size_t>(e)] =
          floor - std::log(likelihood / static_cast<float>(hidden_combos) + kScaleOutlier);
    }
  }
}

float ScaleCueCost::cost(FlipMask mask) const {
  float sum = 0;
  for (int i = 0; i < cues_; ++i) {
    const Cue& cue = cue_[static_cast<std::size_t>(i)];
    unsigned e = 0;
    for (int b = 0; b < cue.count; ++b)
      e |= (mask >> cue.links[static_cast<std::size_t>(b)] & 1U) << b;
    sum += cue.table[e];
  }
  return sum;
}

}  // namespace mocap
