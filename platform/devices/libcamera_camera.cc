// The board's camera through libcamera (see libcamera_camera.h). Everything is allocated before
// start(): buffers (FrameBufferAllocator), their mappings (mmap once), one request per buffer.
// libcamera completes requests on its own thread; on_complete() only records the metadata and
// pushes the slot into a bounded queue (never blocking), and the processing thread gives the
// slot back through release(), which requeues the request.
#include "mocap/platform/libcamera_camera.h"

#include <atomic>
#include <map>
#include <mutex>
#include <utility>
#include <vector>

#include <libcamera/camera.h>
#include <libcamera/camera_manager.h>
#include <libcamera/control_ids.h>
#include <libcamera/controls.h>
#include <libcamera/formats.h>
#include <libcamera/framebuffer.h>
#include <libcamera/framebuffer_allocator.h>
#include <libcamera/logging.h>
#include <libcamera/request.h>
#include <libcamera/stream.h>
#include <libcamera/version.h>
#include <sys/mman.h>

#include "mocap/platform/slot_queue.h"

// Releases before 0.2 orient the image with CameraConfiguration::transform, later ones with
// ::orientation (libcamera/orientation.h).
#define MOCAP_LIBCAMERA_AT_LEAST(major, minor) \
  (LIBCAMERA_VERSION_MAJOR > (major) ||        \
   (LIBCAMERA_VERSION_MAJOR == (major) && LIBCAMERA_VERSION_MINOR >= (minor)))
#if MOCAP_LIBCAMERA_AT_LEAST(0, 2)
#include <libcamera/orientation.h>
#else
#include <libcamera/transform.h>
#endif

namespace mocap::platform {
namespace {

namespace lc = libcamera;

struct Slot {
  std::unique_ptr<lc::Request> request;
  std::array<const std::uint8_t*, 3> planes{};
  std::int64_t sequence = 0;
  std::int64_t timestamp_ns = 0;
};

struct Mapping {
  void* address = nullptr;
  std::size_t length = 0;
};

class LibcameraCamera final : public Camera {
 public:
  explicit LibcameraCamera(LibcameraOptions options) : options_(std::move(options)) {}
  ~LibcameraCamera() override { shutdown(); }
  LibcameraCamera(const LibcameraCamera&) = delete;
  LibcameraCamera& operator=(const LibcameraCamera&) = delete;

  Status open() {
    lc::logSetLevel("*", "ERROR");
    manager_ = std::make_unique<lc::CameraManager>();
    if (const int err = manager_->start(); err < 0)
      return Error{"camera: libcamera's camera manager failed to start (error " +
                   std::to_string(err) + ")"};
    const auto cameras = manager_->cameras();
    if (cameras.empty())
      return Error{"camera: no camera found (libcamera " + libcamera_build_version() +
                   " lists none: is the camera connected, enabled, and the user in group video?)"};
    if (options_.camera_id.empty()) {
      camera_ = cameras.front();
    } else {
      camera_ = manager_->get(options_.camera_id);
      if (!camera_) {
        std::string ids;
        for (const auto& c : cameras) ids += (ids.empty() ? "" : ", ") + c->id();
        return Error{"camera: no camera with id \"" + options_.camera_id + "\" (present: " + ids +
                     ")"};
      }
    }
    name_ = "libcamera:" + camera_->id();
    if (camera_->acquire() < 0) return Error{"camera " + camera_->id() + ": busy (acquire failed)"};
    acquired_ = true;
    return configure();
  }

  Status start() override {
    lc::ControlList controls(lc::controls::controls);
    // A fixed frame rate: the minimum and maximum frame durations both 1/fps (microseconds).
    const std::int64_t frame_us = 1'000'000 / options_.fps;
    controls.set(lc::controls::FrameDurationLimits,
                 lc::Span<const std::int64_t, 2>({frame_us, frame_us}));
    camera_->requestCompleted.connect(this, &LibcameraCamera::on_complete);
    camera_->disconnected.connect(this, &LibcameraCamera::on_disconnected);
    if (const int err = camera_->start(&controls); err < 0)
      return Error{"camera " + camera_->id() + ": start failed (error " + std::to_string(err) +
                   ")"};
    started_ = true;
    for (auto& slot : slots_)
      if (const int err = camera_->queueRequest(slot.request.get()); err < 0)
        return Error{"camera " + camera_->id() + ": queueing a request failed (error " +
                     std::to_string(err) + ")"};
    return Ok{};
  }

  void stop() override {
    if (!started_) return;
    camera_->stop();
    camera_->requestCompleted.disconnect(this, &LibcameraCamera::on_complete);
    camera_->disconnected.disconnect(this, &LibcameraCamera::on_disconnected);
    started_ = false;
  }

  // A camera that was unplugged comes back as a new libcamera Camera: everything is let go of
  // and made again, as at start-up.
  Status reopen() override {
    shutdown();
    lost_.store(false);
    last_sequence_ = -1;
    if (auto s = open(); !s) return s;
    return start();
  }

  FrameWait next_frame(FrameView& out, std::int64_t timeout_ns) override {
    int index = -1;
    if (!queue_->pop(index, timeout_ns)) return lost_.load() ? FrameWait::lost : FrameWait::timeout;
    const Slot& slot = slots_[static_cast<std::size_t>(index)];
    out = FrameView{};
    out.format = format_;
    out.width = static_cast<int>(size_.width);
    out.height = static_cast<int>(size_.height);
    out.planes = slot.planes;
    out.strides = strides_;
    out.sequence = slot.sequence;
    out.timestamp_ns = slot.timestamp_ns;
    out.slot = index;
    delivered_.fetch_add(1, std::memory_order_relaxed);
    return FrameWait::frame;
  }

  void release(const FrameView& frame) override {
    if (frame.slot < 0 || frame.slot >= static_cast<int>(slots_.size()) || !started_) return;
    lc::Request* request = slots_[static_cast<std::size_t>(frame.slot)].request.get();
    request->reuse(lc::Request::ReuseBuffers);
    camera_->queueRequest(request);
  }

  CameraStats stats() const override {
    return {delivered_.load(std::memory_order_relaxed), dropped_.load(std::memory_order_relaxed)};
  }
  std::string error() const override {
    return lost_.load() ? "camera " + name_ + ": disconnected" : "";
  }
  std::string name() const override { return name_; }

 private:
  Status configure() {
    const std::vector<lc::StreamRole> roles{lc::StreamRole::VideoRecording};
    config_ = camera_->generateConfiguration(roles);
    if (!config_ || config_->empty())
      return Error{"camera " + camera_->id() + ": no configuration for video recording"};
    lc::StreamConfiguration& stream_config = config_->at(0);
    stream_config.size =
        lc::Size(static_cast<unsigned>(options_.width), static_cast<unsigned>(options_.height));
    stream_config.pixelFormat = lc::formats::YUV420;
    stream_config.bufferCount = static_cast<unsigned>(options_.buffer_count);
    if (options_.rotate_180) {
#if MOCAP_LIBCAMERA_AT_LEAST(0, 2)
      config_->orientation = lc::Orientation::Rotate180;
#else
      config_->transform = lc::Transform::Rot180;
#endif
    }
    if (config_->validate() == lc::CameraConfiguration::Invalid)
      return Error{"camera " + camera_->id() + ": 640x480 YUV420 configuration refused"};
    // libcamera's RGB888 is B, G, R in memory: OpenCV's BGR.
    if (stream_config.pixelFormat != lc::formats::YUV420 &&
        stream_config.pixelFormat != lc::formats::RGB888) {
      stream_config.pixelFormat = lc::formats::RGB888;
      if (config_->validate() == lc::CameraConfiguration::Invalid ||
          stream_config.pixelFormat != lc::formats::RGB888)
        return Error{"camera " + camera_->id() + ": offers neither YUV420 nor RGB888 (got " +
                     stream_config.pixelFormat.toString() + ")"};
    }
    if (stream_config.size.width != static_cast<unsigned>(options_.width) ||
        stream_config.size.height != static_cast<unsigned>(options_.height))
      return Error{"camera " + camera_->id() + ": cannot capture " +
                   std::to_string(options_.width) + "x" + std::to_string(options_.height) +
                   " (offers " + stream_config.size.toString() + ")"};
    if (const int err = camera_->configure(config_.get()); err < 0)
      return Error{"camera " + camera_->id() + ": configure failed (error " + std::to_string(err) +
                   ")"};
    stream_ = stream_config.stream();
    size_ = stream_config.size;
    const int stride = static_cast<int>(stream_config.stride);
    if (stream_config.pixelFormat == lc::formats::YUV420) {
      format_ = PixelFormat::yuv420;
      strides_ = {stride, stride / 2, stride / 2};
    } else {
      format_ = PixelFormat::bgr24;
      strides_ = {stride, 0, 0};
    }
    return allocate();
  }

  Status allocate() {
    allocator_ = std::make_unique<lc::FrameBufferAllocator>(camera_);
    if (allocator_->allocate(stream_) < 0)
      return Error{"camera " + camera_->id() + ": cannot allocate buffers"};
    const auto& buffers = allocator_->buffers(stream_);
    queue_ = std::make_unique<SlotQueue>(static_cast<int>(buffers.size()));
    slots_.resize(buffers.size());
    for (std::size_t i = 0; i < buffers.size(); ++i) {
      lc::FrameBuffer* buffer = buffers[i].get();
      Slot& slot = slots_[i];
      slot.request = camera_->createRequest(i);
      if (!slot.request || slot.request->addBuffer(stream_, buffer) < 0)
        return Error{"camera " + camera_->id() + ": cannot create a request"};
      // Map each dmabuf once, however many planes share it.
      const auto& planes = buffer->planes();
      for (std::size_t p = 0; p < planes.size() && p < 3; ++p) {
        const int fd = planes[p].fd.get();
        std::size_t length = 0;
        for (const auto& q : planes)
          if (q.fd.get() == fd) length = std::max<std::size_t>(length, q.offset + q.length);
        auto it = mappings_.find(fd);
        if (it == mappings_.end()) {
          void* address = mmap(nullptr, length, PROT_READ, MAP_SHARED, fd, 0);
          if (address == MAP_FAILED)
            return Error{"camera " + camera_->id() + ": cannot map a frame buffer"};
          it = mappings_.emplace(fd, Mapping{address, length}).first;
        }
        slot.planes[p] = static_cast<const std::uint8_t*>(it->second.address) + planes[p].offset;
      }
      if (format_ == PixelFormat::yuv420 && planes.size() == 1) {  // one contiguous buffer
        const auto h = static_cast<std::size_t>(size_.height);
        slot.planes[1] = slot.planes[0] + static_cast<std::size_t>(strides_[0]) * h;
        slot.planes[2] = slot.planes[1] + static_cast<std::size_t>(strides_[1]) * (h / 2);
      }
    }
    return Ok{};
  }

  // libcamera's thread: record, hand over, never block.
  void on_complete(lc::Request* request) {
    if (request->status() == lc::Request::RequestCancelled) return;
    const auto index = static_cast<std::size_t>(request->cookie());
    lc::FrameBuffer* buffer = request->findBuffer(stream_);
    const lc::FrameMetadata& metadata = buffer->metadata();
    const auto sequence = static_cast<std::int64_t>(metadata.sequence);
    if (last_sequence_ >= 0 && sequence > last_sequence_ + 1)
      dropped_.fetch_add(sequence - last_sequence_ - 1, std::memory_order_relaxed);
    last_sequence_ = sequence;
    Slot& slot = slots_[index];
    slot.sequence = sequence;
    slot.timestamp_ns = static_cast<std::int64_t>(metadata.timestamp);
    if (metadata.status != lc::FrameMetadata::FrameSuccess ||
        !queue_->try_push(static_cast<int>(index))) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      request->reuse(lc::Request::ReuseBuffers);
      camera_->queueRequest(request);
    }
  }

  void on_disconnected() { lost_.store(true); }

  void shutdown() {
    stop();
    slots_.clear();
    for (const auto& [fd, m] : mappings_) munmap(m.address, m.length);
    mappings_.clear();
    if (allocator_ && stream_) allocator_->free(stream_);
    allocator_.reset();
    config_.reset();
    if (acquired_) camera_->release();
    camera_.reset();
    if (manager_) manager_->stop();
    manager_.reset();
  }

  LibcameraOptions options_;
  std::unique_ptr<lc::CameraManager> manager_;
  std::shared_ptr<lc::Camera> camera_;
  std::unique_ptr<lc::CameraConfiguration> config_;
  std::unique_ptr<lc::FrameBufferAllocator> allocator_;
  lc::Stream* stream_ = nullptr;
  lc::Size size_;
  PixelFormat format_ = PixelFormat::yuv420;
  std::array<int, 3> strides_{};
  std::vector<Slot> slots_;
  std::map<int, Mapping> mappings_;
  std::unique_ptr<SlotQueue> queue_;
  std::string name_ = "libcamera";
  bool acquired_ = false;
  bool started_ = false;
  std::int64_t last_sequence_ = -1;  // libcamera's thread only
  std::atomic<std::int64_t> delivered_{0};
  std::atomic<std::int64_t> dropped_{0};
  std::atomic<bool> lost_{false};
};

}  // namespace

std::string libcamera_build_version() {
  return std::to_string(LIBCAMERA_VERSION_MAJOR) + "." + std::to_string(LIBCAMERA_VERSION_MINOR) +
         "." + std::to_string(LIBCAMERA_VERSION_PATCH);
}

Result<std::unique_ptr<Camera>> open_libcamera(const LibcameraOptions& options) {
  if (options.fps <= 0) return Error{"camera: fps must be positive"};
  auto camera = std::make_unique<LibcameraCamera>(options);
  if (auto status = camera->open(); !status) return Error{status.error()};
  return std::unique_ptr<Camera>(std::move(camera));
}

}  // namespace mocap::platform
