// Depth as a continuous, signed quantity per link over time (beyond the paper's clamp): a
// fixed-lag smoother over each link's depth offset dz, given the signs the flip decoder chose.
//
// Model, per link (links are smoothed independently once their signs are chosen):
//  - state (dz, dz'), constant velocity with white acceleration noise; its std. dev. is the
//    link's length times a typical angular acceleration (dz of a turning link scales with L);
//  - measurement m = L^2 - l^2 (L the 3D length, l the seen 2D length) of dz^2, Gaussian with
//    variance (2 l sigma_l)^2 + (2 L sigma_L)^2: no clamp, m may be negative (noise, or a length
//    not yet seen in full), and near the image plane it says only that |dz| is small;
//  - where the decoder chose a sign (two-state links), the measurement starts on that side;
//    elsewhere the motion decides, so a link swinging through the plane is followed through it.
// The measurement is non-linear (dz^2), so each smoothing is a few Gauss-Newton steps, each an
// exact Kalman filter and Rauch-Tung-Striebel pass over the window linearised at the last
// estimate. Fixed memory: every buffer is sized at construction; allocates nothing after.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "mocap/core/body_model.h"

namespace mocap {

struct DepthModelParams {
  float noise_px = 1.0f;    // 2D joint noise, std. dev. per coordinate, px
  float dt = 1.0f / 30.0f;  // s per frame
  // Typical angular acceleration of a link, rad/s^2: its depth offset accelerates by about
  // L times this. 45 rad/s^2 makes a forearm (58 px of a 400 px body) about 2.9 px/frame^2 at
  // 30 fps, the 6 body heights/s^2 of CostParams; dance limbs measure 2-7 px/frame^2.
  float angular_accel_rad_s2 = 45.0f;
  int iterations = 3;  // Gauss-Newton steps per smoothing (the first only on decided frames)
};

// One link in one frame, as the smoother sees it.
struct LinkDepthObservation {
  float seen_px = 0;     // 2D length l
  float length_px = 0;   // 3D length L (the decoder's estimate)
  std::int8_t sign = 0;  // +1 / -1 where the decoder chose a sign, 0 where it did not
};

// The smoothed depth of one link in one frame.
struct LinkDepth {
  float dz = 0;     // signed depth offset, px (child minus parent, + toward the camera)
  float sigma = 0;  // posterior std. dev. of dz, px
};

class DepthSmoother {
 public:
  // `links`: links smoothed; `window`: the most frames one smoothing spans (lag + 1).
  DepthSmoother(int links, int window, const DepthModelParams& params);

  // Forgets every link's history (a new take).
  void reset();

  // Frame t is final: obs[f * links + l] is link l in frame t + f, f < frames (frames <=
  // window; the frames after t that have arrived). Writes every link's depth in frame t and
  // carries its filtered state into frame t + 1's smoothing.
  void finalize(std::span<const LinkDepthObservation> obs, int frames, std::span<LinkDepth> out);

  int links() const { return links_; }
  int window() const { return window_; }

 private:
  struct State {
    Eigen::Vector2f mean{0, 0};
    Eigen::Matrix2f cov = Eigen::Matrix2f::Zero();
    bool valid = false;
  };
  LinkDepth smooth_link(std::span<const LinkDepthObservation> obs, int frames, int l);

  int links_;
  int window_;
  DepthModelParams params_;
  std::vector<State> carried_;  // per link: filtered state at the last final frame
  // Scratch per window frame.
  std::vector<Eigen::Vector2f> pred_mean_, filt_mean_, smooth_mean_;
  std::vector<Eigen::Matrix2f> pred_cov_, filt_cov_;
  std::vector<float> lin_;  // linearisation point per frame
};

}  // namespace mocap
