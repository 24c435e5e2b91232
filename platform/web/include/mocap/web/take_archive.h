// A closed take as one zip (GET /takes/NAME/take.zip), made while it is sent: the take's served
// files that are present (take_names.h's list, opened through TakeCatalog, so only a closed take,
// only regular files, never through a symlink), each as NAME/FILE, in the order of that list. The
// files are opened once, at open(): the zip holds what the take had then. The zip comes out as the
// server pulls it (read()), one piece of a file at a time, so memory stays bounded (about 0.5 MiB
// with zlib's state) whatever the take's size, and nothing is written anywhere. Zip64 extensions
// appear only where an entry or the archive passes 4 GiB (libarchive's default).
//
// Compression, per entry: the videos (MJPG AVI, H.264 MP4) are stored as they are, since they are
// compressed already and deflate would only burn the box's CPU, which belongs to recording;
// take.json, take.bvh and the CSVs are deflated at zlib's fastest level, 1: 2.4x smaller for
// about 13 ms of a core per MiB on the build machine, where level 6 (zlib's default) gains only
// 2.7x for 4.5x the CPU (docs/BOX.md, "Takes from a phone", has the command).
// Not thread-safe (one reader at a time); allocates.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <sys/types.h>

#include "mocap/core/result.h"
#include "mocap/web/take_catalog.h"

struct archive;

namespace mocap::web {

// The zip's file name in a take's URL.
inline constexpr const char* kTakeArchiveFile = "take.zip";

class TakeArchive {
 public:
  // Bytes of a file read (and fed to the zip) at a time: bounds what one read() holds.
  static constexpr std::size_t kPieceBytes = 64 * 1024;

  // The zip of the closed take `name`. Errors: as TakeCatalog::open_file (one message naming
  // nothing), or libarchive failing to start.
  static Result<std::unique_ptr<TakeArchive>> open(const TakeCatalog& catalog,
                                                   const std::string& name);
  ~TakeArchive();
  TakeArchive(const TakeArchive&) = delete;
  TakeArchive& operator=(const TakeArchive&) = delete;

  // The next bytes of the zip, at most `max` of them into `out`: how many, 0 once the whole zip is
  // out. Errors (the zip cannot be finished): a file unreadable or shorter than when it was
  // opened, libarchive failing; each names the file.
  Result<std::size_t> read(char* out, std::size_t max);
  // The files in the zip, in order (NAME/FILE).
  std::vector<std::string> entries() const;

 private:
  struct Entry {
    int fd;
    std::uint64_t size;
    std::int64_t mtime_s;
    const TakeFileKind* kind;
  };

  TakeArchive() = default;
  Status step();  // puts some more of the zip into pending_
  Status begin_entry();
  Status feed_entry();
  Status end_entry();
  Status fail(const std::string& what);
  static ssize_t on_write(archive* a, void* self, const void* bytes, std::size_t n);

  std::string name_;
  std::vector<Entry> files_;
  archive* zip_ = nullptr;
  std::size_t next_ = 0;  // the entry being written, or the next to begin
  bool in_entry_ = false;
  std::uint64_t left_ = 0;  // bytes of the entry still to feed
  bool finished_ = false;
  bool discard_ = false;  // being destroyed: what libarchive still writes goes nowhere
  std::string error_;     // why the zip cannot be finished, once it cannot
  std::vector<char> piece_;
  std::string pending_;  // zip bytes made and not yet read
  std::size_t pending_pos_ = 0;
};

}  // namespace mocap::web
