// The trunk's frame and frames carried along a limb.
#include "mocap/core/body_frame.h"

#include <cmath>

namespace mocap {

bool make_body_frame(const Eigen::Vector3f& lateral, const Eigen::Vector3f& up, BodyFrame& f) {
  const float uu = up.squaredNorm();
  const float ll = lateral.squaredNorm();
  if (!(uu > 1e-12f) || !(ll > 1e-12f)) return false;  // also NaN
  const Eigen::Vector3f u = up / std::sqrt(uu);
  const Eigen::Vector3f forward = lateral.cross(u);
  const float s2 = forward.squaredNorm();
  if (!(s2 > kMinBodyFrameSine * kMinBodyFrameSine * ll)) return false;
  f.forward = forward / std::sqrt(s2);
  f.up = u;
  f.lateral = u.cross(f.forward);
  return true;
}

bool carried(const BodyFrame& f, const Eigen::Vector3f& limb, const Eigen::Vector3f& v,
             Eigen::Vector3f& out, float* carry) {
  const float ll = limb.squaredNorm();
  if (!(ll > 1e-12f) || !(v.squaredNorm() > 1e-12f)) return false;
  const Eigen::Vector3f b = limb / std::sqrt(ll);
  const Eigen::Vector3f down = -f.up;
  const float c = down.dot(b);
  if (!(1.0f + c > kMinCarry)) return false;
  const Eigen::Vector3f w = down.cross(b);
  const Eigen::Vector3f wv = w.cross(v);
  out = f.local(v - wv + w.cross(wv) / (1.0f + c));
  if (carry) *carry = 1.0f + c;
  return true;
}

}  // namespace mocap
