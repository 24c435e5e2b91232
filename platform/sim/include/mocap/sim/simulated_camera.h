// A camera that films a simulated dancer: frame clock, sensor noise, blur, lighting drift,
// dropped and repeated frames, BGR or YUV420 output, and the ground truth of every frame.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "mocap/core/body_model.h"
#include "mocap/core/result.h"
#include "mocap/sim/appearance.h"
#include "mocap/sim/dancer_renderer.h"
#include "mocap/sim/pose_source.h"

namespace mocap::sim {

enum class PixelFormat : std::uint8_t {
  bgr,     // cv::Mat CV_8UC3, height x width
  yuv420,  // I420 as libcamera gives: CV_8UC1, (height * 3 / 2) x width: Y, then U, then V planes
};

struct SensorOptions {
  float noise_sigma = 2.0f;       // Gaussian noise per channel, 8-bit levels; [0, 50]
  bool blur = true;               // 3x3 binomial lens blur
  float drift = 0.03f;            // global lighting drift: peak share of the gain; [0, 0.5]
  double drift_period_s = 6.0;    // slowest drift period; > 0
  double drop_probability = 0;    // each sensor frame independently; [0, 0.5]
  double repeat_probability = 0;  // each delivered frame shows the previous exposure; [0, 0.5]
  std::vector<std::int64_t> drop_frames;    // sensor frame numbers never delivered
  std::vector<std::int64_t> repeat_frames;  // sensor frame numbers showing the previous exposure
};

struct CameraOptions {
  int width = 640;   // [16, 8192]; even (YUV420)
  int height = 480;  // [16, 8192]; even
  double fps = 30;   // (0, 1000]
  PixelFormat format = PixelFormat::bgr;
  Appearance look;
  SensorOptions sensor;
  // Poses come in a pose_width x pose_height frame (make_scene's 640x480) and are scaled by
  // height / pose_height and centred horizontally into the image.
  double pose_width = 640, pose_height = 480;
  double body_height_px = 400;  // the dancer's height in the pose frame (make_scene's 400 px)
  // 0: orthographic. Otherwise a pinhole camera this far (pose-frame px) from z = 0, looking
  // along -z through the pose frame's centre (a level camera at that height): a joint dz nearer
  // is seen D / (D - dz) times as far from the centre, and the parts at it as much larger. The
  // truth's joints2 are what it sees; its joints3 stay the orthographic pose (the decoder's frame
  // at z = 0). Joints nearer than D / 10 are drawn as if at D / 10.
  double pinhole_distance_px = 0;
  // false: the dancer is not drawn (frames show the empty hall; the truth's joints are still
  // hers, its labels and visibility empty), for a user that reads only the truth's joints:
  // drawing is the largest part of a frame's cost (perf: a third of a box scenario's time).
  bool draw_dancer = true;
  std::uint64_t seed = 1;  // noise, drift, drops and repeats; the same seed gives the same frames
};

// Checks every option; the error names the field and its allowed range.
Status validate(const CameraOptions& o);

struct FrameTruth {
  std::int64_t sequence = -1;  // sensor frame number (gaps = dropped frames), like libcamera's
  double timestamp_s = 0;      // sequence / fps
  bool repeated = false;       // the image is the previous exposure again (truth is that one's)
  double pose_time_s = 0;      // time of the pose shown
  // Joints the pose lacks (legs of an upper-body pose) are zero. allocate_truth() zeroes them.
  Joints2 joints2;  // true image joints, px (u right, v down)
  Joints3 joints3;  // true 3D joints, image px (x right, y up, z toward the camera), orthographic
  std::array<bool, kJointCount> visible{};  // see DancerRenderer::visible()
  bool legs = false;                        // the pose had legs (joints 9..14 meaningful)
  cv::Mat labels;                           // CV_8UC1 PartLabel image (allocate_truth() sizes it)
};

class SimulatedCamera {
 public:
  // Allocates everything the frame loop needs. `poses` is borrowed and must outlive the camera.
  static Result<SimulatedCamera> create(const CameraOptions& options, const PoseSource& poses);

  // Buffers of the right size and type for capture() (allocate once, reuse every frame).
  [[nodiscard]] cv::Mat allocate_frame() const;
  [[nodiscard]] FrameTruth allocate_truth() const;

  // Delivers the next frame into `frame` (preallocated by allocate_frame(); never reallocated)
  // and its truth into `truth` (labels preallocated by allocate_truth()). Dropped sensor frames
  // are skipped (the sequence jumps). Allocates nothing. Errors: wrong buffer size or type.
  Status capture(cv::Mat& frame, FrameTruth& truth);

  // True once the next sensor frame's time is past the pose source's duration.
  [[nodiscard]] bool finished() const;
  [[nodiscard]] std::int64_t next_sequence() const { return next_; }
  // The next capture delivers sensor frame `sequence` or a later one (a camera that was away and
  // came back). Never goes back.
  void skip_to(std::int64_t sequence) { next_ = std::max(next_, sequence); }
  [[nodiscard]] const CameraOptions& options() const { return options_; }
  [[nodiscard]] const DancerRenderer& renderer() const { return renderer_; }

  // The gain of the global lighting at time t (light level times the drift); for tests.
  [[nodiscard]] float gain_at(double t_s) const;

 private:
  SimulatedCamera(const CameraOptions& options, const PoseSource& poses);
  [[nodiscard]] bool dropped(std::int64_t sequence) const;
  [[nodiscard]] bool repeats(std::int64_t sequence) const;
  void expose(std::int64_t sequence);  // renders and applies the sensor into bgr_/last truth
  // The pose in image px as an orthographic camera sees it, and as this one does (with each
  // joint's magnification).
  void to_image(const Joints3& pose, Joints3& ortho, Joints3& seen, Magnification& m) const;

  CameraOptions options_;
  const PoseSource* poses_;
  DancerRenderer renderer_;
  std::vector<std::int16_t> noise_table_;  // pre-drawn N(0, sigma) noise, fixed-point x16
  cv::Mat bgr_;                            // the last exposure, after the sensor
  cv::Mat yuv_;                            // its I420 conversion (yuv420 only)
  FrameTruth last_;                        // truth of the last exposure (labels owned)
  bool have_exposure_ = false;
  std::int64_t next_ = 0;
  std::array<double, 2> drift_phase_{};
};

}  // namespace mocap::sim
