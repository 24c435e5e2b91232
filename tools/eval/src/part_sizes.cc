// Part sizes against depth through a pinhole camera (see part_sizes.h).
#include "mocap/eval/part_sizes.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mocap::eval {
namespace {

using tracking::Part;

double depth_of(Part p, const Joints3& pose) {
  const auto z = [&pose](Joint j) { return static_cast<double>(pose[index(j)].z()); };
  switch (p) {
    case Part::head: return z(Joint::head);
    case Part::left_hand: return 0.5 * (z(Joint::left_elbow) + z(Joint::left_wrist));
    case Part::right_hand: return 0.5 * (z(Joint::right_elbow) + z(Joint::right_wrist));
    case Part::belt: return z(Joint::waist);
    case Part::left_foot: return z(Joint::left_ankle);
    case Part::right_foot: return z(Joint::right_ankle);
  }
  return 0;
}

bool by_spread(Part p) { return p == Part::left_hand || p == Part::right_hand || p == Part::belt; }

nlohmann::json stats(const std::vector<double>& v) {
  if (v.empty()) return {{"frames", 0}};
  double sum = 0, sq = 0;
  for (double x : v) sum += x;
  const double mean = sum / static_cast<double>(v.size());
  for (double x : v) sq += (x - mean) * (x - mean);
  return {
      {"frames", v.size()}, {"bias", mean}, {"sd", std::sqrt(sq / static_cast<double>(v.size()))}};
}

}  // namespace

void PartSizeRecorder::add(const tracking::PartTracker& parts) {
  auto& row = sizes_.emplace_back();
  for (int k = 0; k < tracking::kPartCount; ++k) {
    const Part p = static_cast<Part>(k);
    const tracking::PartState& s = parts.part(p);
    const bool whole = s.status == tracking::PartStatus::found && !s.merged;
    row[static_cast<std::size_t>(k)] =
        !whole ? std::numeric_limits<float>::quiet_NaN()
               : std::sqrt(by_spread(p) ? s.ellipse.minor : s.area_seen);
  }
}

nlohmann::json PartSizeRecorder::report(const std::vector<Joints3>& truth,
                                        std::size_t calibration_frames, std::size_t first_scored,
                                        double distance_px) const {
  const std::size_t frames = std::min(sizes_.size(), truth.size());
  const double d = distance_px;
  std::array<double, tracking::kPartCount> reference{};
  std::array<double, tracking::kPartCount> reference_depth{};
  for (int k = 0; k < tracking::kPartCount; ++k) {
    std::vector<double> seen, depth;
    for (std::size_t f = 0; f < std::min(calibration_frames, frames); ++f) {
      const float v = sizes_[f][static_cast<std::size_t>(k)];
      if (std::isnan(v)) continue;
      seen.push_back(v);
      depth.push_back(depth_of(static_cast<Part>(k), truth[f]));
    }
    const auto median = [](std::vector<double> v) {
      if (v.empty()) return std::nan("");
      std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
      return v[v.size() / 2];
    };
    reference[static_cast<std::size_t>(k)] = median(seen);
    reference_depth[static_cast<std::size_t>(k)] = median(depth);
  }
  // Each frame's measured size ratio over the true one, per part; NaN where not seen.
  const auto ratio = [&](std::size_t f, int k) {
    const double v = sizes_[f][static_cast<std::size_t>(k)];
    const double ref = reference[static_cast<std::size_t>(k)];
    if (std::isnan(v) || !(ref > 0)) return std::nan("");
    const double truth_ratio = (d - reference_depth[static_cast<std::size_t>(k)]) /
                               (d - depth_of(static_cast<Part>(k), truth[f]));
    return v / ref / truth_ratio;
  };
  nlohmann::json out;
  const int belt = index(Part::belt);
  for (int k = 0; k < tracking::kPartCount; ++k) {
    std::vector<double> alone, against_belt;
    for (std::size_t f = first_scored; f < frames; ++f) {
      const double r = ratio(f, k);
      if (std::isnan(r)) continue;
      alone.push_back(r - 1);
      const double b = ratio(f, belt);
      if (k != belt && !std::isnan(b)) against_belt.push_back(r / b - 1);
    }
    nlohmann::json j = stats(alone);
    if (k != belt) j["sd_against_belt"] = stats(against_belt).value("sd", std::nan(""));
    out[tracking::part_name(static_cast<Part>(k))] = j;
  }
  out["depth_px_per_share"] = d;  // a 1% size error is a depth error of 0.01 D
  return out;
}

}  // namespace mocap::eval
