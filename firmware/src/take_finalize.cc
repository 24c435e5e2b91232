// Closing a take's folder (see take_finalize.h).
#include "mocap/firmware/take_finalize.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

#include "mocap/firmware/take_bvh.h"
#include "mocap/firmware/take_files.h"

namespace mocap::firmware {

bool SimDisk::take(std::size_t n) {
  if (!full) return true;
  if (static_cast<std::int64_t>(n) > free_bytes) return false;
  free_bytes -= static_cast<std::int64_t>(n);
  return true;
}

AtomicFile::AtomicFile(std::string dir, const std::string& name, SimDisk* sim_disk)
    : dir_(std::move(dir)), path_(dir_ + "/" + name), tmp_(path_ + ".tmp"), sim_disk_(sim_disk) {
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) error_ = tmp_ + ": " + std::strerror(errno);
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(tmp_.c_str());
  }
}

void AtomicFile::write(const char* data, std::size_t n) {
  if (!error_.empty()) return;
  if (sim_disk_ && !sim_disk_->take(n)) {
    error_ = path_ + ": " + std::strerror(ENOSPC);
    return;
  }
  std::size_t done = 0;
  while (done < n) {
    const ssize_t w = ::write(fd_, data + done, n - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      error_ = path_ + ": " + std::strerror(errno);
      return;
    }
    done += static_cast<std::size_t>(w);
  }
}

Status AtomicFile::commit() {
  if (error_.empty() && (::fdatasync(fd_) < 0)) error_ = path_ + ": " + std::strerror(errno);
  if (fd_ >= 0 && ::close(fd_) < 0 && error_.empty()) error_ = path_ + ": " + std::strerror(errno);
  fd_ = -1;
  if (error_.empty() && ::rename(tmp_.c_str(), path_.c_str()) < 0)
    error_ = path_ + ": " + std::strerror(errno);
  if (!error_.empty()) {
    ::unlink(tmp_.c_str());
    return Error{error_};
  }
  // The rename itself reaches the disk with the folder.
  if (const int dfd = ::open(dir_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
  return Ok{};
}

Status write_file_atomically(const std::string& dir, const std::string& name,
                             const std::string& text, SimDisk* sim_disk) {
  AtomicFile f(dir, name, sim_disk);
  f.write(text);
  return f.commit();
}

namespace {

// take.bvh from joints3d.csv in two passes over the file, in constant memory (but for the
// per-link lengths of an uncalibrated take, whose medians need every frame's lengths).
struct BvhPass {
  long frames = 0;
  double first_t = 0, last_t = 0;
};

Result<BvhPass> scan_rows(const std::string& path, BodyKind body,
                          std::vector<std::vector<float>>* link_lengths) {
  Joints3CsvReader reader;
  if (auto s = reader.open(path, body); !s) return Error{s.error()};
  BvhPass pass;
  Joints3Row row;
  while (reader.next(row)) {
    if (pass.frames == 0) pass.first_t = row.t;
    pass.last_t = row.t;
    ++pass.frames;
    if (link_lengths)
      for (int l = 0; l < link_count(body); ++l) {
        const Link& link = kLinks[static_cast<std::size_t>(l)];
        (*link_lengths)[static_cast<std::size_t>(l)].push_back(
            (row.joints[index(link.child)] - row.joints[index(link.parent)]).norm());
      }
  }
  if (!reader.error().empty()) return Error{reader.error()};
  return pass;
}

Status write_bvh(const std::string& dir, BodyKind body, const LinkLengthsM& lengths, long frames,
                 double frame_rate, SimDisk* sim_disk) {
  Joints3CsvReader reader;
  if (auto s = reader.open(dir + "/" + kJoints3dCsv, body); !s) return s;
  AtomicFile out(dir, kTakeBvh, sim_disk);
  out.write(take_bvh_header(body, lengths, frames, frame_rate));
  std::string chunk;
  chunk.reserve(1 << 17);
  Joints3Row row;
  for (long f = 0; f < frames && reader.next(row); ++f) {
    append_take_bvh_frame(chunk, body, lengths, row.joints);
    if (chunk.size() > (1 << 16)) {
      out.write(chunk);
      chunk.clear();
    }
  }
  out.write(chunk);
  return out.commit();
}

Status finalize(const std::string& dir, nlohmann::json doc, SimDisk* sim_disk) {
  const auto body = body_from_name(doc.value("body", "full")).value_or(BodyKind::full);
  double frame_rate = doc.value("frame_rate", 30.0);
  if (!(frame_rate > 0 && frame_rate <= 1000)) frame_rate = 30.0;
  const std::int64_t frames = count_complete_rows(dir + "/" + kJoints2dCsv);
  const std::string csv = dir + "/" + kJoints3dCsv;

  LinkLengthsM lengths{};
  const nlohmann::json calibration = doc.value("calibration", nlohmann::json::object());
  const bool calibrated = calibration.is_object() && calibration.value("calibrated", false) &&
                          calibration.contains("link_lengths_m") &&
                          calibration["link_lengths_m"].is_object();
  std::vector<std::vector<float>> link_lengths(calibrated ? 0 : kMaxLinks);
  auto pass = scan_rows(csv, body, calibrated ? nullptr : &link_lengths);
  if (!pass) return Error{"take " + dir + ": " + pass.error()};
  if (calibrated) {
    for (int l = 0; l < link_count(body); ++l)
      lengths[static_cast<std::size_t>(l)] = calibration["link_lengths_m"].value(link_name(l), 0.0);
  } else {
    for (int l = 0; l < link_count(body); ++l) {
      auto& v = link_lengths[static_cast<std::size_t>(l)];
      if (v.empty()) continue;
      std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
      lengths[static_cast<std::size_t>(l)] = v[v.size() / 2];
    }
    link_lengths.clear();
  }

  // fps as measured: frames over the time they span (frame times are stamped by the sensor).
  double fps = frame_rate;
  if (pass->frames >= 2 && pass->last_t > pass->first_t)
    fps = static_cast<double>(pass->frames - 1) / (pass->last_t - pass->first_t);

  nlohmann::json markers = nlohmann::json::array();
  for (const auto& m : read_markers_csv(dir + "/" + kMarkersCsv))
    markers.push_back({{"frame", m.frame}, {"t", m.t}});

  doc["frames"] = frames;
  doc["frames_3d"] = pass->frames;
  doc["fps"] = fps;
  doc["markers"] = markers;
  if (pass->frames > 0) doc["duration_s"] = pass->last_t;

  const Status bvh = write_bvh(dir, body, lengths, pass->frames, frame_rate, sim_disk);
  nlohmann::json files = {
      {"joints2d", kJoints2dCsv}, {"joints3d", kJoints3dCsv}, {"markers", kMarkersCsv}};
  if (bvh)
    files["bvh"] = kTakeBvh;
  else
    doc["bvh_error"] = bvh.error();
  std::error_code ec;
  if (std::filesystem::exists(dir + "/" + kReviewVideo, ec)) files["review_video"] = kReviewVideo;
  doc["files"] = files;
  doc["complete"] = true;
  if (auto s = write_file_atomically(dir, kTakeJson, doc.dump(2) + "\n", sim_disk); !s)
    return Error{"take " + dir + ": " + s.error()};
  std::filesystem::remove(dir + "/" + kReserveFile, ec);
  return Ok{};
}

}  // namespace

Status finalize_take(const std::string& dir, nlohmann::json doc, SimDisk* sim_disk) {
  // take.json comes from disk on recovery: a field of the wrong type is an error, not a crash.
  try {
    return finalize(dir, std::move(doc), sim_disk);
  } catch (const nlohmann::json::exception& e) {
    return Error{"take " + dir + ": take.json: " + e.what()};
  }
}

}  // namespace mocap::firmware
