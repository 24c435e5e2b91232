// What a URL may name inside the takes folder: a take folder name as the box makes them
// (take-YYYYMMDD-HHMMSS, or -N after it when two takes start in the same second:
// firmware/take_naming.h) and a file from a fixed list of a take's files. Anything else (dots,
// slashes, percent signs, other files) is not a take. Pure.
#pragma once

#include <string_view>

namespace mocap::web {

struct TakeFileKind {
  const char* name;          // take.bvh
  const char* content_type;  // text/plain; charset=utf-8
  bool download;             // Content-Disposition: attachment (else inline)
};

// take-YYYYMMDD-HHMMSS with an optional -N (N from 2, at most 4 digits, no leading zero).
bool is_take_name(std::string_view name);
// The file's kind when `file` is on the list of files a take serves, else nullptr.
const TakeFileKind* take_file_kind(std::string_view file);
// The list (for the summaries: which of them a take has).
const TakeFileKind* take_file_kinds_begin();
const TakeFileKind* take_file_kinds_end();
// Newest first: by start time, then the later -N first. Both must be take names.
bool newer_take_first(std::string_view a, std::string_view b);

}  // namespace mocap::web
