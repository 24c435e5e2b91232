// Room left for takes (see takes_space.h).
#include "mocap/web/takes_space.h"

#include <cerrno>
#include <cmath>
#include <cstring>

#include <sys/statvfs.h>

namespace mocap::web {

Result<std::uint64_t> free_bytes(const std::string& dir) {
  struct statvfs s {};
  if (::statvfs(dir.c_str(), &s) != 0)
    return Error{"takes folder " + dir + ": " + std::strerror(errno)};
  return static_cast<std::uint64_t>(s.f_bavail) * s.f_frsize;
}

TakesSpace takes_space(std::uint64_t free, const nlohmann::json& takes, int recent) {
  TakesSpace space;
  space.free_bytes = free;
  double bytes = 0, seconds = 0;
  int counted = 0;
  for (const auto& t : takes) {
    if (counted == recent) break;
    if (!t.is_object()) continue;
    const double d = t.value("duration_s", 0.0);
    const double b = t.value("size_bytes", 0.0);
    if (!(d > 0) || !(b > 0)) continue;
    bytes += b;
    seconds += d;
    ++counted;
  }
  if (counted == 0) return space;
  const double bytes_per_s = bytes / seconds;
  const double mean_duration_s = seconds / counted;
  space.takes_left = static_cast<std::int64_t>(
      std::floor(static_cast<double>(free) / (bytes_per_s * mean_duration_s)));
  space.seconds_left =
      static_cast<std::int64_t>(std::floor(static_cast<double>(free) / bytes_per_s));
  return space;
}

}  // namespace mocap::web
