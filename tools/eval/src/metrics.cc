// Reconstruction metrics: flip accuracy, MPJPE, PA-MPJPE and MPJVE, accumulated frame by frame.
#include "mocap/eval/metrics.h"

#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mocap::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kNeck = index(Joint::neck);

// At most 15 columns, stored inline: the per-frame alignment allocates nothing.
using Points = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::ColMajor, 3, kJointCount>;

Eigen::Vector3d relative(const Joints3& pose, int j) {
  return (pose[j] - pose[kNeck]).cast<double>();
}

int sign(double x) { return (x > 0) - (x < 0); }

double ratio(double sum, long terms) { return terms > 0 ? sum / static_cast<double>(terms) : kNaN; }

nlohmann::json number_or_null(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

}  // namespace

SignOutcome sign_outcome(const Joints3& truth, const Joints3& estimate, int link) {
  const std::size_t parent = index(kLinks[link].parent);
  const std::size_t child = index(kLinks[link].child);
  const Eigen::Vector3d d = (truth[child] - truth[parent]).cast<double>();
  // Near the image plane the sign is meaningless (the reconstruction gives such links one
  // state), so those link-frames are not counted. A zero offset is never counted.
  if (d.z() == 0 || std::abs(d.z()) < kFlipMinDepthShare * d.norm())
    return SignOutcome::not_counted;
  const double estimated_dz = static_cast<double>(estimate[child].z()) - estimate[parent].z();
  return sign(estimated_dz) == sign(d.z()) ? SignOutcome::right : SignOutcome::wrong;
}

std::string sign_timeline_entry(const Joints3& truth, const Joints3& estimate, BodyKind body) {
  std::string out(static_cast<std::size_t>(link_count(body)), '.');
  for (int l = 0; l < link_count(body); ++l) {
    const bool toward = truth[index(kLinks[l].child)].z() > truth[index(kLinks[l].parent)].z();
    switch (sign_outcome(truth, estimate, l)) {
      case SignOutcome::not_counted: break;
      case SignOutcome::right: out[static_cast<std::size_t>(l)] = toward ? '+' : '-'; break;
      case SignOutcome::wrong: out[static_cast<std::size_t>(l)] = toward ? 'X' : 'x'; break;
    }
  }
  return out;
}

MetricsAccumulator::MetricsAccumulator(BodyKind body, double mm_per_px)
    : body_(body), mm_per_px_(mm_per_px) {}

void MetricsAccumulator::add(const Joints3& truth, const Joints3& estimate) {
  const int joints = joint_count(body_);
  ++frames_;

  for (int l = 0; l < link_count(body_); ++l) {
    const SignOutcome outcome = sign_outcome(truth, estimate, l);
    if (outcome == SignOutcome::not_counted) continue;
    ++flip_count_[l];
    // A projection as long as the link: no sign at all.
    if (estimate[index(kLinks[l].child)].z() == estimate[index(kLinks[l].parent)].z())
      ++flip_undecided_;
    if (outcome == SignOutcome::right) ++flip_right_[l];
  }

  for (int j = 0; j < joints; ++j) {
    if (j == kNeck) continue;  // zero by construction after neck alignment
    position_error_sum_ += (relative(truth, j) - relative(estimate, j)).norm();
    ++position_terms_;
  }

  Points t(3, joints);
  Points e(3, joints);
  for (int j = 0; j < joints; ++j) {
    t.col(j) = truth[j].cast<double>();
    e.col(j) = estimate[j].cast<double>();
  }
  const Eigen::Matrix4d t_T_e = Eigen::umeyama(e, t, true);
  for (int j = 0; j < joints; ++j) {
    const Eigen::Vector3d aligned =
        t_T_e.topLeftCorner<3, 3>() * e.col(j) + t_T_e.topRightCorner<3, 1>();
    aligned_error_sum_ += (aligned - t.col(j)).norm();
    ++aligned_terms_;
  }

  if (previous_) {
    for (int j = 0; j < joints; ++j) {
      if (j == kNeck) continue;
      const Eigen::Vector3d true_step = relative(truth, j) - relative(previous_->truth, j);
      const Eigen::Vector3d estimated_step =
          relative(estimate, j) - relative(previous_->estimate, j);
      velocity_error_sum_ += (true_step - estimated_step).norm();
      ++velocity_terms_;
    }
  }
  previous_ = Pair{truth, estimate};
}

MetricsSummary MetricsAccumulator::summary() const {
  MetricsSummary s;
  s.frames = frames_;
  int count = 0;
  int right = 0;
  for (int l = 0; l < kMaxLinks; ++l) {
    s.per_link[l].count = flip_count_[l];
    s.per_link[l].accuracy =
        flip_count_[l] > 0 ? static_cast<double>(flip_right_[l]) / flip_count_[l] : kNaN;
    count += flip_count_[l];
    right += flip_right_[l];
  }
  s.flip_link_frames = count;
  s.flip_accuracy = count > 0 ? static_cast<double>(right) / count : kNaN;
  s.flip_undecided_share = count > 0 ? static_cast<double>(flip_undecided_) / count : kNaN;
  s.flip_accuracy_decided =
      count > flip_undecided_ ? static_cast<double>(right) / (count - flip_undecided_) : kNaN;
  s.mpjpe_mm = ratio(position_error_sum_, position_terms_) * mm_per_px_;
  s.pa_mpjpe_mm = ratio(aligned_error_sum_, aligned_terms_) * mm_per_px_;
  s.mpjve_mm = ratio(velocity_error_sum_, velocity_terms_) * mm_per_px_;
  return s;
}

nlohmann::json to_json(const MetricsSummary& summary, BodyKind body) {
  nlohmann::json links = nlohmann::json::object();
  for (int l = 0; l < link_count(body); ++l) {
    links[link_name(l)] = {{"count", summary.per_link[l].count},
                           {"accuracy", number_or_null(summary.per_link[l].accuracy)}};
  }
  return {
      {"body", std::string(body_name(body))},
      {"frames", summary.frames},
      {"flip_accuracy", number_or_null(summary.flip_accuracy)},
      {"flip_link_frames", summary.flip_link_frames},
      {"flip_undecided_share", number_or_null(summary.flip_undecided_share)},
      {"flip_accuracy_decided", number_or_null(summary.flip_accuracy_decided)},
      {"mpjpe_mm", number_or_null(summary.mpjpe_mm)},
      {"pa_mpjpe_mm", number_or_null(summary.pa_mpjpe_mm)},
      {"mpjve_mm", number_or_null(summary.mpjve_mm)},
      {"mpjve_unit", "mm/frame"},
      {"links", links},
  };
}

}  // namespace mocap::eval
