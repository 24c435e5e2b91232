// One HTTP Range of bytes ("bytes=FIRST-LAST", "bytes=FIRST-", "bytes=-SUFFIX"), so that a
// browser can seek in a video. Several ranges, or a header that is not one of these, are ignored
// (the whole file is served, as RFC 9110 allows). Pure.
#pragma once

#include <cstdint>
#include <string_view>

namespace mocap::web {

struct ByteRange {
  enum Kind { whole, part, unsatisfiable } kind = whole;
  std::uint64_t first = 0, length = 0;
};

ByteRange parse_byte_range(std::string_view header, std::uint64_t size);

}  // namespace mocap::web
