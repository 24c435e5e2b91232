// Draws the dancer as shaded solids over the rehearsal hall, with a z-buffer and a part label
// per pixel. Noise-free; SimulatedCamera adds the sensor on top.
#pragma once

#include <array>
#include <cstdint>

#include <opencv2/core.hpp>

#include "mocap/core/body_model.h"
#include "mocap/sim/appearance.h"
#include "mocap/sim/part_label.h"

namespace mocap::sim {

// The solids the body is made of (one id per solid; at most one solid per body part).
enum class BodyPart : std::uint8_t {
  head,
  neck,
  chest,
  abdomen,
  belt,
  clavicle_left,
  clavicle_right,
  upper_arm_left,
  upper_arm_right,
  forearm_left,
  forearm_right,
  hand_left,
  hand_right,
  thigh_left,
  thigh_right,
  shank_left,
  shank_right,
  foot_left,
  foot_right,
};
inline constexpr int kBodyPartCount = 19;
inline constexpr std::uint8_t kNoPart = 255;  // part_ids() value of background pixels
PartLabel label_of(BodyPart p);

// Per joint, how much larger a pinhole camera shows what is at the joint's depth than an
// orthographic one (D / (D - z)); all 1 for an orthographic camera.
using Magnification = std::array<float, kJointCount>;
inline Magnification no_magnification() {
  Magnification m;
  m.fill(1.0f);
  return m;
}

class DancerRenderer {
 public:
  // Allocates every buffer (width x height) and paints the background. `blur`: 3x3 binomial
  // lens blur over the whole picture. Preconditions: sizes in [16, 8192], `look` valid.
  DancerRenderer(int width, int height, const Appearance& look, bool blur);

  // Renders `pose` (image pixels: x right, y up, z toward the camera; pixel (col, row) samples
  // the point x = col, y = -row). Solid sizes are shares of `body_height_px` (anthropometry);
  // lengths come from the pose; each part is as much larger as `magnification` says at its
  // joints (the pose's positions are already the camera's). Legs are drawn when the pose has
  // them (pose_source.h has_legs). Allocates nothing.
  void render(const Joints3& pose, float body_height_px,
              const Magnification& magnification = no_magnification());

  // Results of the last render(), valid until the next one.
  [[nodiscard]] const cv::Mat& image() const { return out_; }       // CV_8UC3, BGR
  [[nodiscard]] const cv::Mat& labels() const { return labels_; }   // CV_8UC1, PartLabel
  [[nodiscard]] const cv::Mat& part_ids() const { return parts_; }  // CV_8UC1, BodyPart/kNoPart
  [[nodiscard]] const cv::Mat& depth() const { return depth_; }     // CV_32FC1, z; -inf = none
  // Per joint: inside the image and the front surface at its pixel belongs to one of the solids
  // the joint joins (so a wrist behind the torso is not visible). Only the joints the pose has.
  [[nodiscard]] const std::array<bool, kJointCount>& visible() const { return visible_; }
  [[nodiscard]] const cv::Mat& background() const { return background_; }  // blurred hall

  [[nodiscard]] int width() const { return out_.cols; }
  [[nodiscard]] int height() const { return out_.rows; }

 private:
  void draw_solids(const Joints3& pose, float body_height_px, bool legs);
  void update_visibility(const Joints3& pose, bool legs);

  Appearance look_;
  bool blur_;
  cv::Mat raw_background_, background_;  // unblurred and blurred hall, CV_8UC3
  cv::Mat composite_, out_;              // CV_8UC3
  cv::Mat labels_, parts_, depth_;
  cv::Rect drawn_;  // region the last render changed in composite_/labels_/parts_/depth_
  std::array<bool, kJointCount> visible_{};
};

}  // namespace mocap::sim
