// Take folder names and start times (see take_naming.h).
#include "mocap/firmware/take_naming.h"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>

namespace mocap::firmware {
namespace {

std::tm utc(std::int64_t unix_ms) {
  const auto s = static_cast<std::time_t>(unix_ms / 1000);
  std::tm tm{};
  gmtime_r(&s, &tm);
  return tm;
}

}  // namespace

std::string take_folder_name(std::int64_t unix_ms) {
  const std::tm tm = utc(unix_ms);
  char buf[96];
  std::snprintf(buf, sizeof buf, "take-%04d%02d%02d-%02d%02d%02d", tm.tm_year + 1900, tm.tm_mon + 1,
                tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec);
  return buf;
}

std::string unique_take_dir(const std::string& output_dir, std::int64_t unix_ms,
                            const std::string& taken) {
  const std::string base = output_dir + "/" + take_folder_name(unix_ms);
  std::string dir = base;
  std::error_code ec;
  for (int n = 2; std::filesystem::exists(dir, ec) || dir == taken; ++n)
    dir = base + "-" + std::to_string(n);
  return dir;
}

std::string iso_time(std::int64_t unix_ms) {
  const std::tm tm = utc(unix_ms);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec,
                static_cast<int>(unix_ms % 1000));
  return buf;
}

std::int64_t unix_now_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace mocap::firmware
