// Closing a take's folder (see take_finalize.h).
#include "mocap/firmware/take_finalize.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "mocap/firmware/take_bvh.h"
#include "mocap/firmware/take_files.h"

namespace mocap::firmware {

bool SimDisk::take(std::size_t n) {
  if (!full) return true;
  if (static_cast<std::int64_t>(n) > free_bytes) return false;
  free_bytes -= static_cast<std::int64_t>(n);
  return true;
}

Status write_file_atomically(const std::string& dir, const std::string& name,
                             const std::string& text, SimDisk* sim_disk) {
  const std::string path = dir + "/" + name;
  const std::string tmp = path + ".tmp";
  if (sim_disk && !sim_disk->take(text.size()))
    return Error{path + ": " + std::strerror(ENOSPC)};
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return Error{tmp + ": " + std::strerror(errno)};
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      return Error{path + ": " + std::strerror(err)};
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fdatasync(fd) < 0 || ::close(fd) < 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    return Error{path + ": " + std::strerror(err)};
  }
  if (::rename(tmp.c_str(), path.c_str()) < 0) return Error{path + ": " + std::strerror(errno)};
  // The rename itself reaches the disk with the folder.
  if (const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
  return Ok{};
}

namespace {

Status finalize(const std::string& dir, nlohmann::json doc, SimDisk* sim_disk) {
  const auto body = body_from_name(doc.value("body", "full")).value_or(BodyKind::full);
  double frame_rate = doc.value("frame_rate", 30.0);
  if (!(frame_rate > 0 && frame_rate <= 1000)) frame_rate = 30.0;
  const std::int64_t frames = count_complete_rows(dir + "/" + kJoints2dCsv);
  auto rows = read_joints3d_csv(dir + "/" + kJoints3dCsv, body);
  if (!rows) return Error{"take " + dir + ": " + rows.error()};

  std::vector<Joints3> joints;
  joints.reserve(rows->size());
  for (const auto& r : *rows) joints.push_back(r.joints);
  LinkLengthsM lengths{};
  const nlohmann::json calibration = doc.value("calibration", nlohmann::json::object());
  if (calibration.is_object() && calibration.value("calibrated", false) &&
      calibration.contains("link_lengths_m") && calibration["link_lengths_m"].is_object()) {
    for (int l = 0; l < link_count(body); ++l)
      lengths[static_cast<std::size_t>(l)] =
          calibration["link_lengths_m"].value(link_name(l), 0.0);
  } else {
    lengths = median_link_lengths(body, joints);
  }

  // fps as measured: frames over the time they span (frame times are stamped by the sensor).
  double fps = frame_rate;
  if (rows->size() >= 2 && rows->back().t > rows->front().t)
    fps = static_cast<double>(rows->size() - 1) / (rows->back().t - rows->front().t);

  nlohmann::json markers = nlohmann::json::array();
  for (const auto& m : read_markers_csv(dir + "/" + kMarkersCsv))
    markers.push_back({{"frame", m.frame}, {"t", m.t}});

  doc["frames"] = frames;
  doc["frames_3d"] = rows->size();
  doc["fps"] = fps;
  doc["markers"] = markers;
  if (!rows->empty()) doc["duration_s"] = rows->back().t;

  const Status bvh = write_file_atomically(dir, kTakeBvh, take_bvh_text(body, lengths, joints, frame_rate), sim_disk);
  nlohmann::json files = {{"joints2d", kJoints2dCsv}, {"joints3d", kJoints3dCsv}, {"markers", kMarkersCsv}};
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
