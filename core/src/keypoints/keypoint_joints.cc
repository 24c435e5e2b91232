// The body model's joints from the network's points (see keypoint_joints.h).
#include "mocap/core/keypoints/keypoint_joints.h"

#include <cmath>

namespace mocap::keypoints {
namespace {

constexpr bool lower_body(Joint j) { return index(j) >= index(Joint::waist); }

Eigen::Vector2f mid(const PoseLandmarks& l, int a, int b) {
  return 0.5f * (l.points[static_cast<std::size_t>(a)].image +
                 l.points[static_cast<std::size_t>(b)].image);
}

}  // namespace

// `mocap keypoint-fit --bvh-dir ../shared/data/mocap/cmu_more -j 2` (13,769 frames of the 55
// training clips; docs/TRACKING.md). Only the joints BlazePose has no point for get an offset:
// the limbs' points are the same anatomical joints as the skeleton's, and the offsets the fit
// finds for them (up to 0.14 U at the ankles) are the simulated dancer's geometry, not people's:
// they take the joints 0.7-1.5 px further from MediaPipe heavy's on every real video.
const std::array<JointOffset, kJointCount> KeypointJointModel::kFittedOffsets = {{
    {0.0021f, 0.2183f},    // head: the top of the head, above the ears
    {-0.0084f, -0.0015f},  // neck
    {},
    {},
    {},
    {},
    {},
    {},
    {0.0141f, 0.1005f},  // waist: above the hips' midpoint
    {},
    {},
    {},
    {},
    {},
    {},
}};
// The same command, with and without --depth-from landmarks.
const DepthCalibration KeypointJointModel::kFittedWorldDepth = {0.8986f, 25.63f};
const DepthCalibration KeypointJointModel::kFittedLandmarkDepth = {0.2439f, 25.80f};

JointBases joint_bases(const PoseLandmarks& l) {
  namespace lm = landmark;
  JointBases b;
  struct Source {
    int a, b;  // the landmarks averaged (a == b: one)
  };
  static constexpr std::array<Source, kJointCount> kSource{{
      {lm::left_ear, lm::right_ear},            // head
      {lm::left_shoulder, lm::right_shoulder},  // neck
      {lm::left_shoulder, lm::left_shoulder},
      {lm::right_shoulder, lm::right_shoulder},
      {lm::left_elbow, lm::left_elbow},
      {lm::right_elbow, lm::right_elbow},
      {lm::left_wrist, lm::left_wrist},
      {lm::right_wrist, lm::right_wrist},
      {lm::left_hip, lm::right_hip},  // waist
      {lm::left_hip, lm::left_hip},
      {lm::right_hip, lm::right_hip},
      {lm::left_knee, lm::left_knee},
      {lm::right_knee, lm::right_knee},
      {lm::left_ankle, lm::left_ankle},
      {lm::right_ankle, lm::right_ankle},
  }};
  for (int j = 0; j < kJointCount; ++j) {
    const Source s = kSource[static_cast<std::size_t>(j)];
    const Landmark& pa = l.points[static_cast<std::size_t>(s.a)];
    const Landmark& pb = l.points[static_cast<std::size_t>(s.b)];
    b.point[static_cast<std::size_t>(j)] = 0.5f * (pa.image + pb.image);
    b.z[static_cast<std::size_t>(j)] = 0.5f * (pa.z + pb.z);
    b.visibility[static_cast<std::size_t>(j)] = std::min(pa.visibility, pb.visibility);
  }
  b.up = mid(l, lm::left_shoulder, lm::right_shoulder) - mid(l, lm::left_hip, lm::right_hip);
  b.side_upper = l.points[lm::right_shoulder].image - l.points[lm::left_shoulder].image;
  b.side_lower = l.points[lm::right_hip].image - l.points[lm::left_hip].image;
  return b;
}

Joints2 joints_from_bases(const JointBases& b, const KeypointJointModel& model) {
  Joints2 out;
  for (int j = 0; j < kJointCount; ++j) {
    const JointOffset& o = model.offset[static_cast<std::size_t>(j)];
    const Eigen::Vector2f& side = lower_body(static_cast<Joint>(j)) ? b.side_lower : b.side_upper;
    out[static_cast<std::size_t>(j)] =
        b.point[static_cast<std::size_t>(j)] + o.a * side + o.b * b.up;
  }
  return out;
}

void depth_cues(const JointBases& b, const KeypointJointModel& model, BodyKind body,
                ImageEvidence& evidence) {
  for (int l = 0; l < link_count(body); ++l) {
    const Link& k = kLinks[static_cast<std::size_t>(l)];
    ScaleCue cue;
    cue.joint = static_cast<std::int8_t>(index(k.child));
    cue.reference = static_cast<std::int8_t>(index(k.parent));
    // The child nearer than the parent by this much (network depth: smaller is nearer).
    cue.depth_px = model.depth.scale * (b.z[index(k.parent)] - b.z[index(k.child)]);
    cue.sigma_px = model.depth.sigma_px;
    evidence.add(cue);
  }
}

void KeypointJointFit::add(const JointBases& b, const Joints2& truth,
                           const std::array<float, kJointCount>* truth_z) {
  ++frames_;
  for (int j = 0; j < kJointCount; ++j) {
    const auto ju = static_cast<std::size_t>(j);
    const Eigen::Vector2f r = truth[ju] - b.point[ju];
    const Eigen::Vector2f& s = lower_body(static_cast<Joint>(j)) ? b.side_lower : b.side_upper;
    const Eigen::Vector2f& u = b.up;
    if (!r.allFinite() || !s.allFinite() || !u.allFinite()) continue;
    Normal& n = normal_[ju];
    n.saa += s.dot(s);
    n.sab += s.dot(u);
    n.sbb += u.dot(u);
    n.ra += r.dot(s);
    n.rb += r.dot(u);
    n.rr += r.dot(r);
    n.n += 1;
  }
  if (!truth_z) return;
  for (int l = 0; l < kMaxLinks; ++l) {
    const Link& k = kLinks[static_cast<std::size_t>(l)];
    const auto c = index(k.child), p = index(k.parent);
    const double x = static_cast<double>(b.z[p]) - b.z[c];  // network: the child nearer by x
    const double y =
        static_cast<double>((*truth_z)[c]) - (*truth_z)[p];  // truth: + toward the camera
    if (!std::isfinite(x) || !std::isfinite(y)) continue;
    depth_xy_ += x * y;
    depth_xx_ += x * x;
    depth_yy_ += y * y;
    depth_n_ += 1;
  }
}

void KeypointJointFit::merge(const KeypointJointFit& o) {
  for (std::size_t j = 0; j < normal_.size(); ++j) {
    Normal& n = normal_[j];
    const Normal& m = o.normal_[j];
    n.saa += m.saa;
    n.sab += m.sab;
    n.sbb += m.sbb;
    n.ra += m.ra;
    n.rb += m.rb;
    n.rr += m.rr;
    n.n += m.n;
  }
  depth_xy_ += o.depth_xy_;
  depth_xx_ += o.depth_xx_;
  depth_yy_ += o.depth_yy_;
  depth_n_ += o.depth_n_;
  frames_ += o.frames_;
}

KeypointJointModel KeypointJointFit::solve(const KeypointJointModel& start,
                                           std::uint32_t joints) const {
  KeypointJointModel m = start;
  for (int j = 0; j < kJointCount; ++j) {
    if (!(joints >> j & 1U)) continue;
    const Normal& n = normal_[static_cast<std::size_t>(j)];
    const double det = n.saa * n.sbb - n.sab * n.sab;
    if (n.n < 1 || det <= 1e-9 * (n.saa * n.sbb + 1e-30)) continue;
    m.offset[static_cast<std::size_t>(j)] = {
        static_cast<float>((n.ra * n.sbb - n.rb * n.sab) / det),
        static_cast<float>((n.rb * n.saa - n.ra * n.sab) / det)};
  }
  if (depth_n_ > 0 && depth_xx_ > 0) {
    m.depth.scale = static_cast<float>(depth_xy_ / depth_xx_);
    m.depth.sigma_px = static_cast<float>(depth_rms_px(m));
  }
  return m;
}

double KeypointJointFit::rms_px(const KeypointJointModel& model) const {
  double sse = 0, n = 0;
  for (int j = 0; j < kJointCount; ++j) {
    const Normal& q = normal_[static_cast<std::size_t>(j)];
    const double a = model.offset[static_cast<std::size_t>(j)].a,
                 b = model.offset[static_cast<std::size_t>(j)].b;
    sse += q.rr - 2 * (a * q.ra + b * q.rb) + a * a * q.saa + 2 * a * b * q.sab + b * b * q.sbb;
    n += q.n;
  }
  return n > 0 ? std::sqrt(std::max(0.0, sse) / n) : 0.0;
}

double KeypointJointFit::rms_without_offsets_px() const {
  KeypointJointModel zero;
  zero.offset = {};
  return rms_px(zero);
}

double KeypointJointFit::depth_rms_px(const KeypointJointModel& model) const {
  if (depth_n_ <= 0) return 0.0;
  const double k = model.depth.scale;
  return std::sqrt(std::max(0.0, depth_yy_ - 2 * k * depth_xy_ + k * k * depth_xx_) / depth_n_);
}

}  // namespace mocap::keypoints
