// The start of a take between the 2D joints and the decoder: the calibration window (the take's
// first frames wait until calibrate() has decided on them) and, once calibrated, the body's scale
// followed from the feet or the face (BodyScale), which delays every frame by its half window.
// The box's TakePipeline and `mocap track-eval` both feed their decoders through it.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "mocap/core/body_model.h"
#include "mocap/core/body_scale.h"
#include "mocap/core/calibration.h"
#include "mocap/core/image_evidence.h"

namespace mocap {

struct CalibrationWindowConfig {
  BodyKind body = BodyKind::full;
  int frames = 30;  // the window; 0: no calibration, frames go straight to the sink
  double dancer_height_m = 1.70;
  // With a window: follow the body's scale once calibrated, from the floor (full body: a level
  // camera) or the face (upper body), half a window of scale_half_window frames.
  bool follow_scale = false;
  int scale_half_window = BodyScaleConfig{}.half_window;
  Eigen::Vector2f principal_point{320.0f, 240.0f};  // px; its row is the horizon
  // Whether the window's frames reach the sink with their image evidence (else with none).
  bool keep_window_evidence = false;
};

// Where the frames go once they may: the decoder, in frame order.
class CalibratedFrameSink {
 public:
  // Once per take, before the window's frames: what the calibration found (it may have failed).
  virtual void calibrated(const Calibration& calibration) = 0;
  // The next frame: its 2D joints with the body's scale taken off (`body_scale`, 1 when it is not
  // followed) and its evidence (may be null).
  virtual void take(const Joints2& joints, const ImageEvidence* evidence, float body_scale) = 0;

 protected:
  ~CalibratedFrameSink() = default;
};

class CalibrationWindow {
 public:
  // Allocates the window and the scale's delay; push() and finish() allocate nothing.
  explicit CalibrationWindow(const CalibrationWindowConfig& config);

  // Starts a take: the window is empty (with frames 0 there is none).
  void begin();
  // Starts a take without a window (the link lengths are known otherwise): frames go straight on.
  void begin_without_window();
  // The take's next frame (face_size NaN: not seen; evidence may be null).
  void push(const Joints2& joints, float face_size, const ImageEvidence* evidence,
            CalibratedFrameSink& sink);
  // After the last frame: decides on a window not yet full, then the frames the scale delays.
  void finish(CalibratedFrameSink& sink);

  int window_frames() const { return capacity_; }
  bool decided() const { return decided_; }
  const Calibration& calibration() const { return calibration_; }
  // Frames the scale delays (configured to follow: its half window, else 0).
  int scale_delay() const { return scale_ ? scale_->lag() : 0; }
  bool follows_scale() const { return scale_active_; }
  // What the scale is measured against while followed (BodyScaleConfig::reference); 0 if not
  // configured to follow.
  float scale_reference() const { return scale_ ? scale_->config().reference : 0.0f; }
  ScaleSource scale_source() const;

 private:
  struct Delayed {
    Joints2 joints{};
    ImageEvidence evidence{};
  };
  void decide(CalibratedFrameSink& sink);
  // On to the sink, through the scale's delay when it is followed.
  void feed(const Joints2& joints, float face_size, const ImageEvidence* evidence,
            CalibratedFrameSink& sink);
  void release(float scale, CalibratedFrameSink& sink);
  // The window's face sizes from its first held frame: their median (NaN: none).
  float face_reference();

  CalibrationWindowConfig config_;
  int capacity_;
  std::vector<Joints2> window_;                 // the window's 2D joints
  std::vector<float> window_faces_;             // and face sizes
  std::vector<ImageEvidence> window_evidence_;  // and evidence, with keep_window_evidence
  int window_size_ = 0;
  bool decided_ = false;
  Calibration calibration_;
  std::unique_ptr<BodyScale> scale_;  // with a window and follow_scale only
  std::vector<Delayed> delayed_;      // frames waiting for their scale, by frame % size
  std::vector<float> scratch_;        // the window's face sizes, for their median
  int released_ = 0;
  bool scale_active_ = false;
};

}  // namespace mocap
