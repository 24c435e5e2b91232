// A picture of one tracked frame (see track_snapshot.h).
#include "mocap/eval/track_snapshot.h"

#include <cmath>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace mocap::eval {

void draw_joints(cv::Mat& img, const tracking::TrackedFrame& frame, BodyKind body) {
  const Joints2& j = frame.joints.joints;
  const auto pt = [&](Joint k) {
    const auto& v = j[index(k)];
    return cv::Point(static_cast<int>(std::lround(v.x())), static_cast<int>(std::lround(v.y())));
  };
  for (int l = 0; l < link_count(body); ++l) {
    const Link& link = kLinks[static_cast<std::size_t>(l)];
    cv::line(img, pt(link.parent), pt(link.child), cv::Scalar(255, 255, 255), 2);
  }
  for (int k = 0; k < joint_count(body); ++k) {
    const bool seen = frame.joints.flags[static_cast<std::size_t>(k)] == tracking::JointFlag::seen;
    cv::circle(img, pt(static_cast<Joint>(k)), 4,
               seen ? cv::Scalar(0, 0, 255) : cv::Scalar(0, 255, 255), cv::FILLED);
  }
}

void draw_tracking(cv::Mat& img, const tracking::Tracker& tracker,
                   const tracking::TrackedFrame& frame) {
  using tracking::Part;
  const tracking::CellMasks& m = tracker.masks();
  img *= 0.55;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const int cx = x / 2, cy = y / 2;
      if (cx >= m.width || cy >= m.height) continue;
      auto& px = img.at<cv::Vec3b>(y, x);
      if (m.at(m.skin, cx, cy))
        px = cv::Vec3b(80, 220, 255);
      else if (m.at(m.gold, cx, cy))
        px = cv::Vec3b(0, 160, 255);
    }
  const cv::Scalar part_colour[tracking::kPartCount] = {{255, 255, 0}, {0, 255, 0}, {255, 0, 255},
                                                        {0, 128, 255}, {0, 255, 0}, {255, 0, 255}};
  const int nparts = tracker.config().body == BodyKind::full ? tracking::kPartCount : 4;
  for (int p = 0; p < nparts; ++p) {
    const tracking::PartState& s = tracker.parts().part(static_cast<Part>(p));
    if (s.status == tracking::PartStatus::lost) continue;
    const tracking::Ellipse& e = s.ellipse;
    const float a = 2.0f * std::sqrt(e.major), b = 2.0f * std::sqrt(e.minor);
    const float angle = std::atan2(e.axis.y(), e.axis.x()) * 180.0f / 3.14159265f;
    const cv::Point2f c(e.centre.x(), e.centre.y());
    const int thickness = s.status == tracking::PartStatus::found ? 2 : 1;
    cv::ellipse(img, cv::RotatedRect(c, cv::Size2f(2 * a, 2 * b), angle), part_colour[p],
                thickness);
    const cv::Point2f d(e.axis.x() * a, e.axis.y() * a);
    cv::line(img, c - d, c + d, part_colour[p], 1);
  }
  draw_joints(img, frame, tracker.config().body);
  for (int c = 0; c < frame.evidence.cue_count; ++c) {
    const auto& cue = frame.evidence.cues[static_cast<std::size_t>(c)];
    cv::drawMarker(img, cv::Point(static_cast<int>(cue.at.x()), static_cast<int>(cue.at.y())),
                   cv::Scalar(255, 80, 80), cv::MARKER_DIAMOND, 12, 2);
  }
}

Status write_snapshot(const std::string& path, const cv::Mat& bgr,
                      const std::function<void(cv::Mat&)>& draw) {
  cv::Mat img = bgr.clone();
  // Posterized (4 bits per channel) so that the sensor noise does not bloat the PNG.
  cv::bitwise_and(img, cv::Scalar(0xF0, 0xF0, 0xF0), img);
  draw(img);
  if (!cv::imwrite(path, img, {cv::IMWRITE_PNG_COMPRESSION, 9}))
    return Error{"cannot write snapshot " + path};
  return Ok{};
}

Status write_track_snapshot(const std::string& path, const cv::Mat& bgr,
                            const tracking::Tracker& tracker, const tracking::TrackedFrame& frame) {
  return write_snapshot(path, bgr, [&](cv::Mat& img) { draw_tracking(img, tracker, frame); });
}

}  // namespace mocap::eval
