// The takes folder as the web server sees it: only closed takes (take.json says "complete": true,
// which the box writes last when it closes or recovers a take: firmware/take_finalize.h), only
// real folders directly under it named as the box names them, only the files of take_names.h,
// never through a symlink (every open is relative to the folder's descriptor with O_NOFOLLOW).
// Thread-safe (reads only); allocates.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mocap/core/result.h"
#include "mocap/web/take_names.h"

namespace mocap::web {

// An open take file; closes it unless release()d.
class TakeFile {
 public:
  TakeFile(int fd, std::uint64_t size, const TakeFileKind* kind)
      : fd_(fd), size_(size), kind_(kind) {}
  TakeFile(TakeFile&& other) noexcept;
  TakeFile& operator=(TakeFile&& other) noexcept;
  TakeFile(const TakeFile&) = delete;
  ~TakeFile();
  int release();
  std::uint64_t size() const { return size_; }
  const TakeFileKind& kind() const { return *kind_; }

 private:
  int fd_;
  std::uint64_t size_;
  const TakeFileKind* kind_;
};

class TakeCatalog {
 public:
  // Errors: `dir` missing, not a folder, unreadable (named).
  static Result<TakeCatalog> open(const std::string& dir);
  TakeCatalog(TakeCatalog&& other) noexcept;
  TakeCatalog& operator=(TakeCatalog&&) = delete;
  TakeCatalog(const TakeCatalog&) = delete;
  ~TakeCatalog();

  // The closed takes, newest first, each {name, start_time, duration_s, frames, markers
  // [{frame, t}], calibrated, recovered, size_bytes, files [names], video, frame_rate}. video:
  // "ready" (review.mp4 is there), "preparing" (review.avi without review.mp4: the box or mocap
  // serve makes it after the take closes), "none" (no review video); frame_rate: take.json's
  // (null if it has none).
  nlohmann::json list() const;
  // `file` of the closed take `name`. Errors (one message, naming nothing): not a take name, not
  // a served file, no such take or file, a symlink, not closed.
  Result<TakeFile> open_file(const std::string& name, const std::string& file) const;
  const std::string& dir() const { return dir_; }

 private:
  TakeCatalog(std::string dir, int fd) : dir_(std::move(dir)), fd_(fd) {}
  std::string dir_;
  int fd_;
};

}  // namespace mocap::web
