// A picture of one tracked frame, like the paper's Fig. 7: the frame dimmed, skin blobs and belt
// tinted, each part's ellipse with its major axis, and the joints as a stick figure.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "mocap/core/result.h"
#include "mocap/core/tracking/tracker.h"

namespace mocap::eval {

void draw_tracking(cv::Mat& img, const tracking::Tracker& tracker, const tracking::TrackedFrame& frame);
// Writes the drawn frame as PNG. Errors: cannot write.
Status write_track_snapshot(const std::string& path, const cv::Mat& bgr,
                            const tracking::Tracker& tracker, const tracking::TrackedFrame& frame);

}  // namespace mocap::eval
