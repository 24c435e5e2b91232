// Fixed-lag smoothing of each link's signed depth offset (see depth_model.h).
#include "mocap/core/depth_model.h"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>  // 2x2 inverse

#include "mocap/core/check.h"

namespace mocap {
namespace {

const Eigen::Matrix2f kF = (Eigen::Matrix2f() << 1, 1, 0, 1).finished();  // one frame

}  // namespace

DepthSmoother::DepthSmoother(int links, int window, const DepthModelParams& params)
    : links_(links), window_(window), params_(params) {
  MOCAP_CHECK(links > 0 && links <= kMaxLinks, "depth smoother: bad link count");
  MOCAP_CHECK(window >= 1, "depth smoother: window must be >= 1");
  MOCAP_CHECK(params.iterations >= 1, "depth smoother: at least one iteration");
  const auto n = static_cast<std::size_t>(window);
  carried_.resize(static_cast<std::size_t>(links));
  pred_mean_.resize(n);
  filt_mean_.resize(n);
  smooth_mean_.resize(n);
  pred_cov_.resize(n);
  filt_cov_.resize(n);
  lin_.resize(n);
}

void DepthSmoother::reset() {
  for (State& s : carried_) s = State{};
}

LinkDepth DepthSmoother::smooth_link(std::span<const LinkDepthObservation> obs, int frames, int l) {
  const auto at = [&](int f) -> const LinkDepthObservation& {
    return obs[static_cast<std::size_t>(f * links_ + l)];
  };
  // 2D length noise: two joints, radial component; at least pixel quantisation.
  const float sigma_l = std::sqrt(2.0f) * std::max(params_.noise_px, 0.3f);
  const float length = std::max(at(0).length_px, 1.0f);
  // Below this |dz| the 2D length cannot tell dz from 0 (dz^2 ~ 2 L sigma_l): a linearisation
  // point never sits nearer the plane on a decided side.
  const float floor_dz = std::sqrt(2.0f * length * sigma_l);
  const float accel = params_.angular_accel_rad_s2 * params_.dt * params_.dt * length;
  const float a2 = accel * accel;
  const Eigen::Matrix2f q = (Eigen::Matrix2f() << a2 / 4, a2 / 2, a2 / 2, a2).finished();
  const auto squared = [&](int f) {
    const LinkDepthObservation& o = at(f);
    return o.length_px * o.length_px - o.seen_px * o.seen_px;
  };
  // The prior for frame t: the carried state one frame on, or (first frame) the measurement on
  // the decided side (toward the camera if none) with a vague velocity.
  Eigen::Vector2f prior_mean;
  Eigen::Matrix2f prior_cov;
  State& carried = carried_[static_cast<std::size_t>(l)];
  if (carried.valid) {
    prior_mean = kF * carried.mean;
    prior_cov = kF * carried.cov * kF.transpose() + q;
  } else {
    const float side = at(0).sign < 0 ? -1.0f : 1.0f;
    prior_mean = Eigen::Vector2f(side * std::sqrt(std::max(squared(0), 0.0f)), 0.0f);
    prior_cov = Eigen::Vector2f(length * length, 0.04f * length * length).asDiagonal();
  }
  Eigen::Matrix2f smooth_cov0 = prior_cov;
  for (int it = 0; it < params_.iterations; ++it) {
    // Linearisation points: on the chosen side where a sign was chosen; elsewhere the last
    // estimate (the first step leaves undecided frames to the motion model alone).
    for (int f = 0; f < frames; ++f) {
      const LinkDepthObservation& o = at(f);
      if (o.sign != 0) {
        const float mag = it == 0 ? std::sqrt(std::max(squared(f), 0.0f))
                                  : std::abs(smooth_mean_[static_cast<std::size_t>(f)].x());
        lin_[static_cast<std::size_t>(f)] = static_cast<float>(o.sign) * std::max(mag, floor_dz);
      } else {
        lin_[static_cast<std::size_t>(f)] =
            it == 0 ? 0.0f : smooth_mean_[static_cast<std::size_t>(f)].x();
      }
    }
    // Forward: Kalman filter with the linearised measurement dz^2 ~ lin^2 + 2 lin (dz - lin).
    for (int f = 0; f < frames; ++f) {
      const auto i = static_cast<std::size_t>(f);
      if (f == 0) {
        pred_mean_[i] = prior_mean;
        pred_cov_[i] = prior_cov;
      } else {
        pred_mean_[i] = kF * filt_mean_[i - 1];
        pred_cov_[i] = kF * filt_cov_[i - 1] * kF.transpose() + q;
      }
      Eigen::Vector2f m = pred_mean_[i];
      Eigen::Matrix2f p = pred_cov_[i];
      const float lin = lin_[i];
      const bool use = it > 0 || at(f).sign != 0;
      if (use && lin != 0.0f) {
        const LinkDepthObservation& o = at(f);
        const float h = 2.0f * lin;
        const float r =
            4.0f * (o.seen_px * o.seen_px + o.length_px * o.length_px) * sigma_l * sigma_l;
        const float y = squared(f) + lin * lin;  // pseudo-measurement of h * dz
        const float s = h * h * p(0, 0) + r;
        const Eigen::Vector2f k = p.col(0) * (h / s);
        m += k * (y - h * m.x());
        p -= k * (h * p.row(0));
      }
      filt_mean_[i] = m;
      filt_cov_[i] = p;
    }
    // Backward: Rauch-Tung-Striebel.
    const auto last = static_cast<std::size_t>(frames - 1);
    smooth_mean_[last] = filt_mean_[last];
    Eigen::Matrix2f smooth_cov = filt_cov_[last];
    for (int f = frames - 2; f >= 0; --f) {
      const auto i = static_cast<std::size_t>(f);
      const Eigen::Matrix2f g = filt_cov_[i] * kF.transpose() * pred_cov_[i + 1].inverse();
      smooth_mean_[i] = filt_mean_[i] + g * (smooth_mean_[i + 1] - pred_mean_[i + 1]);
      smooth_cov = filt_cov_[i] + g * (smooth_cov - pred_cov_[i + 1]) * g.transpose();
    }
    smooth_cov0 = smooth_cov;
  }
  carried.mean = filt_mean_[0];
  carried.cov = filt_cov_[0];
  carried.valid = true;
  LinkDepth out;
  out.dz = std::clamp(smooth_mean_[0].x(), -length, length);
  out.sigma = std::sqrt(std::max(smooth_cov0(0, 0), 0.0f));
  return out;
}

void DepthSmoother::finalize(std::span<const LinkDepthObservation> obs, int frames,
                             std::span<LinkDepth> out) {
  MOCAP_CHECK(frames >= 1 && frames <= window_, "depth smoother: frames outside the window");
  MOCAP_CHECK(obs.size() >= static_cast<std::size_t>(frames * links_),
              "depth smoother: too few observations");
  for (int l = 0; l < links_; ++l) out[static_cast<std::size_t>(l)] = smooth_link(obs, frames, l);
}

}  // namespace mocap
