// A picture of one tracked frame, like the paper's Fig. 7: the frame dimmed, skin blobs and belt
// tinted, each part's ellipse with its major axis, and the joints as a stick figure.
#pragma once

#include <functional>
#include <string>

#include <opencv2/core.hpp>

#include "mocap/core/result.h"
#include "mocap/core/tracking/tracker.h"

namespace mocap::eval {

// The joints as a stick figure (red: seen, yellow: predicted or lost).
void draw_joints(cv::Mat& img, const tracking::TrackedFrame& frame, BodyKind body);
void draw_tracking(cv::Mat& img, const tracking::Tracker& tracker,
                   const tracking::TrackedFrame& frame);
// Writes `bgr` as PNG with `draw` applied to a posterized copy. Errors: cannot write.
Status write_snapshot(const std::string& path, const cv::Mat& bgr,
                      const std::function<void(cv::Mat&)>& draw);
// Writes the drawn frame as PNG. Errors: cannot write.
Status write_track_snapshot(const std::string& path, const cv::Mat& bgr,
                            const tracking::Tracker& tracker, const tracking::TrackedFrame& frame);

}  // namespace mocap::eval
