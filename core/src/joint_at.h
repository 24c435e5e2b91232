// A joint of a 3D pose by name: the shorthand of the prior and constraint code (core-internal).
#pragma once

#include "mocap/core/body_model.h"

namespace mocap {

inline const Eigen::Vector3f& at(const Joints3& pose, Joint j) { return pose[index(j)]; }

}  // namespace mocap
