// A 2D tracker and the fixed-lag smoother as the box's joints source (see
// smoothed_joints_source.h).
#include "mocap/firmware/smoothed_joints_source.h"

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

SmoothedJointsSource::SmoothedJointsSource(const tracking::SmootherOptions& smoother)
    : smoother_(smoother), ids_(static_cast<std::size_t>(smoother.lag + 2)), lag_(smoother.lag) {}

void SmoothedJointsSource::hand_on(TrackedFrame& out) {
  const FrameId& id =
      ids_[static_cast<std::size_t>(handed_++ % static_cast<std::int64_t>(ids_.size()))];
  out.sequence = id.sequence;
  out.timestamp_ns = id.timestamp_ns;
  out.joints = smooth_.joints.joints;
  out.confidence = smooth_.joints.confidence;
  out.evidence = smooth_.evidence;
  out.face_size = smooth_.face_size;
  out.found = false;
  for (float c : out.confidence) out.found = out.found || c > 0;
}

bool SmoothedJointsSource::locate(const platform::FrameView& frame, TrackedFrame& out) {
  if (!track(frame, raw_)) {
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

bool SmoothedJointsSource::flush(TrackedFrame& out) {
  if (!smoother_.flush(smooth_)) return false;
  hand_on(out);
  return true;
}

}  // namespace mocap::firmware
