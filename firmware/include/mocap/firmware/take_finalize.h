// Closing a take's folder, the same way after a clean stop and after a power cut: take.bvh from
// the 3D rows on disk, then take.json marked complete (so "complete" means every file is there),
// then the space reserve is given back. Never touches other folders.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "mocap/core/result.h"

namespace mocap::firmware {

// Simulated storage: once full, writes fail with ENOSPC until space is freed (the reserve).
struct SimDisk {
  bool full = false;
  std::int64_t free_bytes = 0;
  // Whether `n` bytes fit; takes them when they do.
  bool take(std::size_t n);
};

inline constexpr std::size_t kReserveBytes = 1 << 20;

// A file written through a temporary (`name.tmp`) and renamed into place by commit(), so that a
// power cut leaves the old file or the new one, never a torn one. Writes go through `sim_disk`
// when given. The first error is kept; commit() then removes the temporary and reports it.
class AtomicFile {
 public:
  AtomicFile(std::string dir, const std::string& name, SimDisk* sim_disk);
  ~AtomicFile();  // without commit(): the temporary is removed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  void write(const char* data, std::size_t n);
  void write(const std::string& s) { write(s.data(), s.size()); }
  Status commit();

 private:
  std::string dir_, path_, tmp_;
  SimDisk* sim_disk_;
  int fd_ = -1;
  std::string error_;
};

// Writes `text` to `dir/name` through a temporary file, fsync and rename, so that a power cut
// leaves the old file or the new one. Errors name the file and the reason.
Status write_file_atomically(const std::string& dir, const std::string& name,
                             const std::string& text, SimDisk* sim_disk);

// `doc`: take.json so far (start, config, calibration, and stop fields). Adds frames, fps,
// markers, files, complete = true and writes take.bvh and take.json. Errors: the folder's data
// cannot be read, or the disk refuses the files (take.json then stays incomplete, and the next
// start retries).
Status finalize_take(const std::string& dir, nlohmann::json doc, SimDisk* sim_disk);

}  // namespace mocap::firmware
