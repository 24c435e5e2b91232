// A picture of one frame the pose network tracked (see keypoint_snapshot.h).
#include "mocap/eval/keypoint_snapshot.h"

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "mocap/eval/track_snapshot.h"

namespace mocap::eval {

void draw_keypoints(cv::Mat& img, const keypoints::PoseLandmarks& landmarks, bool found,
                    const tracking::TrackedFrame& frame, BodyKind body, const Joints2* truth) {
  const keypoints::Region& r = landmarks.region;
  if (r.valid()) {
    cv::Point corners[4];
    const Eigen::Rotation2Df rot(r.rotation);
    const float h = 0.5f * r.size;
    const Eigen::Vector2f offsets[4] = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2f p = r.centre + rot * offsets[i];
      corners[i] = cv::Point(static_cast<int>(p.x()), static_cast<int>(p.y()));
    }
    cv::polylines(img, std::vector<cv::Point>(corners, corners + 4), true, cv::Scalar(255, 200, 0),
                  1, cv::LINE_AA);
  }
  if (found)
    for (int i = 0; i < keypoints::kLandmarks; ++i) {
      const keypoints::Landmark& l = landmarks.points[static_cast<std::size_t>(i)];
      cv::circle(img, cv::Point2f(l.image.x(), l.image.y()), 2,
                 l.visibility >= 0.5f ? cv::Scalar(0, 255, 0) : cv::Scalar(160, 160, 160),
                 cv::FILLED, cv::LINE_AA);
    }
  draw_joints(img, frame, body);
  if (truth)
    for (int j = 0; j < joint_count(body); ++j) {
      const Eigen::Vector2f& p = (*truth)[static_cast<std::size_t>(j)];
      cv::drawMarker(img, cv::Point(static_cast<int>(p.x()), static_cast<int>(p.y())),
                     cv::Scalar(255, 60, 0), cv::MARKER_CROSS, 9, 2);
    }
}

Status write_keypoint_snapshot(const std::string& path, const cv::Mat& bgr,
                               const keypoints::KeypointTracker& tracker,
                               const tracking::TrackedFrame& frame, BodyKind body,
                               const Joints2* truth) {
  return write_snapshot(path, bgr, [&](cv::Mat& img) {
    draw_keypoints(img, tracker.landmarks(), tracker.found(), frame, body, truth);
  });
}

}  // namespace mocap::eval
