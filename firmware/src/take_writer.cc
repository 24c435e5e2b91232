// The take writer thread (see take_writer.h).
#include "mocap/firmware/take_writer.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <limits>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "mocap/firmware/take_files.h"

namespace mocap::firmware {

// The review video: MJPG in an AVI, the stick figure drawn on each frame (its joints filled
// yellow when the tracker is sure of them, hollow orange when not).
class TakeWriter::Video {
 public:
  bool open(const std::string& path, double fps, int width, int height) {
    try {
      return writer_.open(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps,
                          cv::Size(width, height));
    } catch (const cv::Exception&) {
      return false;
    }
  }
  void write(VideoSlot& slot, BodyKind body) {
    cv::Mat& image = slot.image;
    if (slot.found) {
      for (int l = 0; l < link_count(body); ++l) {
        const Link& link = kLinks[static_cast<std::size_t>(l)];
        const auto& a = slot.joints[index(link.parent)];
        const auto& b = slot.joints[index(link.child)];
        cv::line(image, cv::Point2f(a.x(), a.y()), cv::Point2f(b.x(), b.y()), cv::Scalar(0, 255, 0),
                 2, cv::LINE_AA);
      }
      for (int j = 0; j < joint_count(body); ++j) {
        const auto& p = slot.joints[static_cast<std::size_t>(j)];
        const bool sure = slot.confidence[static_cast<std::size_t>(j)] >= 0.5f;
        cv::circle(image, cv::Point2f(p.x(), p.y()), sure ? 3 : 4,
                   sure ? cv::Scalar(0, 255, 255) : cv::Scalar(0, 140, 255), sure ? cv::FILLED : 1,
                   cv::LINE_AA);
      }
    }
    char text[64];
    std::snprintf(text, sizeof text, "%s %.2f s", slot.marked ? "MARK" : "REC", slot.t);
    cv::putText(image, text, cv::Point(10, 24), cv::FONT_HERSHEY_SIMPLEX, 0.7,
                slot.marked ? cv::Scalar(0, 255, 255) : cv::Scalar(0, 0, 255), 2);
    writer_.write(image);
  }
  void close() { writer_.release(); }

 private:
  cv::VideoWriter writer_;
};

TakeWriter::TakeWriter(const WriterOptions& options)
    : options_(options), ring_(static_cast<std::size_t>(options.ring_items)) {
  for (int i = 0; i < options.video_slots; ++i) {
    auto slot = std::make_unique<VideoSlot>();
    slot->image.create(options.height, options.width, CV_8UC3);
    video_slots_.push_back(std::move(slot));
  }
  staged_.resize(video_slots_.size());
  const char* names[3] = {kJoints2dCsv, kJoints3dCsv, kMarkersCsv};
  for (std::size_t i = 0; i < files_.size(); ++i) {
    files_[i].name = names[i];
    files_[i].buffer.resize(1 << 16);
  }
  video_ = std::make_unique<Video>();
  thread_ = std::thread([this] { run(); });
}

TakeWriter::~TakeWriter() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  thread_.join();
  close_files();
}

bool TakeWriter::push(Item&& item) {
  std::unique_lock lock(mutex_);
  if (count_ == ring_.size()) {
    if (!options_.lockstep) {
      ring_overruns_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    const auto t0 = std::chrono::steady_clock::now();
    idle_.wait(lock, [this] { return count_ < ring_.size(); });
    lockstep_wait_ns_ +=
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0)
            .count();
  }
  ring_[(head_ + count_) % ring_.size()] = std::move(item);
  ++count_;
  lock.unlock();
  wake_.notify_one();
  return true;
}

bool TakeWriter::open(TakeStart start) {
  Item item;
  item.kind = Kind::open;
  item.start = std::make_shared<const TakeStart>(std::move(start));
  {
    std::lock_guard lock(mutex_);
    disk_error_.clear();
  }
  disk_failed_.store(false);
  return push(std::move(item));
}

bool TakeWriter::push_joints2d(std::int64_t frame, double t, const Joints2& px,
                               const std::array<float, kJointCount>& confidence) {
  Item item;
  item.kind = Kind::row2;
  item.frame = frame;
  item.t = t;
  for (std::size_t j = 0; j < px.size(); ++j)
    item.xyz[j] = Eigen::Vector3f(px[j].x(), px[j].y(), 0);
  item.confidence = confidence;
  return push(std::move(item));
}

bool TakeWriter::push_joints3d(std::int64_t frame, double t, const Joints3& m,
                               const std::array<float, kJointCount>& confidence) {
  Item item;
  item.kind = Kind::row3;
  item.frame = frame;
  item.t = t;
  item.xyz = m;
  item.confidence = confidence;
  return push(std::move(item));
}

bool TakeWriter::push_marker(std::int64_t frame, double t) {
  Item item;
  item.kind = Kind::marker;
  item.frame = frame;
  item.t = t;
  return push(std::move(item));
}

bool TakeWriter::copy_frame(const platform::FrameView& frame, VideoSlot& slot) {
  if (frame.width != slot.image.cols || frame.height != slot.image.rows) return false;
  if (frame.format == platform::PixelFormat::bgr24) {
    const cv::Mat src(frame.height, frame.width, CV_8UC3,
                      const_cast<std::uint8_t*>(frame.planes[0]),
                      static_cast<std::size_t>(frame.strides[0]));
    src.copyTo(slot.image);
  } else {
    // I420 in one block (libcamera's usual layout) converts directly; otherwise the Y plane.
    const bool packed = frame.strides[0] == frame.width &&
                        frame.planes[1] == frame.planes[0] + frame.width * frame.height &&
                        frame.planes[2] == frame.planes[1] + frame.width * frame.height / 4;
    if (packed) {
      const cv::Mat src(frame.height * 3 / 2, frame.width, CV_8UC1,
                        const_cast<std::uint8_t*>(frame.planes[0]));
      cv::cvtColor(src, slot.image, cv::COLOR_YUV2BGR_I420);
    } else {
      const cv::Mat y(frame.height, frame.width, CV_8UC1,
                      const_cast<std::uint8_t*>(frame.planes[0]),
                      static_cast<std::size_t>(frame.strides[0]));
      cv::cvtColor(y, slot.image, cv::COLOR_GRAY2BGR);
    }
  }
  return true;
}

bool TakeWriter::stage_video(const platform::FrameView& frame, std::int64_t frame_index, double t,
                             bool marked) {
  if (video_slots_.empty() || staged_count_ == staged_.size()) {
    if (!video_slots_.empty()) video_dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  const int index = next_video_slot_;
  VideoSlot* slot = video_slots_[static_cast<std::size_t>(index)].get();
  if (slot->busy.load(std::memory_order_acquire)) {
    // Lockstep waits for the writer; a slot still staged can only be freed by its commit.
    bool staged = false;
    for (std::size_t i = 0; i < staged_count_; ++i)
      staged = staged || staged_[(staged_head_ + i) % staged_.size()] == index;
    if (!options_.lockstep || staged) {
      video_dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    wait_idle();
  }
  if (!copy_frame(frame, *slot)) {
    video_dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  slot->frame = frame_index;
  slot->t = t;
  slot->marked = marked;
  slot->busy.store(true, std::memory_order_release);
  staged_[(staged_head_ + staged_count_++) % staged_.size()] = index;
  next_video_slot_ = (next_video_slot_ + 1) % static_cast<int>(video_slots_.size());
  return true;
}

bool TakeWriter::commit_video(std::int64_t frame_index, const Joints2& px, bool found,
                              const std::array<float, kJointCount>* confidence) {
  while (staged_count_ > 0) {
    const int index = staged_[staged_head_];
    VideoSlot& slot = *video_slots_[static_cast<std::size_t>(index)];
    if (slot.frame > frame_index) return false;  // this frame's image was never staged
    staged_head_ = (staged_head_ + 1) % staged_.size();
    --staged_count_;
    if (slot.frame < frame_index) {  // passed over: no joints came for it
      slot.busy.store(false, std::memory_order_release);
      video_dropped_.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    slot.joints = px;
    slot.found = found;
    if (confidence)
      slot.confidence = *confidence;
    else
      slot.confidence.fill(1.0f);
    Item item;
    item.kind = Kind::video;
    item.video_slot = index;
    if (!push(std::move(item))) {
      slot.busy.store(false);
      return false;
    }
    return true;
  }
  return false;
}

void TakeWriter::drop_staged() {
  for (; staged_count_ > 0; --staged_count_) {
    video_slots_[static_cast<std::size_t>(staged_[staged_head_])]->busy.store(false);
    staged_head_ = (staged_head_ + 1) % staged_.size();
    video_dropped_.fetch_add(1, std::memory_order_relaxed);
  }
}

bool TakeWriter::push_video(const platform::FrameView& frame, const Joints2& px, bool found,
                            double t, bool marked) {
  // Joints and image together: any frames still staged are passed over.
  constexpr std::int64_t kNow = std::numeric_limits<std::int64_t>::max();
  return stage_video(frame, kNow, t, marked) && commit_video(kNow, px, found);
}

bool TakeWriter::set_calibration(nlohmann::json calibration) {
  Item item;
  item.kind = Kind::calibration;
  item.meta = std::make_shared<const nlohmann::json>(std::move(calibration));
  return push(std::move(item));
}

bool TakeWriter::flush() {
  Item item;
  item.kind = Kind::flush;
  const bool ok = push(std::move(item));
  if (options_.lockstep) wait_idle();
  return ok;
}

bool TakeWriter::close(nlohmann::json end) {
  drop_staged();
  Item item;
  item.kind = Kind::close;
  item.meta = std::make_shared<const nlohmann::json>(std::move(end));
  const bool ok = push(std::move(item));
  if (options_.lockstep) wait_idle();
  return ok;
}

void TakeWriter::inject_disk_full() {
  Item item;
  item.kind = Kind::disk_full;
  push(std::move(item));
}

void TakeWriter::wait_idle() {
  const auto t0 = std::chrono::steady_clock::now();
  std::unique_lock lock(mutex_);
  idle_.wait(lock, [this] { return count_ == 0 && !busy_; });
  lockstep_wait_ns_ +=
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0)
          .count();
}

std::string TakeWriter::disk_error() const {
  std::lock_guard lock(mutex_);
  return disk_error_;
}

std::string TakeWriter::last_close_error() const {
  std::lock_guard lock(mutex_);
  return last_close_error_;
}

WriterStats TakeWriter::stats() const {
  return {rows_written_.load(), ring_overruns_.load(), video_dropped_.load(), takes_closed_.load()};
}

void TakeWriter::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return count_ > 0 || stopping_; });
    if (count_ == 0 && stopping_) return;
    Item item = std::move(ring_[head_]);
    ring_[head_].start.reset();
    ring_[head_].meta.reset();
    head_ = (head_ + 1) % ring_.size();
    --count_;
    busy_ = true;
    lock.unlock();
    handle(item);
    lock.lock();
    busy_ = false;
    idle_.notify_all();
  }
}

void TakeWriter::fail(const std::string& message) {
  if (disk_failed_.load()) return;
  {
    std::lock_guard lock(mutex_);
    disk_error_ = message;
  }
  disk_failed_.store(true);
  // Give back the reserve, so that the take can still be closed on a full disk.
  std::error_code ec;
  std::filesystem::remove(dir_ + "/" + kReserveFile, ec);
  if (sim_disk_.full) sim_disk_.free_bytes += static_cast<std::int64_t>(kReserveBytes);
}

bool TakeWriter::put(File& f, const char* data, std::size_t n) {
  if (!f.fp || disk_failed_.load()) return false;
  if (!sim_disk_.take(n)) {
    fail(f.name + ": " + std::strerror(ENOSPC));
    return false;
  }
  if (std::fwrite(data, 1, n, f.fp) != n) {
    fail(f.name + ": " + std::strerror(errno));
    return false;
  }
  return true;
}

void TakeWriter::flush_files() {
  for (File& f : files_) {
    if (!f.fp || disk_failed_.load()) continue;
    if (std::fflush(f.fp) != 0 || ::fdatasync(fileno(f.fp)) != 0)
      fail(f.name + ": " + std::strerror(errno));
  }
}

void TakeWriter::close_files() {
  for (File& f : files_)
    if (f.fp) {
      std::fclose(f.fp);
      f.fp = nullptr;
    }
  video_->close();
}

void TakeWriter::handle(const Item& item) {
  switch (item.kind) {
    case Kind::open: do_open(*item.start); return;
    case Kind::close: do_close(*item.meta); return;
    case Kind::disk_full:
      sim_disk_.full = true;
      sim_disk_.free_bytes = 0;
      return;
    case Kind::flush: flush_files(); return;
    default: break;
  }
  if (!take_open_) return;
  switch (item.kind) {
    case Kind::row2:
    case Kind::row3: {
      const bool two = item.kind == Kind::row2;
      std::size_t n = 0;
      if (two) {
        Joints2 px{};
        for (std::size_t j = 0; j < px.size(); ++j) px[j] = item.xyz[j].head<2>();
        n = format_joints2d_row(line_, item.frame, item.t, px, item.confidence, body_);
      } else {
        n = format_joints3d_row(line_, item.frame, item.t, item.xyz, item.confidence, body_);
      }
      if (n > 0 && put(files_[two ? 0 : 1], line_.data(), n)) rows_written_.fetch_add(1);
      return;
    }
    case Kind::marker: {
      const int n = std::snprintf(line_.data(), line_.size(), "%lld,%.4f\n",
                                  static_cast<long long>(item.frame), item.t);
      if (n > 0) put(files_[2], line_.data(), static_cast<std::size_t>(n));
      return;
    }
    case Kind::video: {
      VideoSlot& slot = *video_slots_[static_cast<std::size_t>(item.video_slot)];
      if (!disk_failed_.load() && sim_disk_.take(slot.image.total() / 10))
        video_->write(slot, body_);
      slot.busy.store(false, std::memory_order_release);
      return;
    }
    case Kind::calibration:
      doc_["calibration"] = *item.meta;
      if (!disk_failed_.load())
        if (auto s = write_file_atomically(dir_, kTakeJson, doc_.dump(2) + "\n", &sim_disk_); !s)
          fail(s.error());
      return;
    default: return;
  }
}

void TakeWriter::do_open(const TakeStart& start) {
  close_files();
  dir_ = start.dir;
  body_ = start.body;
  doc_ = start.doc;
  doc_["complete"] = false;
  doc_["recovered"] = false;
  take_open_ = true;
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) return fail(dir_ + ": cannot create the take folder: " + ec.message());
  if (auto s = write_file_atomically(dir_, kTakeJson, doc_.dump(2) + "\n", &sim_disk_); !s)
    return fail(s.error());
  // Space kept back so that a full disk still lets the take close (take.json, take.bvh).
  if (const int fd =
          ::open((dir_ + "/" + kReserveFile).c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
      fd >= 0) {
    (void)::posix_fallocate(fd, 0, static_cast<off_t>(kReserveBytes));
    ::close(fd);
  }
  const std::string headers[3] = {joints2d_header(body_), joints3d_header(body_), kMarkersHeader};
  for (std::size_t i = 0; i < files_.size(); ++i) {
    File& f = files_[i];
    f.fp = std::fopen((dir_ + "/" + f.name).c_str(), "wbe");
    if (!f.fp) return fail(f.name + ": " + std::strerror(errno));
    std::setvbuf(f.fp, f.buffer.data(), _IOFBF, f.buffer.size());
    put(f, headers[i].data(), headers[i].size());
  }
  flush_files();
  if (start.review_video &&
      !video_->open(dir_ + "/" + kReviewVideo, start.fps, options_.width, options_.height))
    doc_["review_video_error"] = "OpenCV could not open an MJPG writer";
}

void TakeWriter::do_close(const nlohmann::json& end) {
  if (!take_open_) return;
  flush_files();
  close_files();
  for (const auto& [key, value] : end.items()) doc_[key] = value;
  if (disk_failed_.load()) {
    doc_["stop_reason"] = "disk_full";
    doc_["disk_error"] = disk_error();
  }
  const Status s = finalize_take(dir_, doc_, &sim_disk_);
  take_open_ = false;
  {
    std::lock_guard lock(mutex_);
    last_close_error_ = s ? "" : s.error();
  }
  takes_closed_.fetch_add(1);
}

}  // namespace mocap::firmware
