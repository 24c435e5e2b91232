// A take on disk: one folder per take under the output folder, named by its start time
// (take-YYYYMMDD-HHMMSS[-N], UTC), holding:
//   take.json     what the take is (start, rates, resolution, software, config, calibration,
//                 frames, fps, dropped frames, markers, recovered)
//   joints2d.csv  frame,t, then per model joint x,y (px, u right, v down) and a confidence c
//   joints3d.csv  frame,t, then per model joint x,y,z (m, x right, y up, z toward the camera), c
//   markers.csv   frame,t of every MARK (streamed, so a recovered take keeps its markers)
//   take.bvh      the skeleton with the take's link lengths and per-frame rotations (m, Y up)
//   review.avi    the frames with the stick figure (MJPG), when enabled
// Rows are streamed and flushed at least once a second.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <span>
#include <string>
#include <vector>

#include "mocap/core/body_model.h"
#include "mocap/core/result.h"

namespace mocap::firmware {

inline constexpr const char* kTakeJson = "take.json";
inline constexpr const char* kJoints2dCsv = "joints2d.csv";
inline constexpr const char* kJoints3dCsv = "joints3d.csv";
inline constexpr const char* kMarkersCsv = "markers.csv";
inline constexpr const char* kTakeBvh = "take.bvh";
inline constexpr const char* kReviewVideo = "review.avi";
inline constexpr const char* kReserveFile = ".reserve";  // space kept back for closing a take

// Header lines (with the newline).
std::string joints2d_header(BodyKind body);
std::string joints3d_header(BodyKind body);
inline constexpr const char* kMarkersHeader = "frame,t\n";

// One CSV row into `buf` (with the newline); returns its length, or 0 if it does not fit.
// Allocates nothing.
std::size_t format_joints2d_row(std::span<char> buf, std::int64_t frame, double t,
                                const Joints2& px, std::span<const float> confidence,
                                BodyKind body);
std::size_t format_joints3d_row(std::span<char> buf, std::int64_t frame, double t, const Joints3& m,
                                std::span<const float> confidence, BodyKind body);

struct Joints3Row {
  std::int64_t frame = 0;
  double t = 0;
  Joints3 joints{};
};
struct Joints2Row {
  std::int64_t frame = 0;
  double t = 0;
  Joints2 joints{};
  std::array<float, kJointCount> confidence{};
};

// Reads a take's joints CSV one row at a time (constant memory, for hour-long takes).
class JointsCsvReader {
 public:
  const std::string& error() const { return error_; }

 protected:
  // Errors: missing file, a header other than `header`.
  Status open_csv(const std::string& path, BodyKind body, const std::string& header, int axes);
  // The next complete row into frame_, t_ and values_ (per joint its axes, then c); false at the
  // end, at a torn last line (a power cut leaves one), or at a bad row (error() names its line).
  bool next_values();

  std::int64_t frame_ = 0;
  double t_ = 0;
  std::array<double, 4 * kJointCount> values_{};
  BodyKind body_ = BodyKind::full;
  int axes_ = 3;

 private:
  std::ifstream in_;
  std::string path_, line_, error_;
  int line_number_ = 1;
};

class Joints3CsvReader : public JointsCsvReader {
 public:
  Status open(const std::string& path, BodyKind body);
  bool next(Joints3Row& row);
};

class Joints2CsvReader : public JointsCsvReader {
 public:
  Status open(const std::string& path, BodyKind body);
  bool next(Joints2Row& row);
};

// The complete rows of a joints3d.csv (a torn last line, as a power cut leaves it, is skipped).
// Errors: missing file, wrong header, a bad complete row (its line number named).
Result<std::vector<Joints3Row>> read_joints3d_csv(const std::string& path, BodyKind body);
Result<std::vector<Joints2Row>> read_joints2d_csv(const std::string& path, BodyKind body);
// Complete data rows of a CSV file (lines ending in a newline, after the header); 0 if missing.
std::int64_t count_complete_rows(const std::string& path);

struct MarkerRow {
  std::int64_t frame = 0;
  double t = 0;
};
std::vector<MarkerRow> read_markers_csv(const std::string& path);

}  // namespace mocap::firmware
