// The tracker as the box's joints source (see tracker_joints_source.h).
#include "mocap/firmware/tracker_joints_source.h"

namespace mocap::firmware {

tracking::ImageView image_view(const platform::FrameView& frame) {
  tracking::ImageView v;
  v.format = frame.format == platform::PixelFormat::yuv420 ? tracking::PixelFormat::i420
                                                           : tracking::PixelFormat::bgr;
  v.width = frame.width;
  v.height = frame.height;
  for (std::size_t p = 0; p < 3; ++p) {
    v.planes[p] = frame.planes[p];
    v.strides[p] = frame.strides[p];
  }
  return v;
}

Result<std::unique_ptr<TrackerJointsSource>> TrackerJointsSource::create(
    const BoxConfig& config, const tracking::SkinModel& skin) {
  tracking::TrackerConfig tc;
  tc.width = config.camera.width;
  tc.height = config.camera.height;
  tc.body = config.body;
  auto tracker = tracking::Tracker::create(tc, skin);
  if (!tracker) return Error{"tracker: " + tracker.error()};
  return std::unique_ptr<TrackerJointsSource>(
      new TrackerJointsSource(std::move(*tracker), config.body, config.decoder.lag));
}

TrackerJointsSource::TrackerJointsSource(std::unique_ptr<tracking::Tracker> tracker, BodyKind body,
                                         int lag)
    : tracker_(std::move(tracker)), smoother_({body, lag}), lag_(lag) {}

Status TrackerJointsSource::learn_background(const platform::FrameView& empty_hall) {
  if (auto s = tracker_->learn_background(image_view(empty_hall)); !s)
    return Error{"tracker background: " + s.error()};
  background_ = true;
  return Ok{};
}

void TrackerJointsSource::locate(const platform::FrameView& frame, TrackedFrame& out) {
  out.found = false;
  out.confidence.fill(0.0f);
  out.evidence.clear();
  if (!background_) {  // the box's first frame: the empty hall
    if (learn_background(frame)) return;
    background_ = true;  // a frame the tracker refuses: track() reports it below
  }
  if (!tracker_->track(image_view(frame), raw_)) {
    ++errors_;
    return;
  }
  if (!smoother_.push(raw_, smooth_)) return;  // the first `lag` frames
  out.joints = smooth_.joints.joints;
  out.confidence = smooth_.joints.confidence;
  out.evidence = smooth_.evidence;
  for (float c : out.confidence) out.found = out.found || c > 0;
}

}  // namespace mocap::firmware
