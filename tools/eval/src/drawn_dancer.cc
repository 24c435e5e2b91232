// A plain 2D drawing of a dancer (see drawn_dancer.h).
#include "mocap/eval/drawn_dancer.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace mocap::eval {
namespace {

cv::Point2f at(const Joints3& p, Joint j) {
  const auto& v = p[index(j)];
  return {v.x(), -v.y()};
}
float depth(const Joints3& p, Joint j) { return p[index(j)].z(); }

constexpr int kShift = 4;  // sub-pixel bits for cv drawing
cv::Point fx(cv::Point2f p) {
  return {static_cast<int>(std::lround(p.x * (1 << kShift))),
          static_cast<int>(std::lround(p.y * (1 << kShift)))};
}

void capsule(cv::Mat& img, cv::Point2f a, cv::Point2f b, float width, const cv::Scalar& c) {
  cv::line(img, fx(a), fx(b), c, std::max(1, static_cast<int>(std::lround(width))), cv::LINE_8,
           kShift);
  cv::circle(img, fx(a), static_cast<int>(width * 0.5f * (1 << kShift)), c, cv::FILLED, cv::LINE_8,
             kShift);
  cv::circle(img, fx(b), static_cast<int>(width * 0.5f * (1 << kShift)), c, cv::FILLED, cv::LINE_8,
             kShift);
}

struct Piece {
  float z;
  int kind;
};

}  // namespace

void draw_background(cv::Mat& bgr, std::uint64_t seed) {
  cv::RNG rng(seed);
  const int w = bgr.cols, h = bgr.rows, floor_y = h * 3 / 4;
  for (int y = 0; y < h; ++y) {
    const double t = static_cast<double>(y) / h;
    const cv::Scalar wall(150 + 30 * t, 160 + 20 * t, 165 + 10 * t);
    cv::line(bgr, {0, y}, {w - 1, y}, y < floor_y ? wall : cv::Scalar(60, 90, 120));
  }
  for (int i = 0; i < 6; ++i) {  // panels and a window on the wall
    const int x = rng.uniform(0, w - 60), y = rng.uniform(0, floor_y - 80);
    cv::rectangle(bgr, cv::Rect(x, y, rng.uniform(40, 120), rng.uniform(40, 100)),
                  cv::Scalar(rng.uniform(90, 200), rng.uniform(90, 200), rng.uniform(90, 200)),
                  cv::FILLED);
  }
  for (int y = floor_y; y < h; y += 9)  // floorboards
    cv::line(bgr, {0, y}, {w - 1, y + rng.uniform(-3, 4)}, cv::Scalar(45, 70, 100), 1);
  cv::GaussianBlur(bgr, bgr, {3, 3}, 0);
}

void draw_dancer(cv::Mat& img, const Joints3& p, const DancerLook& look) {
  const float s = look.scale;
  using J = Joint;
  // Torso and belt from shoulders and hips.
  const cv::Point2f ls = at(p, J::left_shoulder), rs = at(p, J::right_shoulder),
                    lh = at(p, J::left_hip), rh = at(p, J::right_hip), waist = at(p, J::waist),
                    neck = at(p, J::neck), head = at(p, J::head);
  enum { kTorso, kHead, kLUpper, kRUpper, kLFore, kRFore, kLLeg, kRLeg };
  // The torso (with its belt) wins ties with the legs: the belt is worn over the dress.
  std::array<Piece, 8> pieces{
      {{0.5f * (depth(p, J::neck) + depth(p, J::waist)) + 0.5f, kTorso},
       {depth(p, J::head) + 1.0f, kHead},
       {0.5f * (depth(p, J::left_shoulder) + depth(p, J::left_elbow)), kLUpper},
       {0.5f * (depth(p, J::right_shoulder) + depth(p, J::right_elbow)), kRUpper},
       {0.5f * (depth(p, J::left_elbow) + depth(p, J::left_wrist)), kLFore},
       {0.5f * (depth(p, J::right_elbow) + depth(p, J::right_wrist)), kRFore},
       {0.5f * (depth(p, J::left_hip) + depth(p, J::left_ankle)), kLLeg},
       {0.5f * (depth(p, J::right_hip) + depth(p, J::right_ankle)), kRLeg}}};
  std::stable_sort(pieces.begin(), pieces.end(),
                   [](const Piece& a, const Piece& b) { return a.z < b.z; });
  const auto arm_fore = [&](J e, J w) {
    const cv::Point2f a = at(p, e), b = at(p, w);
    cv::Point2f d = b - a;
    const float n = std::max(1.0f, std::hypot(d.x, d.y));
    d *= 1.0f / n;
    capsule(img, a, b, 14 * s, look.skin);
    capsule(img, b, b + d * (34 * s), 18 * s, look.skin);  // the hand
  };
  const auto leg = [&](J hip, J knee, J ankle) {
    capsule(img, at(p, hip), at(p, knee), 34 * s, look.costume);
    capsule(img, at(p, knee), at(p, ankle), 26 * s, look.costume);
    const cv::Point2f a = at(p, ankle);
    cv::ellipse(
        img, fx(a + cv::Point2f(0, 10 * s)),
        cv::Size(static_cast<int>(16 * s * (1 << kShift)), static_cast<int>(9 * s * (1 << kShift))),
        0, 0, 360, look.skin, cv::FILLED, cv::LINE_8, kShift);
  };
  for (const Piece& piece : pieces) {
    switch (piece.kind) {
      case kTorso: {
        const cv::Point2f out_l = ls + (ls - rs) * 0.12f, out_r = rs + (rs - ls) * 0.12f;
        const std::array<cv::Point, 4> poly{fx(out_l), fx(out_r), fx(rh + (rh - lh) * 0.3f),
                                            fx(lh + (lh - rh) * 0.3f)};
        cv::fillConvexPoly(img, poly.data(), 4, look.costume, cv::LINE_8, kShift);
        capsule(img, neck, 0.5f * (ls + rs), 20 * s, look.costume);
        // The belt: a band across the waist, a little above the hips.
        const cv::Point2f across = (lh - rh) * 0.75f, c = waist + (0.5f * (lh + rh) - waist) * 0.3f;
        capsule(img, c - across, c + across, 16 * s, look.gold);
        break;
      }
      case kHead: {
        const cv::Point2f up = head - neck;
        const float n = std::max(1.0f, std::hypot(up.x, up.y));
        const float angle = std::atan2(up.y, up.x) * 180.0f / 3.14159265f;
        capsule(img, neck, head, 14 * s, look.skin);  // the neck
        cv::ellipse(img, fx(head + up * (8 * s / n)),
                    cv::Size(static_cast<int>(27 * s * (1 << kShift)),
                             static_cast<int>(21 * s * (1 << kShift))),
                    angle, 0, 360, look.skin, cv::FILLED, cv::LINE_8, kShift);
        break;
      }
      case kLUpper: capsule(img, ls, at(p, J::left_elbow), 22 * s, look.costume); break;
      case kRUpper: capsule(img, rs, at(p, J::right_elbow), 22 * s, look.costume); break;
      case kLFore: arm_fore(J::left_elbow, J::left_wrist); break;
      case kRFore: arm_fore(J::right_elbow, J::right_wrist); break;
      case kLLeg: leg(J::left_hip, J::left_knee, J::left_ankle); break;
      case kRLeg: leg(J::right_hip, J::right_knee, J::right_ankle); break;
    }
  }
}

void draw_frame(cv::Mat& bgr, const cv::Mat& background, const Joints3& pose,
                const DancerLook& look, int frame) {
  background.copyTo(bgr);
  draw_dancer(bgr, pose, look);
  if (look.noise > 0) {
    cv::Mat noise(bgr.size(), CV_16SC3);
    cv::RNG rng(look.seed * 7919 + static_cast<std::uint64_t>(frame));
    rng.fill(noise, cv::RNG::NORMAL, 0, look.noise);
    cv::Mat tmp;
    bgr.convertTo(tmp, CV_16SC3);
    tmp += noise;
    tmp.convertTo(bgr, CV_8UC3);
  }
}

}  // namespace mocap::eval
