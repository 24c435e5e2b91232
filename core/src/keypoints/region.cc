// Regions of interest and their mapping to and from the tensors (see region.h).
#include "mocap/core/keypoints/region.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace mocap::keypoints {

Region region_from_alignment(const Eigen::Vector2f& centre, const Eigen::Vector2f& toward_head,
                             float margin) {
  const Eigen::Vector2f up = toward_head - centre;
  Region r;
  r.centre = centre;
  r.size = 2.0f * up.norm() * margin;
  // The region's up axis, (sin r, -cos r) in image coordinates, along `up`.
  r.rotation = std::atan2(up.x(), -up.y());
  return r;
}

Region letterbox_region(int width, int height) {
  Region r;
  r.centre = {0.5f * static_cast<float>(width), 0.5f * static_cast<float>(height)};
  r.size = static_cast<float>(std::max(width, height));
  return r;
}

Eigen::Vector2f tensor_to_image(const Region& r, const Eigen::Vector2f& tensor_px, int n) {
  const Eigen::Vector2f local =
      (tensor_px / static_cast<float>(n) - Eigen::Vector2f(0.5f, 0.5f)) * r.size;
  return r.centre + Eigen::Rotation2Df(r.rotation) * local;
}

Eigen::Vector2f image_to_tensor(const Region& r, const Eigen::Vector2f& image_px, int n) {
  const Eigen::Vector2f local = Eigen::Rotation2Df(-r.rotation) * (image_px - r.centre);
  return (local / r.size + Eigen::Vector2f(0.5f, 0.5f)) * static_cast<float>(n);
}

}  // namespace mocap::keypoints
