// Reports on a clip's true motion against the decoder's view (see truth_report.h).
#include "mocap/eval/truth_report.h"

#include <algorithm>
#include <cmath>

#include "mocap/core/constraints.h"
#include "mocap/core/link_lengths.h"

namespace mocap::eval {

void report_lengths(const Scene& scene, const LinkLengths& lengths, BodyKind body,
                    nlohmann::json& out) {
  const LinkLengths truth = lengths_of(scene.truth.front(), body);
  for (int l = 0; l < link_count(body); ++l)
    out["link_lengths_px"][link_name(l)] = {{"estimated", lengths.px[l]}, {"true", truth.px[l]}};
}

void report_gating(const Scene& scene, const std::vector<PoseEstimate>& online, BodyKind body,
                   nlohmann::json& out) {
  int changes = 0, gated = 0;
  for (std::size_t i = 1; i < online.size(); ++i) {
    for (int l = 0; l < link_count(body); ++l) {
      const auto dz = [&](std::size_t k) {
        const Joints3& t = scene.truth[k];
        const Eigen::Vector3f d = t[index(kLinks[l].child)] - t[index(kLinks[l].parent)];
        return std::abs(d.z()) >= 0.1f * d.norm() ? d.z() : 0.0f;
      };
      const float a = dz(i - 1), b = dz(i);
      const std::uint16_t seen =
          online[i - 1].geometry.two_state_mask & online[i].geometry.two_state_mask;
      if (a * b >= 0 || !(seen >> l & 1U)) continue;
      ++changes;
      if (!(online[i].variable >> l & 1U)) ++gated;
    }
  }
  out["true_sign_changes"] = changes;
  out["true_sign_changes_gated_share"] = changes ? static_cast<double>(gated) / changes : 0.0;
}

void report_link_speeds(const Scene& scene, BodyKind body, nlohmann::json& out) {
  std::vector<float> speeds;
  for (std::size_t i = 1; i < scene.truth.size(); ++i)
    for (int l = 0; l < link_count(body); ++l) {
      const auto dir = [&](std::size_t k) {
        const Joints3& t = scene.truth[k];
        return Eigen::Vector3f(t[index(kLinks[l].child)] - t[index(kLinks[l].parent)]).normalized();
      };
      const float c = std::clamp(dir(i - 1).dot(dir(i)), -1.0f, 1.0f);
      speeds.push_back(std::acos(c) * static_cast<float>(scene.fps));
    }
  if (!speeds.empty()) {
    std::sort(speeds.begin(), speeds.end());
    out["truth_link_speed_rad_s"] = {{"p50", speeds[speeds.size() / 2]},
                                     {"p99", speeds[speeds.size() * 99 / 100]},
                                     {"max", speeds.back()}};
  }
}

void report_violations(const Scene& scene, const std::vector<PoseEstimate>& online, BodyKind body,
                       nlohmann::json& out) {
  nlohmann::json& violations = out["truth_violations"];
  nlohmann::json& seen = out["seen_truth_violations"];
  for (const auto& list : {joint_limit_constraints(body), collision_constraints(body)}) {
    for (const BodyConstraint& c : list) {
      int broken = 0, broken_seen = 0;
      for (std::size_t i = 0; i < online.size(); ++i) {
        const ConstraintContext ctx{online[i].geometry.height_px};
        if (!c.feasible(scene.truth[i], ctx)) ++broken;
        const Joints3 as_seen =
            pose_from_signs(online[i].geometry, mask_from_pose(scene.truth[i], body), body);
        if (!c.feasible(as_seen, ctx)) ++broken_seen;
      }
      const auto frames = static_cast<double>(online.size());
      violations[c.name] = broken / frames;
      seen[c.name] = broken_seen / frames;
    }
  }
}

}  // namespace mocap::eval
