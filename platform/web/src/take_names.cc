// Take and file names in URLs (see take_names.h).
#include "mocap/web/take_names.h"

#include <algorithm>
#include <array>
#include <iterator>

namespace mocap::web {
namespace {

// take-YYYYMMDD-HHMMSS
constexpr std::size_t kBaseLength = 20;

constexpr std::array kKinds = {
    TakeFileKind{"take.json", "application/json", false},
    TakeFileKind{"take.bvh", "text/plain; charset=utf-8", true},
    TakeFileKind{"joints2d.csv", "text/csv; charset=utf-8", true},
    TakeFileKind{"joints3d.csv", "text/csv; charset=utf-8", true},
    TakeFileKind{"markers.csv", "text/csv; charset=utf-8", true},
    TakeFileKind{"review.avi", "video/x-msvideo", true},
    TakeFileKind{"review.mp4", "video/mp4", false},
};

bool digits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

int suffix(std::string_view name) {
  if (name.size() <= kBaseLength) return 1;
  int n = 0;
  for (char c : name.substr(kBaseLength + 1)) n = n * 10 + (c - '0');
  return n;
}

}  // namespace

bool is_take_name(std::string_view name) {
  if (name.size() < kBaseLength || name.substr(0, 5) != "take-" || name[13] != '-' ||
      !digits(name.substr(5, 8)) || !digits(name.substr(14, 6)))
    return false;
  if (name.size() == kBaseLength) return true;
  const std::string_view n = name.substr(kBaseLength + 1);
  return name[kBaseLength] == '-' && n.size() <= 4 && digits(n) && n[0] != '0' && n != "1";
}

const TakeFileKind* take_file_kind(std::string_view file) {
  for (const auto& kind : kKinds)
    if (file == kind.name) return &kind;
  return nullptr;
}

const TakeFileKind* take_file_kinds_begin() { return kKinds.data(); }
const TakeFileKind* take_file_kinds_end() { return kKinds.data() + kKinds.size(); }

bool newer_take_first(std::string_view a, std::string_view b) {
  const std::string_view base_a = a.substr(0, kBaseLength), base_b = b.substr(0, kBaseLength);
  if (base_a != base_b) return base_a > base_b;
  return suffix(a) > suffix(b);
}

}  // namespace mocap::web
