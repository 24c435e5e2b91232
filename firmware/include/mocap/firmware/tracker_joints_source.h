// The box's joints source: the tracker (core tracking, paper §3) on each camera frame, then the
// fixed-lag smoother with the decoder's lag. The background is the empty hall: learned with
// learn_background() (the simulated platform renders one empty frame), or else from the first
// frame the source sees (the box at start-up, before the dancer steps in).
//
// The smoother gives frame k - lag at frame k: locate() hands on the joints of the frame `lag`
// frames before, naming it (sequence, timestamp), and flush() the frames still in the smoother.
// A frame the tracker refuses still comes out (zero confidence), so frames and joints pair up.
#pragma once

#include <memory>
#include <vector>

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
  bool locate(const platform::FrameView& frame, TrackedFrame& out) override;
  bool flush(TrackedFrame& out) override;
  int delay() const override { return lag_; }
  const char* name() const override { return "tracker"; }
  // Frames the tracker refused (bad frames).
  long long errors() const { return errors_; }

 private:
  struct FrameId {
    std::int64_t sequence = -1, timestamp_ns = 0;
  };
  TrackerJointsSource(std::unique_ptr<tracking::Tracker> tracker, BodyKind body, int lag);
  void hand_on(TrackedFrame& out);

  std::unique_ptr<tracking::Tracker> tracker_;
  tracking::FixedLagSmoother smoother_;
  tracking::TrackedFrame raw_, smooth_;
  std::vector<FrameId> ids_;  // the frames in the smoother, by push count % size
  std::int64_t pushed_ = 0, handed_ = 0;
  int lag_;
  bool background_ = false;
  long long errors_ = 0;
};

// The tracker's view of a camera frame (no copy).
tracking::ImageView image_view(const platform::FrameView& frame);

}  // namespace mocap::firmware
