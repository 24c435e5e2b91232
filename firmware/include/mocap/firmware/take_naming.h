// Take folder names and start times, shared by the box and `mocap process`: a take's folder is
// named by its start time in UTC, take-YYYYMMDD-HHMMSS, with -2, -3, ... when two takes start in
// the same second.
#pragma once

#include <cstdint>
#include <string>

namespace mocap::firmware {

// take-YYYYMMDD-HHMMSS for a start time in ms since the epoch (UTC).
std::string take_folder_name(std::int64_t unix_ms);
// The folder under `output_dir` for a take starting at `unix_ms`: the first of take_folder_name,
// then -2, -3, ... that does not exist yet and is not `taken` (a take not yet on disk).
std::string unique_take_dir(const std::string& output_dir, std::int64_t unix_ms,
                            const std::string& taken = "");
// ISO 8601 UTC with milliseconds: 2026-01-02T03:04:05.678Z.
std::string iso_time(std::int64_t unix_ms);
// The system clock now, ms since the epoch.
std::int64_t unix_now_ms();

}  // namespace mocap::firmware
