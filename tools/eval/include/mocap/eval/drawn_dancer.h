// A plain 2D drawing of a dancer for the tracker's unit tests and as a stand-in camera until the
// simulated camera (platform/sim) is available: the costume's parts as filled capsules and
// ellipses, painted far to near by their true depth (so nearer parts hide farther ones), on a
// textured background. Not a renderer: no shading, no sensor model beyond optional noise.
#pragma once

#include <cstdint>

#include <opencv2/core.hpp>

#include "mocap/core/body_model.h"

namespace mocap::eval {

struct DancerLook {
  cv::Scalar skin{120, 150, 205};   // BGR
  cv::Scalar costume{40, 30, 150};  // deep red silk
  cv::Scalar gold{30, 170, 220};    // golden belt
  float scale = 1.0f;               // part sizes relative to a 400 px tall dancer
  float noise = 2.0f;               // Gaussian pixel noise, levels
  std::uint64_t seed = 1;
};

// A rehearsal-hall-like background: a wall with a gradient and panels, and a wooden floor.
void draw_background(cv::Mat& bgr, std::uint64_t seed);
// Paints the dancer over `img` (BGR; it holds the background). `p`: the full body's joints in
// the camera frame, px (x right, y up, z toward the camera; seen at (x, -y)).
void draw_dancer(cv::Mat& img, const Joints3& p, const DancerLook& look);
// Background + dancer + noise (noise drawn from look.seed and `frame`).
void draw_frame(cv::Mat& bgr, const cv::Mat& background, const Joints3& pose,
                const DancerLook& look, int frame);

}  // namespace mocap::eval
