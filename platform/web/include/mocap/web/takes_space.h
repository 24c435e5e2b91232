// How much more the takes folder holds, for the box's state bar: free bytes, and at the rate of
// the recent takes how many more takes and how many seconds of recording.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "mocap/core/result.h"

namespace mocap::web {

struct TakesSpace {
  std::uint64_t free_bytes = 0;
  // free_bytes / (bytes per second of the recent takes x their mean duration): the mean size of a
  // recent take. nullopt before any take with a duration and a size.
  std::optional<std::int64_t> takes_left;
  std::optional<std::int64_t> seconds_left;  // free_bytes / bytes per second of the recent takes
};

// Free bytes for an unprivileged writer on the file system of `dir` (statvfs). Errors name it.
Result<std::uint64_t> free_bytes(const std::string& dir);
// `takes` as TakeCatalog::list() gives them (newest first); the newest `recent` with a duration
// and a size count. Pure.
TakesSpace takes_space(std::uint64_t free_bytes, const nlohmann::json& takes, int recent = 10);

}  // namespace mocap::web
