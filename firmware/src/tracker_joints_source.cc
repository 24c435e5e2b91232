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
    : tracker_(std::move(tracker)),
      smoother_({body, lag}),
      ids_(static_cast<std::size_t>(lag + 2)),
      lag_(lag) {}

Status TrackerJointsSource::learn_background(const platform::FrameView& empty_hall) {
  if (auto s = tracker_->learn_background(image_view(empty_hall)); !s)
    return Error{"tracker background: " + s.error()};
  background_ = true;
  return Ok{};
}

void TrackerJointsSource::hand_on(TrackedFrame& out) {
  const FrameId& id = ids_[static_cast<std::size_t>(handed_++ % static_cast<std::int64_t>(ids_.size()))];
  out.sequence = id.sequence;
  out.timestamp_ns = id.timestamp_ns;
  out.joints = smooth_.joints.joints;
  out.confidence = smooth_.joints.confidence;
  out.evidence = smooth_.evidence;
  out.face_size = smooth_.face_size;
  out.found = false;
  for (float c : out.confidence) out.found = out.found || c > 0;
}

bool TrackerJointsSource::locate(const platform::FrameView& frame, TrackedFrame& out) {
  // The box's first frame is the empty hall (a frame the tracker refuses: track() says so below).
  if (!background_) background_ = true, (void)learn_background(frame);
  if (!tracker_->track(image_view(frame), raw_)) {
    // Still one frame in the smoother, with nothing seen, so that every frame comes out.
    ++errors_;
    raw_.joints.confidence.fill(0.0f);
    raw_.joints.flags.fill(tracking::JointFlag::lost);
    raw_.evidence.clear();
    raw_.all_parts_found = false;
  }
  ids_[static_cast<std::size_t>(pushed_++ % static_cast<std::int64_t>(ids_.size()))] = {
      frame.sequence, frame.timestamp_ns};
  if (!smoother_.push(raw_, smooth_)) return false;  // the first `lag` frames
  hand_on(out);
  return true;
}

bool TrackerJointsSource::flush(TrackedFrame& out) {
  if (!smoother_.flush(smooth_)) return false;
  hand_on(out);
  return true;
}

}  // namespace mocap::firmware
