// Online link lengths: robust maximum of each link's projection, paired and bounded (paper §4.1).
#include "mocap/core/link_lengths.h"

#include <algorithm>
#include <cmath>

#include "mocap/core/anthropometry.h"

namespace mocap {
namespace {

// Left/right links that must share one length (paper §4.1: "for left and right forearms, we use
// maximum length of the two").
constexpr std::array<std::array<int, 2>, 6> kPairs{{{link::left_clavicle, link::right_clavicle},
                                                    {link::left_upper_arm, link::right_upper_arm},
                                                    {link::left_forearm, link::right_forearm},
                                                    {link::left_pelvis, link::right_pelvis},
                                                    {link::left_thigh, link::right_thigh},
                                                    {link::left_shank, link::right_shank}}};

// Lower bounds on each link's share of its anthropometric length. Where skeletons (and later the
// tracker) put the head, shoulder and hip points varies a lot: a head point can sit anywhere from
// the top of the head down to just above the neck (Bandai-Namco's head end is 8 cm up), and hip
// joint centres lie well inside Winter's external hip breadth. Limbs are bounded by
// kMinLengthRatio.
constexpr std::array<float, kMaxLinks> kMinShare{0.2f,
                                                 0.5f,
                                                 kMinLengthRatio,
                                                 kMinLengthRatio,
                                                 0.5f,
                                                 kMinLengthRatio,
                                                 kMinLengthRatio,
                                                 kMinLengthRatio,
                                                 0.3f,
                                                 0.3f,
                                                 kMinLengthRatio,
                                                 kMinLengthRatio,
                                                 kMinLengthRatio,
                                                 kMinLengthRatio};

}  // namespace

LinkLengthEstimator::LinkLengthEstimator(BodyKind body, float noise_px)
    : body_(body), length_noise_px_(2.0f * std::sqrt(2.0f) * std::max(noise_px, 0.0f)) {}

void LinkLengthEstimator::observe(const Joints2& px) {
  if (known_) return;
  const int links = link_count(body_);
  for (int l = 0; l < links; ++l) {
    const float length = (px[index(kLinks[l].child)] - px[index(kLinks[l].parent)]).norm();
    auto& top = top_[l];
    // Insert into the descending top-K list (K is tiny: a linear insertion beats anything else).
    if (!(length > top[kTopK - 1])) continue;  // also rejects NaN
    int i = kTopK - 1;
    while (i > 0 && top[i - 1] < length) {
      top[i] = top[i - 1];
      --i;
    }
    top[i] = length;
  }
  ++frames_;
  update();
}

void LinkLengthEstimator::update() {
  const int links = link_count(body_);
  // The K-th largest projection: K-1 outliers (a mistracked joint) cannot inflate it. Until K
  // frames are seen, the smallest of those seen.
  const int k = std::min(frames_, kTopK) - 1;
  LinkLengths raw{};
  for (int l = 0; l < links; ++l)
    raw.px[l] = k >= 0 ? std::max(top_[l][k] - length_noise_px_, 0.0f) : 0.0f;
  for (const auto& pair : kPairs) {
    if (pair[1] >= links) continue;
    const float both = std::max(raw.px[pair[0]], raw.px[pair[1]]);
    raw.px[pair[0]] = raw.px[pair[1]] = both;
  }
  // Anthropometric sanity bound: a link far off its usual share of the body's height (from all
  // links together) is a tracking artefact, not anatomy.
  const float height = height_from_lengths(raw, body_);
  const auto ratios = nominal_ratios();
  for (int l = 0; l < links; ++l) {
    float length = raw.px[l];
    if (height > 0) {
      length = std::clamp(length, kMinShare[l] * ratios[l] * height,
                          kMaxLengthRatio * ratios[l] * height);
    }
    lengths_.px[l] = length;
  }
}

LinkLengths lengths_of(const Joints3& pose, BodyKind body) {
  LinkLengths lengths{};
  for (int l = 0; l < link_count(body); ++l)
    lengths.px[l] = (pose[index(kLinks[l].child)] - pose[index(kLinks[l].parent)]).norm();
  return lengths;
}

void average_left_right(LinkLengths& lengths, BodyKind body) {
  const int links = link_count(body);
  for (const auto& pair : kPairs) {
    if (pair[1] >= links) continue;
    const float mean = 0.5f * (lengths.px[pair[0]] + lengths.px[pair[1]]);
    lengths.px[pair[0]] = lengths.px[pair[1]] = mean;
  }
}

void LinkLengthEstimator::set_known(const Joints3& pose) { set_known(lengths_of(pose, body_)); }

void LinkLengthEstimator::set_known(const LinkLengths& lengths) {
  known_ = true;
  lengths_ = lengths;
}

}  // namespace mocap
