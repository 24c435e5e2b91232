// A video file as a camera through OpenCV (see video_file_camera.h).
#include "mocap/platform/video_file_camera.h"

#include <filesystem>

#include <opencv2/videoio.hpp>
#include <opencv2/videoio/registry.hpp>

namespace mocap::platform {
namespace {

class OpenCvVideoCamera final : public VideoFileCamera {
 public:
  OpenCvVideoCamera(std::string path, const cv::VideoCapture& capture, const VideoFileInfo& info)
      : path_(std::move(path)), capture_(capture), info_(info) {
    for (auto& image : slots_) image.create(info_.height, info_.width, CV_8UC3);
  }

  Status start() override { return Ok{}; }
  void stop() override {}

  FrameWait next_frame(FrameView& out, std::int64_t) override {
    if (done_) return FrameWait::lost;
    cv::Mat& image = slots_[static_cast<std::size_t>(next_slot_)];
    bool ok = false;
    try {
      ok = capture_.read(image);
    } catch (const cv::Exception& e) {
      error_ = path_ + ": decoding frame " + std::to_string(sequence_) + " failed: " + e.what();
    }
    if (!ok || image.empty()) {
      done_ = true;
      at_end_ = error_.empty();
      return FrameWait::lost;
    }
    if (image.cols != info_.width || image.rows != info_.height || image.type() != CV_8UC3) {
      done_ = true;
      error_ = path_ + ": frame " + std::to_string(sequence_) + " changes size or format";
      return FrameWait::lost;
    }
    out = FrameView{};
    out.format = PixelFormat::bgr24;
    out.width = image.cols;
    out.height = image.rows;
    out.planes[0] = image.data;
    out.strides[0] = static_cast<int>(image.step[0]);
    out.sequence = sequence_;
    out.timestamp_ns = static_cast<std::int64_t>(static_cast<double>(sequence_) * 1e9 / info_.fps);
    out.slot = next_slot_;
    ++sequence_;
    ++delivered_;
    next_slot_ = (next_slot_ + 1) % kSlots;
    return FrameWait::frame;
  }

  void release(const FrameView&) override {}
  CameraStats stats() const override { return {delivered_, 0}; }
  std::string error() const override { return at_end_ ? "" : error_; }
  std::string name() const override { return "file:" + path_; }
  VideoFileInfo info() const override { return info_; }
  bool at_end() const override { return at_end_; }

 private:
  static constexpr int kSlots = 2;
  std::string path_;
  cv::VideoCapture capture_;
  VideoFileInfo info_;
  std::array<cv::Mat, kSlots> slots_;
  int next_slot_ = 0;
  std::int64_t sequence_ = 0;
  std::int64_t delivered_ = 0;
  bool done_ = false;
  bool at_end_ = false;
  std::string error_;
};

}  // namespace

Result<std::unique_ptr<VideoFileCamera>> open_video_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return Error{path + ": no such video file"};
  cv::VideoCapture capture;
  // FFmpeg decodes every format the box and `mocap render` write. Left to choose (CAP_ANY),
  // OpenCV also tries its camera backends on a file it cannot read: gPhoto2 then scans USB for
  // cameras (half a second, and a leak inside libgphoto2 that the ASan suite reports).
  const int api = cv::videoio_registry::hasBackend(cv::CAP_FFMPEG) ? cv::CAP_FFMPEG : cv::CAP_ANY;
  try {
    capture.open(path, api);
  } catch (const cv::Exception& e) {
    return Error{path + ": OpenCV cannot open it: " + e.what()};
  }
  if (!capture.isOpened()) return Error{path + ": OpenCV cannot decode this file"};
  VideoFileInfo info;
  info.width = static_cast<int>(capture.get(cv::CAP_PROP_FRAME_WIDTH));
  info.height = static_cast<int>(capture.get(cv::CAP_PROP_FRAME_HEIGHT));
  info.fps = capture.get(cv::CAP_PROP_FPS);
  info.frames = static_cast<long>(capture.get(cv::CAP_PROP_FRAME_COUNT));
  if (info.width <= 0 || info.height <= 0) return Error{path + ": no frame size in the file"};
  if (!(info.fps > 0) || info.fps > 1000) return Error{path + ": no usable frame rate in the file"};
  return std::unique_ptr<VideoFileCamera>(std::make_unique<OpenCvVideoCamera>(path, capture, info));
}

}  // namespace mocap::platform
