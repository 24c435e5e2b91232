// The dancer renderer: solids -> z-buffered, Lambert-shaded pixels with part labels.
#include "mocap/sim/dancer_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mocap/sim/pose_source.h"
#include "rehearsal_hall.h"
#include "solids.h"

namespace mocap::sim {

PartLabel label_of(BodyPart p) {
  switch (p) {
    case BodyPart::head:
    case BodyPart::neck: return PartLabel::skin_head;
    case BodyPart::forearm_left: return PartLabel::skin_forearm_left;
    case BodyPart::forearm_right: return PartLabel::skin_forearm_right;
    case BodyPart::hand_left: return PartLabel::skin_hand_left;
    case BodyPart::hand_right: return PartLabel::skin_hand_right;
    case BodyPart::foot_left: return PartLabel::skin_foot_left;
    case BodyPart::foot_right: return PartLabel::skin_foot_right;
    case BodyPart::belt: return PartLabel::belt;
    default: return PartLabel::costume;
  }
}

namespace {
using Eigen::Vector3d;

// One key light from the upper left front, plus ambient light from the hall.
const Vector3d kLight = Vector3d(-0.35, 0.55, 0.75).normalized();
const Vector3d kHalf = (kLight + Vector3d::UnitZ()).normalized();  // Blinn half vector
constexpr double kAmbient = 0.42, kDiffuse = 0.58;

struct Material {
  cv::Vec3d albedo;
  double specular;  // silk has a sheen, gold shines, skin barely
  double shininess;
  bool metal;  // highlights take the albedo's colour
};

Material material_of(BodyPart p, const Appearance& look) {
  const PartLabel l = label_of(p);
  if (l == PartLabel::belt)
    return {cv::Vec3d(look.belt[0], look.belt[1], look.belt[2]), 0.7, 24, true};
  if (l == PartLabel::costume)
    return {cv::Vec3d(look.costume[0], look.costume[1], look.costume[2]), 0.18, 12, false};
  return {cv::Vec3d(look.skin[0], look.skin[1], look.skin[2]), 0.05, 10, false};
}

cv::Vec3b shade(const Material& m, const Vector3d& n) {
  const double diffuse = kAmbient + kDiffuse * std::max(0.0, n.dot(kLight));
  double spec = std::max(0.0, n.dot(kHalf));
  spec = m.specular * std::pow(spec, m.shininess);
  cv::Vec3b out;
  for (int k = 0; k < 3; ++k) {
    const double highlight = m.metal ? m.albedo[k] * 1.3 : 255.0;
    out[k] = cv::saturate_cast<std::uint8_t>(m.albedo[k] * diffuse + highlight * spec);
  }
  return out;
}

// cv::Mat::setTo allocates a scratch buffer for wide regions; the frame loop must not.
template <typename T>
void fill(cv::Mat& m, const cv::Rect& r, T value) {
  for (int row = r.y; row < r.y + r.height; ++row) {
    T* p = m.ptr<T>(row) + r.x;
    std::fill(p, p + r.width, value);
  }
}

// The head's features, on the unit sphere of its ellipsoid (x toward the dancer's left, y up, z
// the way she faces): dark hair over the crown and the back, eyes and brows, lips. A real face
// tells a pose network which way the dancer faces; a blank head leaves left and right to chance.
enum class HeadFeature : std::uint8_t { skin, hair, eye, lips };
HeadFeature head_feature(const Vector3d& u) {
  const double ax = std::abs(u.x());
  if (u.y() > 0.55 || (u.z() < 0.2 && u.y() > -0.3) || (u.z() < -0.3)) return HeadFeature::hair;
  if (u.z() > 0.45) {
    if (std::hypot(ax - 0.36, u.y() - 0.17) < 0.11) return HeadFeature::eye;
    if (std::abs(u.y() - 0.34) < 0.035 && ax > 0.2 && ax < 0.55) return HeadFeature::hair;  // brows
    if (std::abs(u.y() + 0.45) < 0.06 && ax < 0.24) return HeadFeature::lips;
  }
  return HeadFeature::skin;
}

cv::Rect grown(const cv::Rect& r, int by, const cv::Size& size) {
  if (r.empty()) return r;
  return cv::Rect(r.x - by, r.y - by, r.width + 2 * by, r.height + 2 * by) &
         cv::Rect(0, 0, size.width, size.height);
}
}  // namespace

DancerRenderer::DancerRenderer(int width, int height, const Appearance& look, bool blur)
    : look_(look), blur_(blur) {
  raw_background_ = detail::paint_rehearsal_hall(width, height, look);
  background_ = raw_background_.clone();
  if (blur_) detail::blur3x3(raw_background_, background_, cv::Rect(0, 0, width, height));
  composite_ = raw_background_.clone();
  out_ = background_.clone();
  labels_ = cv::Mat(height, width, CV_8UC1, cv::Scalar(0));
  parts_ = cv::Mat(height, width, CV_8UC1, cv::Scalar(kNoPart));
  depth_ = cv::Mat(height, width, CV_32FC1, cv::Scalar(-std::numeric_limits<double>::infinity()));
}

void DancerRenderer::render(const Joints3& pose, float body_height_px,
                            const Magnification& magnification) {
  const cv::Size size = out_.size();
  // Undo the last render where it drew.
  if (!drawn_.empty()) {
    raw_background_(drawn_).copyTo(composite_(drawn_));
    fill(labels_, drawn_, std::uint8_t{0});
    fill(parts_, drawn_, kNoPart);
    fill(depth_, drawn_, -std::numeric_limits<float>::infinity());
    const cv::Rect margin = grown(drawn_, 1, size);
    background_(margin).copyTo(out_(margin));
  }
  const bool legs = has_legs(pose);
  detail::Solids solids;
  detail::build_solids(pose, body_height_px, magnification, legs, solids);
  drawn_ = cv::Rect();
  for (int i = 0; i < solids.count; ++i) {
    const detail::Solid& s = solids.items[i];
    const int c0 = std::max(0, static_cast<int>(std::ceil(s.x0)));
    const int c1 = std::min(size.width - 1, static_cast<int>(std::floor(s.x1)));
    const int r0 = std::max(0, static_cast<int>(std::ceil(-s.y1)));
    const int r1 = std::min(size.height - 1, static_cast<int>(std::floor(-s.y0)));
    if (c0 > c1 || r0 > r1) continue;
    const cv::Rect box(c0, r0, c1 - c0 + 1, r1 - r0 + 1);
    drawn_ = drawn_.empty() ? box : (drawn_ | box);
    const Material material = material_of(s.part, look_);
    const auto part = static_cast<std::uint8_t>(s.part);
    const auto label = static_cast<std::uint8_t>(label_of(s.part));
    detail::Hit hit{};
    for (int row = r0; row <= r1; ++row) {
      auto* z = depth_.ptr<float>(row);
      auto* ids = parts_.ptr<std::uint8_t>(row);
      auto* labels = labels_.ptr<std::uint8_t>(row);
      auto* colour = composite_.ptr<cv::Vec3b>(row);
      for (int col = c0; col <= c1; ++col) {
        if (!detail::intersect(s, col, -row, hit) || hit.z <= z[col]) continue;
        z[col] = static_cast<float>(hit.z);
        ids[col] = part;
        labels[col] = label;
        if (s.part == BodyPart::head && look_.face) {
          const HeadFeature f = head_feature(s.m * (Vector3d(col, -row, hit.z) - s.a));
          if (f == HeadFeature::hair) labels[col] = static_cast<std::uint8_t>(PartLabel::costume);
          if (f != HeadFeature::skin) {
            Material m = material;
            m.albedo = f == HeadFeature::hair
                           ? cv::Vec3d(look_.hair[0], look_.hair[1], look_.hair[2])
                       : f == HeadFeature::eye
                           ? cv::Vec3d(45, 40, 40)
                           : cv::Vec3d(0.55 * m.albedo[0], 0.5 * m.albedo[1], 0.85 * m.albedo[2]);
            colour[col] = shade(m, hit.normal);
            continue;
          }
        }
        colour[col] = shade(material, hit.normal);
      }
    }
  }
  if (!drawn_.empty()) {
    const cv::Rect margin = grown(drawn_, 1, size);
    if (blur_) {
      detail::blur3x3(composite_, out_, margin);
    } else {
      composite_(margin).copyTo(out_(margin));
    }
  }
  update_visibility(pose, legs);
}

void DancerRenderer::update_visibility(const Joints3& pose, bool legs) {
  visible_.fill(false);
  const int joints = legs ? kJointCount : kUpperJointCount;
  for (int j = 0; j < joints; ++j) {
    if (!pose[j].allFinite()) continue;
    const long col = std::lround(pose[j].x()), row = std::lround(-pose[j].y());
    if (col < 0 || row < 0 || col >= parts_.cols || row >= parts_.rows) continue;
    const std::uint8_t part = parts_.at<std::uint8_t>(static_cast<int>(row), static_cast<int>(col));
    visible_[j] = part != kNoPart && ((detail::joint_parts(static_cast<Joint>(j)) >> part) & 1U);
  }
}

}  // namespace mocap::sim
