// One HTTP byte range (see byte_range.h).
#include "mocap/web/byte_range.h"

#include <charconv>
#include <optional>

namespace mocap::web {
namespace {

std::optional<std::uint64_t> number(std::string_view s) {
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc{} || end != s.data() + s.size()) return std::nullopt;
  return v;
}

}  // namespace

ByteRange parse_byte_range(std::string_view header, std::uint64_t size) {
  constexpr std::string_view kUnit = "bytes=";
  if (header.substr(0, kUnit.size()) != kUnit) return {};
  const std::string_view spec = header.substr(kUnit.size());
  const auto dash = spec.find('-');
  if (dash == std::string_view::npos || spec.find(',') != std::string_view::npos) return {};
  const std::string_view a = spec.substr(0, dash), b = spec.substr(dash + 1);
  if (a.empty()) {  // the last b bytes
    const auto suffix = number(b);
    if (!suffix) return {};
    if (*suffix == 0 || size == 0) return {ByteRange::unsatisfiable};
    const std::uint64_t n = *suffix < size ? *suffix : size;
    return {ByteRange::part, size - n, n};
  }
  const auto first = number(a);
  if (!first) return {};
  std::uint64_t last = size ? size - 1 : 0;
  if (!b.empty()) {
    const auto l = number(b);
    if (!l || *l < *first) return {};
    if (*l < last) last = *l;
  }
  if (*first >= size) return {ByteRange::unsatisfiable};
  return {ByteRange::part, *first, last - *first + 1};
}

}  // namespace mocap::web
