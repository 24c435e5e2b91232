// take.bvh writing (see take_bvh.h).
#include "mocap/firmware/take_bvh.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>

namespace mocap::firmware {
namespace {

constexpr int kNone = -1;

// One BVH node: at model joint `at`, rotated to aim its rest link at model joint `aim`.
struct Node {
  const char* name;  // nullptr for an End Site
  int parent;        // node index
  int at;            // model joint at its position, or kNone for a fixed End Site
  int aim;           // model joint its rotation points its child at, or kNone
  bool full_only;
};

constexpr int J(Joint j) { return static_cast<int>(j); }

// Depth-first, as written. End Sites of wrists and ankles are short hands and feet.
constexpr std::array<Node, 24> kNodes{{
    {"waist", kNone, J(Joint::waist), kNone, false},                       // 0 root
    {"torso", 0, J(Joint::waist), J(Joint::neck), false},                  // 1
    {"neck", 1, J(Joint::neck), J(Joint::head), false},                    // 2
    {nullptr, 2, J(Joint::head), kNone, false},                            // 3 head top
    {"left_clavicle", 1, J(Joint::neck), J(Joint::left_shoulder), false},  // 4
    {"left_shoulder", 4, J(Joint::left_shoulder), J(Joint::left_elbow), false},
    {"left_elbow", 5, J(Joint::left_elbow), J(Joint::left_wrist), false},
    {"left_wrist", 6, J(Joint::left_wrist), kNone, false},
    {nullptr, 7, kNone, kNone, false},                                       // 8 hand
    {"right_clavicle", 1, J(Joint::neck), J(Joint::right_shoulder), false},  // 9
    {"right_shoulder", 9, J(Joint::right_shoulder), J(Joint::right_elbow), false},
    {"right_elbow", 10, J(Joint::right_elbow), J(Joint::right_wrist), false},
    {"right_wrist", 11, J(Joint::right_wrist), kNone, false},
    {nullptr, 12, kNone, kNone, false},                             // 13 hand
    {"left_pelvis", 0, J(Joint::waist), J(Joint::left_hip), true},  // 14
    {"left_hip", 14, J(Joint::left_hip), J(Joint::left_knee), true},
    {"left_knee", 15, J(Joint::left_knee), J(Joint::left_ankle), true},
    {"left_ankle", 16, J(Joint::left_ankle), kNone, true},
    {nullptr, 17, kNone, kNone, true},                                // 18 foot
    {"right_pelvis", 0, J(Joint::waist), J(Joint::right_hip), true},  // 19
    {"right_hip", 19, J(Joint::right_hip), J(Joint::right_knee), true},
    {"right_knee", 20, J(Joint::right_knee), J(Joint::right_ankle), true},
    {"right_ankle", 21, J(Joint::right_ankle), kNone, true},
    {nullptr, 22, kNone, kNone, true},  // 23 foot
}};

// The rest pose (T-pose, facing +z) from the link lengths.
Joints3 rest_pose(const LinkLengthsM& l) {
  Joints3 p{};
  auto set = [&p](Joint j, Joint from, const Eigen::Vector3f& d, double length) {
    p[index(j)] = p[index(from)] + d * static_cast<float>(length);
  };
  const Eigen::Vector3f x(1, 0, 0), y(0, 1, 0);
  p[index(Joint::waist)] = Eigen::Vector3f::Zero();
  set(Joint::neck, Joint::waist, y, l[link::torso]);
  set(Joint::head, Joint::neck, y, l[link::head]);
  set(Joint::left_shoulder, Joint::neck, x, l[link::left_clavicle]);
  set(Joint::left_elbow, Joint::left_shoulder, x, l[link::left_upper_arm]);
  set(Joint::left_wrist, Joint::left_elbow, x, l[link::left_forearm]);
  set(Joint::right_shoulder, Joint::neck, -x, l[link::right_clavicle]);
  set(Joint::right_elbow, Joint::right_shoulder, -x, l[link::right_upper_arm]);
  set(Joint::right_wrist, Joint::right_elbow, -x, l[link::right_forearm]);
  set(Joint::left_hip, Joint::waist, x, l[link::left_pelvis]);
  set(Joint::left_knee, Joint::left_hip, -y, l[link::left_thigh]);
  set(Joint::left_ankle, Joint::left_knee, -y, l[link::left_shank]);
  set(Joint::right_hip, Joint::waist, -x, l[link::right_pelvis]);
  set(Joint::right_knee, Joint::right_hip, -y, l[link::right_thigh]);
  set(Joint::right_ankle, Joint::right_knee, -y, l[link::right_shank]);
  return p;
}

Eigen::Vector3d pos(const Joints3& p, int j) {
  return p[static_cast<std::size_t>(j)].cast<double>();
}

Eigen::Vector3d end_site_offset(int node) {
  if (node == 8) return {0.08, 0, 0};    // left hand
  if (node == 13) return {-0.08, 0, 0};  // right hand
  return {0, -0.04, 0.1};                // feet, forward
}

bool in_body(const Node& n, BodyKind body) { return body == BodyKind::full || !n.full_only; }

void append(std::string& s, const char* format, double a, double b, double c) {
  char buf[128];
  const int n = std::snprintf(buf, sizeof buf, format, a, b, c);
  if (n > 0) s.append(buf, static_cast<std::size_t>(n));
}

}  // namespace

std::string take_bvh_joint_name(Joint j) {
  if (j == Joint::head) return "neck:end";
  return std::string(joint_name(j));
}

LinkLengthsM median_link_lengths(BodyKind body, const std::vector<Joints3>& frames) {
  LinkLengthsM lengths{};
  std::vector<double> v(frames.size());
  for (int l = 0; l < link_count(body) && !frames.empty(); ++l) {
    const Link& link = kLinks[static_cast<std::size_t>(l)];
    for (std::size_t f = 0; f < frames.size(); ++f)
      v[f] = (pos(frames[f], J(link.child)) - pos(frames[f], J(link.parent))).norm();
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    lengths[static_cast<std::size_t>(l)] = v[v.size() / 2];
  }
  return lengths;
}

std::string take_bvh_header(BodyKind body, const LinkLengthsM& lengths_m, long frames, double fps) {
  const Joints3 rest = rest_pose(lengths_m);
  std::string s = "HIERARCHY\n";
  // Nodes are depth-first; close braces when the next node is not a descendant.
  std::vector<int> open;  // node indices whose braces are open
  for (std::size_t i = 0; i < kNodes.size(); ++i) {
    const Node& n = kNodes[i];
    if (!in_body(n, body)) continue;
    while (!open.empty() && open.back() != n.parent) {
      open.pop_back();
      s += std::string(2 * open.size(), ' ') + "}\n";
    }
    const std::string indent(2 * open.size(), ' ');
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    if (n.parent != kNone) {
      const int from = kNodes[static_cast<std::size_t>(n.parent)].at;
      offset = n.at == kNone ? end_site_offset(static_cast<int>(i))
                             : Eigen::Vector3d(pos(rest, n.at) - pos(rest, from));
    }
    if (!n.name)
      s += indent + "End Site\n";
    else
      s += indent + (n.parent == kNone ? "ROOT " : "JOINT ") + n.name + "\n";
    s += indent + "{\n";
    append(s, (indent + "  OFFSET %.6f %.6f %.6f\n").c_str(), offset.x(), offset.y(), offset.z());
    if (n.name)
      s += indent + (n.parent == kNone ? "  CHANNELS 6 Xposition Yposition Zposition Zrotation "
                                         "Xrotation Yrotation\n"
                                       : "  CHANNELS 3 Zrotation Xrotation Yrotation\n");
    open.push_back(static_cast<int>(i));
  }
  while (!open.empty()) {
    open.pop_back();
    s += std::string(2 * open.size(), ' ') + "}\n";
  }
  s += "MOTION\nFrames: " + std::to_string(frames) + "\n";
  char buf[64];
  std::snprintf(buf, sizeof buf, "Frame Time: %.8f\n", 1.0 / fps);
  s += buf;
  return s;
}

void append_take_bvh_frame(std::string& out, BodyKind body, const LinkLengthsM& lengths_m,
                           const Joints3& frame) {
  const Joints3 rest = rest_pose(lengths_m);
  std::array<Eigen::Matrix3d, kNodes.size()> world{};
  bool first = true;
  for (std::size_t i = 0; i < kNodes.size(); ++i) {
    const Node& n = kNodes[i];
    if (!in_body(n, body) || !n.name) continue;
    const Eigen::Matrix3d parent =
        n.parent == kNone ? Eigen::Matrix3d::Identity() : world[static_cast<std::size_t>(n.parent)];
    Eigen::Matrix3d local = Eigen::Matrix3d::Identity();
    if (n.aim != kNone) {
      const Eigen::Vector3d rest_dir = pos(rest, n.aim) - pos(rest, n.at);
      const Eigen::Vector3d want = parent.transpose() * (pos(frame, n.aim) - pos(frame, n.at));
      if (rest_dir.norm() > 1e-9 && want.norm() > 1e-9 && want.allFinite())
        local = Eigen::Quaterniond::FromTwoVectors(rest_dir, want).toRotationMatrix();
    }
    world[i] = parent * local;
    // Zrotation Xrotation Yrotation: local = Rz(a) Rx(b) Ry(c), so R(2,1) = sin b,
    // R(0,1) = -sin a cos b, R(1,1) = cos a cos b, R(2,0) = -cos b sin c, R(2,2) = cos b cos c.
    // b in [-90, 90] degrees: the small angles for small turns.
    const double b = std::asin(std::clamp(local(2, 1), -1.0, 1.0));
    const double a = std::atan2(-local(0, 1), local(1, 1));
    const double c = std::atan2(-local(2, 0), local(2, 2));
    const Eigen::Vector3d zxy = Eigen::Vector3d(a, b, c) * (180.0 / M_PI);
    if (first) {
      const Eigen::Vector3d root = pos(frame, n.at);
      append(out, "%.6f %.6f %.6f", root.x(), root.y(), root.z());
      first = false;
    }
    append(out, " %.6f %.6f %.6f", zxy.x(), zxy.y(), zxy.z());
  }
  out += "\n";
}

std::string take_bvh_text(BodyKind body, const LinkLengthsM& lengths_m,
                          const std::vector<Joints3>& frames, double fps) {
  std::string s = take_bvh_header(body, lengths_m, static_cast<long>(frames.size()), fps);
  for (const Joints3& frame : frames) append_take_bvh_frame(s, body, lengths_m, frame);
  return s;
}

}  // namespace mocap::firmware
