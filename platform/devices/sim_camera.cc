// The simulated camera (see sim_camera.h).
#include "mocap/platform/sim_camera.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

namespace mocap::platform {

SimCamera::SimCamera(SimClock& clock, const SimDancer& dancer, double fps, SimCameraFaults faults,
                     int width, int height)
    : clock_(clock), dancer_(dancer), fps_(fps), faults_(std::move(faults)), width_(width),
      height_(height) {
  for (auto& image : images_) image.create(height_, width_, CV_8UC3);
  // A plain hall: a floor and a wall, so the review video has something behind the dancer.
  background_.create(height_, width_, CV_8UC3);
  background_.setTo(cv::Scalar(150, 160, 170));
  background_(cv::Rect(0, height_ * 3 / 4, width_, height_ - height_ * 3 / 4))
      .setTo(cv::Scalar(70, 95, 120));
}

Status SimCamera::start() {
  started_ = true;
  return Ok{};
}

std::int64_t SimCamera::frame_time_ns(std::int64_t sequence) const {
  return static_cast<std::int64_t>(std::llround(static_cast<double>(sequence) * 1e9 / fps_));
}

bool SimCamera::skipped(std::int64_t t_ns) const {
  for (const auto& s : faults_.stalls)
    if (t_ns >= s.t_ns && t_ns < s.t_ns + s.duration_ns) return true;
  const auto frame_ns = static_cast<std::int64_t>(1e9 / fps_);
  for (const auto& d : faults_.drops)
    if (t_ns >= d.t_ns && t_ns < d.t_ns + d.count * frame_ns - frame_ns / 2) return true;
  return false;
}

FrameWait SimCamera::next_frame(FrameView& out, std::int64_t timeout_ns) {
  const std::int64_t deadline = clock_.now_ns() + timeout_ns;
  if (lost_ || !started_) {  // time goes on without frames
    clock_.advance_to(deadline);
    return FrameWait::lost;
  }
  for (;;) {
    const std::int64_t t = frame_time_ns(next_sequence_);
    if (faults_.loss_ns >= 0 && faults_.loss_ns <= t && faults_.loss_ns <= deadline) {
      clock_.advance_to(faults_.loss_ns);
      lost_ = true;
      return FrameWait::lost;
    }
    if (t > deadline) {
      clock_.advance_to(deadline);
      return FrameWait::timeout;
    }
    if (skipped(t)) {  // the sensor counted it, nobody got it
      ++next_sequence_;
      ++stats_.dropped;
      continue;
    }
    if (busy_[static_cast<std::size_t>(next_slot_)]) {  // the processing thread holds every slot
      ++next_sequence_;
      ++stats_.dropped;
      continue;
    }
    clock_.advance_to(t);
    const int slot = next_slot_;
    next_slot_ = (next_slot_ + 1) % kSlots;
    SimTruth& truth = truth_[static_cast<std::size_t>(slot)];
    truth.sequence = next_sequence_;
    truth.joints3 = dancer_.pose_at(t);
    for (std::size_t j = 0; j < truth.joints3.size(); ++j)
      truth.joints2[j] = {truth.joints3[j].x(), -truth.joints3[j].y()};
    truth.calibrating = dancer_.calibrating_at(t);
    render(slot, truth.joints2);
    busy_[static_cast<std::size_t>(slot)] = true;
    const cv::Mat& image = images_[static_cast<std::size_t>(slot)];
    out = FrameView{};
    out.format = PixelFormat::bgr24;
    out.width = width_;
    out.height = height_;
    out.planes[0] = image.data;
    out.strides[0] = static_cast<int>(image.step[0]);
    out.sequence = next_sequence_++;
    out.timestamp_ns = t;
    out.slot = slot;
    ++stats_.delivered;
    return FrameWait::frame;
  }
}

void SimCamera::release(const FrameView& frame) {
  if (frame.slot >= 0 && frame.slot < kSlots) busy_[static_cast<std::size_t>(frame.slot)] = false;
}

std::string SimCamera::error() const { return lost_ ? "sim camera: lost (scripted fault)" : ""; }

void SimCamera::render(int slot, const Joints2& j) {
  cv::Mat& image = images_[static_cast<std::size_t>(slot)];
  background_.copyTo(image);
  for (const auto& link : kLinks) {
    const auto& a = j[static_cast<std::size_t>(index(link.parent))];
    const auto& b = j[static_cast<std::size_t>(index(link.child))];
    cv::line(image, cv::Point(static_cast<int>(a.x()), static_cast<int>(a.y())),
             cv::Point(static_cast<int>(b.x()), static_cast<int>(b.y())), cv::Scalar(60, 40, 180),
             9, cv::LINE_8);
  }
  const auto& head = j[static_cast<std::size_t>(index(Joint::head))];
  cv::circle(image, cv::Point(static_cast<int>(head.x()), static_cast<int>(head.y())), 14,
             cv::Scalar(90, 140, 200), cv::FILLED);
}

}  // namespace mocap::platform
