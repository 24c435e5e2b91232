// A network's input from a camera frame: the region (region.h) resampled into an n x n RGB float
// tensor (NHWC), bilinearly, straight from the frame's own layout (packed BGR/RGB or I420), with
// values mapped from [0, 255] to [lo, hi]. Image outside the frame reads as black. No allocation.
#pragma once

#include "mocap/core/keypoints/region.h"
#include "mocap/core/tracking/image_view.h"

namespace mocap::keypoints {

struct ValueRange {
  float lo = 0.0f, hi = 1.0f;
};

// `out` holds n * n * 3 floats. The view must be valid (tracking::check_view).
void region_to_tensor(const tracking::ImageView& image, const Region& region, int n,
                      ValueRange range, float* out);

}  // namespace mocap::keypoints
