// Occlusion cues as a cost on candidate poses.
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

}  // namespace mocap
