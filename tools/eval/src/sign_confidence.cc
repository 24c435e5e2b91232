// The calibration of the decoder's sign confidence (see sign_confidence.h).
#include "sign_confidence.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "mocap/eval/metrics.h"

namespace mocap::eval {
namespace {

// Calibration of the per-link sign confidence: over the link-frames that flip accuracy counts,
// bins of predicted confidence against the observed share of right signs; for all of them, for
// the signs the search decided and for those the depth smoother gave (links in the plane). And
// the share of right decided signs per cost-margin bin (the knots of kConfidenceMarginKnots),
// from which scripts/fit_confidence fits the decoder's confidence table.
class ConfidenceCalibration {
 public:
  static constexpr int kBins = 5;  // [0.5, 0.6), ..., [0.9, 1.0]
  void add(double confidence, bool right) {
    const double c = std::clamp(confidence, 0.5, 1.0);
    const int b = std::min(static_cast<int>((c - 0.5) * 2 * kBins), kBins - 1);
    ++count_[b];
    right_[b] += right;
    predicted_[b] += c;
    brier_ += (c - right) * (c - right);
    ++total_;
  }
  nlohmann::json json() const {
    nlohmann::json bins = nlohmann::json::array();
    double ece = 0;
    for (int b = 0; b < kBins; ++b) {
      const double lo = 0.5 + 0.5 * b / kBins;
      nlohmann::json bin = {{"lo", lo}, {"hi", lo + 0.5 / kBins}, {"count", count_[b]}};
      if (count_[b] > 0) {
        const double p = predicted_[b] / count_[b], o = static_cast<double>(right_[b]) / count_[b];
        bin["mean_confidence"] = p;
        bin["accuracy"] = o;
        ece += std::abs(p - o) * count_[b];
      }
      bins.push_back(bin);
    }
    return {{"bins", bins},
            {"link_frames", total_},
            {"expected_calibration_error", total_ ? ece / total_ : 0.0},
            {"brier", total_ ? brier_ / total_ : 0.0}};
  }

 private:
  std::array<int, kBins> count_{}, right_{};
  std::array<double, kBins> predicted_{};
  double brier_ = 0;
  int total_ = 0;
};

}  // namespace

nlohmann::json sign_confidence_json(const Scene& scene, const std::vector<PoseEstimate>& online,
                                    BodyKind body) {
  ConfidenceCalibration all, decided, in_plane;
  constexpr std::size_t kKnots = kConfidenceMarginKnots.size();
  std::array<int, kKnots> margin_count{}, margin_right{}, z_count{}, z_right{};
  std::array<int, kMaxLinks> far_count{}, far_right{};  // margins beyond the last knot, per link
  const auto bin_of = [&](float x) {
    std::size_t k = 0;
    while (k + 1 < kKnots && !(x < kConfidenceMarginKnots[k + 1])) ++k;
    return k;
  };
  for (std::size_t i = 0; i < online.size(); ++i) {
    for (int l = 0; l < link_count(body); ++l) {
      const Joints3& t = scene.truth[i];
      const Eigen::Vector3f d = t[index(kLinks[l].child)] - t[index(kLinks[l].parent)];
      if (d.z() == 0 || std::abs(d.z()) < kFlipMinDepthShare * d.norm()) continue;
      const Joints3& e = online[i].joints;
      const float dz = e[index(kLinks[l].child)].z() - e[index(kLinks[l].parent)].z();
      const bool ok = dz != 0 && (dz > 0) == (d.z() > 0);
      const double c = online[i].sign_confidence[l];
      all.add(c, ok);
      const float margin = online[i].sign_margin[l];
      if (margin < 0) {
        in_plane.add(c, ok);
        const std::size_t k = bin_of(online[i].sign_z[l]);
        ++z_count[k];
        z_right[k] += ok;
        continue;
      }
      decided.add(c, ok);
      const std::size_t k = bin_of(margin);
      ++margin_count[k];
      margin_right[k] += ok;
      if (!(margin < kConfidenceMarginKnots.back())) {
        ++far_count[static_cast<std::size_t>(l)];
        far_right[static_cast<std::size_t>(l)] += ok;
      }
    }
  }
  nlohmann::json j = all.json();
  j["decided"] = decided.json();
  j["in_plane"] = in_plane.json();
  nlohmann::json margins = nlohmann::json::array();
  for (std::size_t k = 0; k < kKnots; ++k)
    margins.push_back({{"from_nats", kConfidenceMarginKnots[k]},
                       {"count", margin_count[k]},
                       {"right", margin_right[k]}});
  j["margin_bins"] = margins;
  nlohmann::json zs = nlohmann::json::array();
  for (std::size_t k = 0; k < kKnots; ++k)
    zs.push_back(
        {{"from", kConfidenceMarginKnots[k]}, {"count", z_count[k]}, {"right", z_right[k]}});
  j["in_plane_z_bins"] = zs;
  nlohmann::json far = nlohmann::json::object();
  for (int l = 0; l < link_count(body); ++l)
    far[link_name(l)] = {{"link", l},
                         {"count", far_count[static_cast<std::size_t>(l)]},
                         {"right", far_right[static_cast<std::size_t>(l)]}};
  j["largest_margin_by_link"] = far;
  return j;
}

}  // namespace mocap::eval
