// Scene synthesis (the evaluation protocol, also what the simulated camera films): turns motion
// capture (model joints in clip units, Y up) into what the box would see, an orthographic camera's
// image joints with noise, plus the true 3D joints in the same camera frame.
#pragma once

#include <cstdint>
#include <vector>

#include "mocap/core/body_model.h"
#include "mocap/core/result.h"

namespace mocap {

// The evaluation protocol's fixed numbers.
inline constexpr double kSubjectHeightM = 1.70;    // the person we pretend to film
inline constexpr double kHeadToAnkleM = 1.62;      // head to lower ankle of that person, standing
inline constexpr double kSubjectHeightPx = 400.0;  // kSubjectHeightM in image pixels
inline constexpr double kMmPerPx = kSubjectHeightM * 1000.0 / kSubjectHeightPx;  // 4.25
inline constexpr int kImageWidth = 640;
inline constexpr int kImageHeight = 480;

struct SceneOptions {
  BodyKind body = BodyKind::upper;
  // The camera orbits the subject about the vertical by this angle from straight in front of the
  // subject's first-frame facing direction. Positive moves the camera round towards the
  // subject's left (counter-clockwise seen from above), so at +90 the subject's left shoulder is
  // the nearer one and the shoulder line lies along the view axis.
  double yaw_deg = 0;
  double fps = 30;         // output frame rate, frames per second; > 0
  double noise_px = 1;     // std. dev. of the 2D noise per image coordinate, pixels; >= 0
  std::uint64_t seed = 1;  // seeds the noise generator (std::mt19937_64); one per scene
  // 0: the protocol's orthographic camera. Otherwise a pinhole camera, its axis through the
  // image centre, this far (px) from the nearest the body's bounding-box centre comes over the
  // clip (a walk toward the camera ends this far from it).
  double perspective_distance_px = 0;
};

struct Scene {
  // True joints per output frame in the camera frame, image pixels: x right, y up, z toward the
  // camera, so a joint is seen at (u, v) = (x, -y). Noise-free.
  std::vector<Joints3> truth;
  // Image joints per output frame, pixels, u right, v down: the projection of truth plus noise.
  std::vector<Joints2> observed;
  double fps = 0;               // output frame rate; frame i is at time i / fps
  double mm_per_px = kMmPerPx;  // millimetres per pixel (1700 / 400)
  // With a pinhole camera: its distance from the z = 0 plane, px; a joint at depth z is seen
  // D / (D - z) times as far from the image centre. 0: orthographic.
  double camera_distance_px = 0;
  int source_frames = 0;  // frames in the clip
  double source_fps = 0;  // 1 / the clip's frame time
};

// Builds the scene of a clip, following the evaluation protocol:
//  - Scale: the largest vertical distance over the clip's frames from `head` down to the lower of
//    the two ankles becomes 1.62 m (a 1.70 m person standing straight), and 1.70 m is 400 px.
//    The ankles are used for this even for the upper body, so they must be present.
//  - Camera: orthographic, looking horizontally at the front of the subject in the first frame,
//    then orbited by `yaw_deg`. Facing is the horizontal direction perpendicular to the
//    left-minus-right lines of the hips and the shoulders (the mean of the two unit directions,
//    using the hips only if present), on the side that puts the subject's left on the image's
//    right (larger u) when seen from the front.
//  - Placement: the mean over the clip's frames of the centre of the body's joints' bounding box
//    is at the image centre (320, 240) and at depth z = 0. (The bounding box rather than the
//    neck, so that a full body, 1.62 m = 381 px tall, fits in the 480 px image.)
//  - Resampling: output frame i is at time i / fps, up to the clip's last frame time; joints are
//    linearly interpolated between the two nearest clip frames (a time that falls on a clip frame
//    gives that frame's joints exactly).
//  - Perspective (only if `perspective_distance_px` > 0): each joint's image point is moved away
//    from the image centre by D / (D - z), D = `camera_distance_px`; `truth` stays the
//    camera-frame pose. A joint within 10% of D is an error.
//  - Noise: independent Gaussian noise of std. dev. `noise_px` on every image coordinate, drawn
//    frame by frame, joint by joint, u then v.
// Only the body's joints (joint_count(body)) are filled in; the others are zero.
// `model_positions_clip_units`: per clip frame, the 15 model joints in the clip's units, Y up,
// right-handed; unmapped joints NaN. `frame_time`: seconds between clip frames.
// Errors: empty clip, non-positive frame time, bad options, NaN in a needed joint (the body's
// joints and both ankles in every frame), zero height, no left-right line to face from.
// Allocates the scene.
Result<Scene> make_scene(const std::vector<Joints3>& model_positions_clip_units, double frame_time,
                         const SceneOptions& options);

}  // namespace mocap
