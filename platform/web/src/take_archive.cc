// A closed take as one zip, made while it is sent (see take_archive.h).
#include "mocap/web/take_archive.h"

#include <archive.h>
#include <archive_entry.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <string_view>

#include <sys/stat.h>

namespace mocap::web {
namespace {

// zlib's fastest level, for the text files (the videos are stored).
constexpr const char* kDeflateLevel = "1";

bool compressed_already(const TakeFileKind& kind) {
  return std::string_view(kind.content_type).starts_with("video/");
}

}  // namespace

Result<std::unique_ptr<TakeArchive>> TakeArchive::open(const TakeCatalog& catalog,
                                                       const std::string& name) {
  std::unique_ptr<TakeArchive> zip(new TakeArchive);
  zip->name_ = name;
  for (const auto* kind = take_file_kinds_begin(); kind != take_file_kinds_end(); ++kind) {
    auto file = catalog.open_file(name, kind->name);
    if (!file) {
      // Every closed take has its take.json: without it, there is no take to zip.
      if (std::string_view(kind->name) == "take.json") return Error{file.error()};
      continue;
    }
    const std::uint64_t size = file->size();
    const int fd = file->release();
    struct stat st {};
    const std::int64_t mtime = ::fstat(fd, &st) == 0 ? st.st_mtime : 0;
    zip->files_.push_back(Entry{fd, size, mtime, kind});
  }
  zip->zip_ = archive_write_new();
  if (!zip->zip_) return Error{"the take's zip cannot start: out of memory"};
  // No blocking: every byte libarchive makes goes to on_write at once, without padding.
  if (archive_write_set_format_zip(zip->zip_) != ARCHIVE_OK ||
      archive_write_set_format_option(zip->zip_, "zip", "compression-level", kDeflateLevel) !=
          ARCHIVE_OK ||
      archive_write_set_bytes_per_block(zip->zip_, 0) != ARCHIVE_OK ||
      archive_write_open(zip->zip_, zip.get(), nullptr, &TakeArchive::on_write, nullptr) !=
          ARCHIVE_OK)
    return Error{std::string("the take's zip cannot start: ") + archive_error_string(zip->zip_)};
  zip->piece_.resize(kPieceBytes);
  return zip;
}

TakeArchive::~TakeArchive() {
  if (zip_) {
    // Cut off midway (the client hung up): libarchive closes the zip on the way out; nothing of
    // that needs keeping.
    discard_ = true;
    archive_write_free(zip_);
  }
  for (const Entry& e : files_)
    if (e.fd >= 0) ::close(e.fd);
}

std::vector<std::string> TakeArchive::entries() const {
  std::vector<std::string> names;
  for (const Entry& e : files_) names.push_back(name_ + "/" + e.kind->name);
  return names;
}

Result<std::size_t> TakeArchive::read(char* out, std::size_t max) {
  // A failure sticks: a zip cut short must never end as if it were whole.
  if (!error_.empty()) return Error{error_};
  while (pending_pos_ == pending_.size() && !finished_) {
    pending_.clear();
    pending_pos_ = 0;
    if (const Status s = step(); !s) {
      error_ = s.error();
      return Error{error_};
    }
  }
  const std::size_t n = std::min(max, pending_.size() - pending_pos_);
  std::memcpy(out, pending_.data() + pending_pos_, n);
  pending_pos_ += n;
  return n;
}

Status TakeArchive::step() {
  if (in_entry_) return left_ > 0 ? feed_entry() : end_entry();
  if (next_ < files_.size()) return begin_entry();
  finished_ = true;
  if (archive_write_close(zip_) != ARCHIVE_OK) return fail("the end of the zip");
  return Ok{};
}

Status TakeArchive::begin_entry() {
  const Entry& e = files_[next_];
  // Between entries libarchive takes a method for the next (the level stays kDeflateLevel).
  const int method = compressed_already(*e.kind) ? archive_write_zip_set_compression_store(zip_)
                                                 : archive_write_zip_set_compression_deflate(zip_);
  if (method != ARCHIVE_OK) return fail(e.kind->name);
  archive_entry* entry = archive_entry_new();
  if (!entry) return Error{"the take's zip: out of memory"};
  archive_entry_set_pathname(entry, (name_ + "/" + e.kind->name).c_str());
  archive_entry_set_filetype(entry, AE_IFREG);
  archive_entry_set_perm(entry, 0644);
  archive_entry_set_size(entry, static_cast<la_int64_t>(e.size));
  archive_entry_set_mtime(entry, e.mtime_s, 0);
  const int r = archive_write_header(zip_, entry);
  archive_entry_free(entry);
  if (r != ARCHIVE_OK) return fail(e.kind->name);
  in_entry_ = true;
  left_ = e.size;
  return Ok{};
}

Status TakeArchive::feed_entry() {
  const Entry& e = files_[next_];
  const std::size_t want = static_cast<std::size_t>(std::min<std::uint64_t>(left_, kPieceBytes));
  ssize_t got = 0;
  do got = ::read(e.fd, piece_.data(), want);
  while (got < 0 && errno == EINTR);
  if (got < 0)
    return Error{std::string("the take's ") + e.kind->name + ": " + std::strerror(errno)};
  if (got == 0) return Error{std::string("the take's ") + e.kind->name + " shrank while zipped"};
  if (archive_write_data(zip_, piece_.data(), static_cast<std::size_t>(got)) != got)
    return fail(e.kind->name);
  left_ -= static_cast<std::uint64_t>(got);
  return Ok{};
}

Status TakeArchive::end_entry() {
  Entry& e = files_[next_];
  if (archive_write_finish_entry(zip_) != ARCHIVE_OK) return fail(e.kind->name);
  ::close(e.fd);
  e.fd = -1;
  in_entry_ = false;
  ++next_;
  return Ok{};
}

Status TakeArchive::fail(const std::string& what) {
  const char* why = archive_error_string(zip_);
  return Error{"the take's zip, at " + what + ": " + (why ? why : "libarchive failed")};
}

ssize_t TakeArchive::on_write(archive* /*a*/, void* self, const void* bytes, std::size_t n) {
  auto* zip = static_cast<TakeArchive*>(self);
  if (!zip->discard_) zip->pending_.append(static_cast<const char*>(bytes), n);
  return static_cast<ssize_t>(n);
}

}  // namespace mocap::web
