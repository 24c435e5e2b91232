// The box's joints source: the tracker (core tracking, paper §3) on each camera frame, then the
// fixed-lag smoother with the decoder's lag. The background is the empty hall: learned with
// learn_background() (the simulated platform renders one empty frame), or else from the first
// frame the source sees (the box at start-up, before the dancer steps in).
//
// The smoother gives frame k - lag at frame k, so the joints handed on for a frame are those of
// the frame `lag` frames before it (delay() frames; the first `lag` frames of a take are not
// found, zero confidence).
#pragma once

#include <memory>

#include "mocap/core/result.h"
#include "mocap/core/tracking/tracker.h"
#include "mocap/firmware/config.h"
#include "mocap/firmware/joints_source.h"

namespace mocap::firmware {

class TrackerJointsSource final : public JointsSource {
 public:
  // Errors: a frame size the tracker refuses.
  static Result<std::unique_ptr<TrackerJointsSource>> create(const BoxConfig& config,
                                                             const tracking::SkinModel& skin);

  Status learn_background(const platform::FrameView& empty_hall);
  void locate(const platform::FrameView& frame, TrackedFrame& out) override;
  const char* name() const override { return "tracker"; }
  int delay() const { return lag_; }
  // Frames the tracker refused (bad frames); the last error.
  long long errors() const { return errors_; }

 private:
  TrackerJointsSource(std::unique_ptr<tracking::Tracker> tracker, BodyKind body, int lag);

  std::unique_ptr<tracking::Tracker> tracker_;
  tracking::FixedLagSmoother smoother_;
  tracking::TrackedFrame raw_, smooth_;
  int lag_;
  bool background_ = false;
  long long errors_ = 0;
};

// The tracker's view of a camera frame (no copy).
tracking::ImageView image_view(const platform::FrameView& frame);

}  // namespace mocap::firmware
