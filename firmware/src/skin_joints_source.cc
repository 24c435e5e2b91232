// The skin-colour tracker as the box's joints source (see skin_joints_source.h).
#include "mocap/firmware/skin_joints_source.h"

namespace mocap::firmware {

Result<std::unique_ptr<SkinJointsSource>> SkinJointsSource::create(
    const BoxConfig& config, const tracking::SkinModel& skin) {
  tracking::TrackerConfig tc;
  tc.width = config.camera.width;
  tc.height = config.camera.height;
  tc.body = config.body;
  auto tracker = tracking::Tracker::create(tc, skin);
  if (!tracker) return Error{"tracker: " + tracker.error()};
  return std::unique_ptr<SkinJointsSource>(
      new SkinJointsSource(std::move(*tracker), config.body, config.decoder.lag));
}

SkinJointsSource::SkinJointsSource(std::unique_ptr<tracking::Tracker> tracker, BodyKind body,
                                   int lag)
    : SmoothedJointsSource({body, lag}), tracker_(std::move(tracker)) {}

Status SkinJointsSource::learn_background(const platform::FrameView& empty_hall) {
  if (auto s = tracker_->learn_background(image_view(empty_hall)); !s)
    return Error{"tracker background: " + s.error()};
  background_ = true;
  return Ok{};
}

Status SkinJointsSource::track(const platform::FrameView& frame, tracking::TrackedFrame& raw) {
  // The box's first frame is the empty hall (a frame the tracker refuses: track() says so).
  if (!background_) background_ = true, (void)learn_background(frame);
  return tracker_->track(image_view(frame), raw);
}

}  // namespace mocap::firmware
