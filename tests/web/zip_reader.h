// Reading a zip back in the web tests (libarchive's reader), and undoing HTTP's chunked encoding.
#pragma once

#include <archive.h>
#include <archive_entry.h>

#include <cstdlib>
#include <map>
#include <string>

namespace mocap::web::test {

struct ZipEntry {
  std::string bytes;
  std::string method;  // libarchive's name of the entry's format: "ZIP 2.0 (deflation)", ...
};

struct Zip {
  bool ok = false;  // read to the end without an error
  std::string error;
  std::map<std::string, ZipEntry> entries;  // by path in the zip
};

// `seekable`: through the central directory at the end (as most unzip tools do), else front to
// back from the local headers (as a streaming reader does).
inline Zip read_zip(const std::string& bytes, bool seekable = true) {
  Zip zip;
  archive* a = archive_read_new();
  if (seekable)
    archive_read_support_format_zip_seekable(a);
  else
    archive_read_support_format_zip_streamable(a);
  if (archive_read_open_memory(a, bytes.data(), bytes.size()) != ARCHIVE_OK) {
    zip.error = archive_error_string(a);
    archive_read_free(a);
    return zip;
  }
  archive_entry* entry = nullptr;
  int r = ARCHIVE_OK;
  while ((r = archive_read_next_header(a, &entry)) == ARCHIVE_OK) {
    ZipEntry& e = zip.entries[archive_entry_pathname(entry)];
    e.method = archive_format_name(a);
    char buf[65536];
    la_ssize_t n = 0;
    while ((n = archive_read_data(a, buf, sizeof buf)) > 0)
      e.bytes.append(buf, static_cast<std::size_t>(n));
    if (n < 0) break;
  }
  zip.ok = r == ARCHIVE_EOF;
  if (!zip.ok) zip.error = archive_error_string(a) ? archive_error_string(a) : "read failed";
  archive_read_free(a);
  return zip;
}

// The body of a chunked HTTP reply; `complete` says whether the last (empty) chunk came.
inline std::string dechunk(const std::string& body, bool* complete) {
  std::string out;
  std::size_t pos = 0;
  *complete = false;
  for (;;) {
    const std::size_t eol = body.find("\r\n", pos);
    if (eol == std::string::npos) return out;
    const std::string line = body.substr(pos, eol - pos);
    if (line.empty() || line.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos)
      return out;
    const std::size_t size = std::strtoull(line.c_str(), nullptr, 16);
    if (size == 0) {
      *complete = true;
      return out;
    }
    if (eol + 2 + size > body.size()) return out;
    out.append(body, eol + 2, size);
    pos = eol + 2 + size + 2;
  }
}

}  // namespace mocap::web::test
