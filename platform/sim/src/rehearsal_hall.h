// The static background (internal): a plastered wall over a wooden floor, and the lens blur.
#pragma once

#include <opencv2/core.hpp>

#include "mocap/sim/appearance.h"

namespace mocap::sim::detail {

// A width x height CV_8UC3 picture of the hall, deterministic in look.background_seed.
// Allocates.
cv::Mat paint_rehearsal_hall(int width, int height, const Appearance& look);

// 3x3 binomial blur ([1 2 1] x [1 2 1] / 16, rounded; edges replicated) of `src` into `dst` over
// `region` only (reads src one pixel around it). CV_8UC3, same size. Allocates nothing.
void blur3x3(const cv::Mat& src, cv::Mat& dst, const cv::Rect& region);

}  // namespace mocap::sim::detail
