// Reconstruction metrics against the truth of a scene: depth-sign (flip) accuracy per link and
// position and velocity errors in millimetres.
#pragma once

#include <array>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "mocap/core/body_model.h"

namespace mocap::eval {

// A link-frame counts for flip accuracy only if its true depth offset is at least this share of
// its true 3D length: nearer the image plane both signs give nearly the same pose.
inline constexpr double kFlipMinDepthShare = 0.1;

// One link-frame's depth sign, as flip accuracy sees it.
enum class SignOutcome { not_counted, right, wrong };
SignOutcome sign_outcome(const Joints3& truth, const Joints3& estimate, int link);

// One frame's signs as text, one character per link of the body (kLinks order): '.' not counted
// (near the image plane), '+' / '-' right with the true sign toward / away from the camera,
// 'X' / 'x' wrong where the true sign is toward / away. For reading where signs go wrong
// (`mocap eval --sign-timeline`).
std::string sign_timeline_entry(const Joints3& truth, const Joints3& estimate, BodyKind body);

struct LinkFlipStats {
  int count = 0;        // link-frames counted (true |dz| >= kFlipMinDepthShare * length)
  double accuracy = 0;  // share of them with the right depth sign; NaN if count == 0
};

struct MetricsSummary {
  int frames = 0;
  double flip_accuracy = 0;  // over all counted link-frames; NaN if none
  int flip_link_frames = 0;  // link-frames counted
  // Counted link-frames whose estimate has no depth offset at all (a 2D projection at least as
  // long as the link: the clamp of paper §4.1), which count as wrong in flip_accuracy, and the
  // accuracy over the others: how well the signs that were decided were decided.
  double flip_undecided_share = 0;
  double flip_accuracy_decided = 0;
  std::array<LinkFlipStats, kMaxLinks> per_link{};  // links past link_count(body) stay empty
  // Mean per-joint position error after subtracting each pose's neck, over the body's joints
  // other than the neck, mm. NaN with no frames.
  double mpjpe_mm = 0;
  // Mean per-joint position error after a per-frame similarity alignment (rotation, translation,
  // uniform scale; Umeyama) of the estimate onto the truth, over all the body's joints, mm.
  double pa_mpjpe_mm = 0;
  // Mean per-joint velocity error: for each pair of consecutive frames, the norm of the
  // difference between the true and estimated neck-relative joint displacements, over the
  // body's joints other than the neck. Millimetres per frame (multiply by the scene's fps for
  // mm/s). NaN with fewer than two consecutive frames.
  double mpjve_mm = 0;
};

// Accumulates metrics frame by frame. Poses are in the camera frame, image pixels (x right, y up,
// z toward the camera); only their differences matter, so the truth may be placed anywhere and
// the estimate may have its neck at (u, -v, 0). Only the body's joints are read; they must be
// finite. Fixed memory: add() allocates nothing beyond Eigen's fixed-capacity scratch.
// Not thread-safe.
class MetricsAccumulator {
 public:
  // `mm_per_px`: millimetres per image pixel (Scene::mm_per_px).
  MetricsAccumulator(BodyKind body, double mm_per_px);

  // Adds one frame. Velocity is measured against the previous frame added, unless
  // break_sequence() was called in between.
  void add(const Joints3& truth, const Joints3& estimate);
  // The next frame does not follow the last one (a new clip): no velocity across the gap.
  void break_sequence() { previous_.reset(); }

  [[nodiscard]] MetricsSummary summary() const;

 private:
  struct Pair {
    Joints3 truth;
    Joints3 estimate;
  };

  BodyKind body_;
  double mm_per_px_;
  int frames_ = 0;
  std::array<int, kMaxLinks> flip_count_{};
  std::array<int, kMaxLinks> flip_right_{};
  int flip_undecided_ = 0;
  double position_error_sum_ = 0;  // px, over joint-frames
  long position_terms_ = 0;
  double aligned_error_sum_ = 0;  // px, over joint-frames
  long aligned_terms_ = 0;
  double velocity_error_sum_ = 0;  // px per frame, over joint-frame-pairs
  long velocity_terms_ = 0;
  std::optional<Pair> previous_;
};

// The summary as JSON: {"body", "frames", "flip_accuracy", "flip_link_frames", "mpjpe_mm",
// "pa_mpjpe_mm", "mpjve_mm", "mpjve_unit": "mm/frame", "links": {"neck-head": {"count",
// "accuracy"}, ...}} with the body's links keyed by link_name(). NaN (no data) becomes null.
nlohmann::json to_json(const MetricsSummary& summary, BodyKind body);

}  // namespace mocap::eval
