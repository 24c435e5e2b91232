// Per-frame tables of a pose cost that is a sum of parts over few links.
#include "mocap/core/factored_cost.h"

#include "mocap/core/check.h"

namespace mocap {

FactoredTables::FactoredTables(std::span<const std::uint16_t> part_links, BodyKind body)
    : body_(body), parts_(static_cast<int>(part_links.size())) {
  MOCAP_CHECK(parts_ <= kMaxParts, "too many parts");
  for (int p = 0; p < parts_; ++p) {
    int n = 0;
    for (int l = 0; l < kMaxLinks; ++l) {
      if (!(part_links[static_cast<std::size_t>(p)] >> l & 1U)) continue;
      MOCAP_CHECK(n < kMaxPartLinks, "a part reads too many links");
      links_[static_cast<std::size_t>(p)][static_cast<std::size_t>(n++)] =
          static_cast<std::int8_t>(l);
    }
    link_count_[static_cast<std::size_t>(p)] = n;
  }
}

bool FactoredTables::holds(const FrameGeometry& g) const {
  if (!filled_ || g.neck_px != g_.neck_px || g.height_px != g_.height_px) return false;
  for (int l = 0; l < link_count(body_); ++l)
    if (g.d2[static_cast<std::size_t>(l)] != g_.d2[static_cast<std::size_t>(l)] ||
        g.dz[static_cast<std::size_t>(l)] != g_.dz[static_cast<std::size_t>(l)])
      return false;
  return true;
}

bool FactoredTables::lookup(const Joints3& pose, FlipMask& mask) const {
  if (!filled_) return false;
  if (pose[static_cast<std::size_t>(mocap::index(Joint::neck))] !=
      Eigen::Vector3f(g_.neck_px.x(), -g_.neck_px.y(), 0.0f))
    return false;
  mask = 0;
  for (int l = 0; l < link_count(body_); ++l) {
    const Eigen::Vector3f& parent = pose[static_cast<std::size_t>(mocap::index(kLinks[l].parent))];
    const Eigen::Vector3f& child = pose[static_cast<std::size_t>(mocap::index(kLinks[l].child))];
    const auto u = static_cast<std::size_t>(l);
    const bool toward = child.z() > parent.z();
    const float z = toward ? g_.dz[u] : -g_.dz[u];
    if (child != parent + Eigen::Vector3f(g_.d2[u].x(), g_.d2[u].y(), z)) return false;
    if (toward) mask = static_cast<FlipMask>(mask | 1U << l);
  }
  return true;
}

int FactoredTables::index(int part, FlipMask mask) const {
  const auto& links = links_[static_cast<std::size_t>(part)];
  const int n = link_count_[static_cast<std::size_t>(part)];
  int s = 0;
  for (int i = 0; i < n; ++i) s |= (mask >> links[static_cast<std::size_t>(i)] & 1) << i;
  return s;
}

float FactoredTables::sum(FlipMask mask) const {
  float total = 0;
  for (int p = 0; p < parts_; ++p) total += table_[static_cast<std::size_t>(p)][index(p, mask)];
  return total;
}

}  // namespace mocap
