// `mocap track-eval`'s 2D scores (see track_scores.h).
#include "track_scores.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "mocap/eval/track_eval.h"

namespace mocap::eval {
namespace {

nlohmann::json error_json(const std::vector<std::vector<double>>& per_joint, BodyKind body) {
  nlohmann::json j, joints;
  std::vector<double> all;
  for (int k = 0; k < joint_count(body); ++k) {
    const auto& e = per_joint[static_cast<std::size_t>(k)];
    all.insert(all.end(), e.begin(), e.end());
    joints[std::string(joint_name(static_cast<Joint>(k)))] = {{"mean", mean_of(e)},
                                                              {"p95", percentile_of(e, 0.95)}};
  }
  j["error_px_mean"] = mean_of(all);
  j["error_px_p95"] = percentile_of(all, 0.95);
  j["joints"] = joints;
  return j;
}

}  // namespace

double percentile_of(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(
      std::clamp(q * static_cast<double>(v.size() - 1), 0.0, static_cast<double>(v.size() - 1)));
  return v[i];
}

double mean_of(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? std::nan("") : s / static_cast<double>(v.size());
}

void TrackScores::add_tracked(std::size_t i, const tracking::TrackedFrame& r, const Joints3& truth3,
                              const Joints2& truth2) {
  if (i < lead_) return;
  found_ += r.all_parts_found;
  for (int k = 0; k < joint_count(body_); ++k) {
    err_raw_[static_cast<std::size_t>(k)].push_back(
        (r.joints.joints[static_cast<std::size_t>(k)] - truth2[static_cast<std::size_t>(k)])
            .norm());
    predicted_joint_frames_ +=
        r.joints.flags[static_cast<std::size_t>(k)] != tracking::JointFlag::seen;
  }
  for (int c = 0; c < r.evidence.cue_count; ++c) {
    const OcclusionCue& cue = r.evidence.cues[static_cast<std::size_t>(c)];
    const bool right = cue_matches_truth(cue, truth3);
    ++cues_;
    cues_right_ += right;
    cue_conf_ += cue.confidence;
    cue_conf_right_ += right ? cue.confidence : 0.0;
  }
  // The network's depth cues against the true depths: the sign, where the truth is at least a
  // tenth of the link's length out of the image plane, and the error.
  for (int c = 0; c < r.evidence.scale_cue_count; ++c) {
    const ScaleCue& cue = r.evidence.scale_cues[static_cast<std::size_t>(c)];
    const Eigen::Vector3f& a = truth3[static_cast<std::size_t>(cue.joint)];
    const Eigen::Vector3f& b = truth3[static_cast<std::size_t>(cue.reference)];
    const float dz = a.z() - b.z();
    depth_sq_ += static_cast<double>((cue.depth_px - dz) * (cue.depth_px - dz));
    ++depth_cues_;
    if (std::abs(dz) < 0.1f * (a - b).norm()) continue;
    ++depth_signed_;
    depth_right_ += (cue.depth_px > 0) == (dz > 0);
  }
}

void TrackScores::add_smoothed(const tracking::TrackedFrame& s, const Joints2& truth2) {
  outliers_ += s.outliers;
  if (static_cast<std::size_t>(s.frame) < lead_) return;
  for (int k = 0; k < joint_count(body_); ++k)
    err_smooth_[static_cast<std::size_t>(k)].push_back(
        (s.joints.joints[static_cast<std::size_t>(k)] - truth2[static_cast<std::size_t>(k)])
            .norm());
}

void TrackScores::report(nlohmann::json& j, std::size_t frames, bool network) const {
  const double n = static_cast<double>(std::max<std::size_t>(frames, 1));
  j.update(error_json(err_smooth_, body_));
  j["raw"] = error_json(err_raw_, body_);
  j["found_fraction"] = static_cast<double>(found_) / n;
  j["not_seen_joint_share"] = static_cast<double>(predicted_joint_frames_) /
                              static_cast<double>(std::max<std::size_t>(frames, 1) *
                                                  static_cast<std::size_t>(joint_count(body_)));
  j["smoother_outliers"] = outliers_;
  j["cues"] = {
      {"count", cues_},
      {"per_frame", static_cast<double>(cues_) / n},
      {"accuracy", cues_ ? static_cast<double>(cues_right_) / cues_ : std::nan("")},
      {"confidence_weighted_accuracy", cue_conf_ > 0 ? cue_conf_right_ / cue_conf_ : std::nan("")}};
  if (network)
    j["depth_cues"] = {
        {"count", depth_cues_},
        {"sign_accuracy",
         depth_signed_ ? static_cast<double>(depth_right_) / static_cast<double>(depth_signed_)
                       : std::nan("")},
        {"signed_count", depth_signed_},
        {"rms_px",
         depth_cues_ ? std::sqrt(depth_sq_ / static_cast<double>(depth_cues_)) : std::nan("")}};
}

}  // namespace mocap::eval
