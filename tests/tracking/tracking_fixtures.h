// Drawn test frames for the tracker: a standing dancer whose joints are known, on the textured
// background, and a tracker set up with the shipped skin model.
#pragma once

#include <memory>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "mocap/core/tracking/tracker.h"
#include "mocap/eval/drawn_dancer.h"
#include "mocap/eval/skin_eval.h"

namespace mocap::test {

// Joints given in image px (u, v) with a depth z (toward the camera).
inline void put(Joints3& p, Joint j, float u, float v, float z = 0) {
  p[index(j)] = Eigen::Vector3f(u, -v, z);
}

inline Eigen::Vector2f image_of(const Joints3& p, Joint j) {
  const auto& v = p[index(j)];
  return {v.x(), -v.y()};
}

// Arms down and out, hands clear of face, belt and each other; the subject's left at larger u.
inline Joints3 standing_pose() {
  Joints3 p;
  for (auto& j : p) j.setZero();
  put(p, Joint::head, 320, 100);
  put(p, Joint::neck, 320, 145);
  put(p, Joint::left_shoulder, 360, 155);
  put(p, Joint::right_shoulder, 280, 155);
  put(p, Joint::left_elbow, 395, 215, 5);
  put(p, Joint::right_elbow, 245, 215, 5);
  put(p, Joint::left_wrist, 420, 270, 10);
  put(p, Joint::right_wrist, 220, 270, 10);
  put(p, Joint::waist, 320, 285);
  put(p, Joint::left_hip, 342, 300);
  put(p, Joint::right_hip, 298, 300);
  put(p, Joint::left_knee, 345, 380);
  put(p, Joint::right_knee, 295, 380);
  put(p, Joint::left_ankle, 345, 445);
  put(p, Joint::right_ankle, 295, 445);
  return p;
}

inline tracking::SkinModel shipped_skin_model() {
  auto m = eval::load_skin_model(eval::default_skin_model_path());
  EXPECT_TRUE(m.ok()) << (m.ok() ? "" : m.error());
  return std::move(m).value();
}

struct DrawnScene {
  cv::Mat background = cv::Mat(480, 640, CV_8UC3), frame = cv::Mat(480, 640, CV_8UC3);
  eval::DancerLook look;
  DrawnScene() { eval::draw_background(background, 3); }
  const cv::Mat& draw(const Joints3& pose, int i = 0) {
    eval::draw_frame(frame, background, pose, look, i);
    return frame;
  }
};

inline tracking::ImageView bgr_view(const cv::Mat& m) {
  return tracking::packed_view(tracking::PixelFormat::bgr, m.data, m.cols, m.rows,
                               static_cast<int>(m.step));
}

// The joint offsets that fit the drawn dancer's proportions (its head joint is the face's
// centre, its belt spans the hips), as calibrate() finds them on standing_pose().
inline tracking::JointModel drawn_joint_model() {
  tracking::JointModel m;
  m.head = {0.0f, 0.0f};
  m.neck = {0.0f, -0.72f};
  m.shoulder_width = 1.0f;
  m.shoulder_drop = 0.04f;
  m.waist = {0.0f, 0.0f};
  m.hip_width = 0.6f;
  m.hip_drop = 0.12f;
  m.elbow_along = 1.0f;
  m.wrist_along = 0.15f;
  m.ankle = {0.0f, -0.06f};
  return m;
}

inline std::unique_ptr<tracking::Tracker> make_tracker(BodyKind body, const cv::Mat& background,
                                                       const tracking::SkinModel& skin) {
  tracking::TrackerConfig c;
  c.body = body;
  c.joints = drawn_joint_model();
  c.reference_luma = 0;  // the drawn hall is not the simulated one
  auto t = tracking::Tracker::create(c, skin);
  EXPECT_TRUE(t.ok());
  auto tracker = std::move(t).value();
  EXPECT_TRUE(tracker->learn_background(bgr_view(background)).ok());
  return tracker;
}

}  // namespace mocap::test
