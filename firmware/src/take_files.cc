// CSV rows of a take (see take_files.h).
#include "mocap/firmware/take_files.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace mocap::firmware {
namespace {

std::string header(BodyKind body, const char* axes) {
  std::string h = "frame,t";
  for (int j = 0; j < joint_count(body); ++j) {
    const std::string name(joint_name(static_cast<Joint>(j)));
    for (const char* a = axes; *a; ++a) h += "," + name + "_" + *a;
    h += "," + name + "_c";
  }
  return h + "\n";
}

// Appends printf output to buf at `used`; false when it does not fit.
template <typename... Args>
bool append(std::span<char> buf, std::size_t& used, const char* format, Args... args) {
  if (used >= buf.size()) return false;
  // Every caller in this file passes a literal format with arguments, so the format is not data.
  const int n = std::snprintf(buf.data() + used, buf.size() - used, format, args...);
  if (n < 0 || static_cast<std::size_t>(n) >= buf.size() - used) return false;
  used += static_cast<std::size_t>(n);
  return true;
}

}  // namespace

std::string joints2d_header(BodyKind body) { return header(body, "xy"); }
std::string joints3d_header(BodyKind body) { return header(body, "xyz"); }

std::size_t format_joints2d_row(std::span<char> buf, std::int64_t frame, double t,
                                const Joints2& px, std::span<const float> confidence,
                                BodyKind body) {
  std::size_t used = 0;
  if (!append(buf, used, "%lld,%.4f", static_cast<long long>(frame), t)) return 0;
  for (int j = 0; j < joint_count(body); ++j) {
    const auto& p = px[static_cast<std::size_t>(j)];
    if (!append(buf, used, ",%.2f,%.2f,%.3f", static_cast<double>(p.x()),
                static_cast<double>(p.y()),
                static_cast<double>(confidence[static_cast<std::size_t>(j)])))
      return 0;
  }
  return append(buf, used, "%s", "\n") ? used : 0;
}

std::size_t format_joints3d_row(std::span<char> buf, std::int64_t frame, double t, const Joints3& m,
                                std::span<const float> confidence, BodyKind body) {
  std::size_t used = 0;
  if (!append(buf, used, "%lld,%.4f", static_cast<long long>(frame), t)) return 0;
  for (int j = 0; j < joint_count(body); ++j) {
    const auto& p = m[static_cast<std::size_t>(j)];
    if (!append(buf, used, ",%.6f,%.6f,%.6f,%.3f", static_cast<double>(p.x()),
                static_cast<double>(p.y()), static_cast<double>(p.z()),
                static_cast<double>(confidence[static_cast<std::size_t>(j)])))
      return 0;
  }
  return append(buf, used, "%s", "\n") ? used : 0;
}

Status Joints3CsvReader::open(const std::string& path, BodyKind body) {
  path_ = path;
  body_ = body;
  line_number_ = 1;
  error_.clear();
  in_.open(path, std::ios::binary);
  if (!in_) return Error{path + ": cannot read"};
  std::string header;
  const std::string expected = joints3d_header(body);
  if (!std::getline(in_, header) || header + "\n" != expected)
    return Error{path + ": the header does not name the " + std::string(body_name(body)) +
                 " body's joints"};
  return Ok{};
}

bool Joints3CsvReader::next(Joints3Row& row) {
  if (!std::getline(in_, line_) || in_.eof()) return false;  // the end, or a torn last line
  ++line_number_;
  const int values = 4 * joint_count(body_);
  row = Joints3Row{};
  const char* s = line_.c_str();
  char* next = nullptr;
  row.frame = std::strtoll(s, &next, 10);
  bool ok = next != s && *next == ',';
  if (ok) {
    s = next + 1;
    row.t = std::strtod(s, &next);
    ok = next != s;
  }
  for (int v = 0; ok && v < values; ++v) {
    if (*next != ',') {
      ok = false;
      break;
    }
    s = next + 1;
    const double x = std::strtod(s, &next);
    if (next == s) {
      ok = false;
      break;
    }
    if (v % 4 < 3) row.joints[static_cast<std::size_t>(v / 4)][v % 4] = static_cast<float>(x);
  }
  if (!ok || *next != '\0') {
    error_ = path_ + ": line " + std::to_string(line_number_) + ": expected " +
             std::to_string(2 + values) + " numbers";
    return false;
  }
  return true;
}

Result<std::vector<Joints3Row>> read_joints3d_csv(const std::string& path, BodyKind body) {
  Joints3CsvReader reader;
  if (auto s = reader.open(path, body); !s) return Error{s.error()};
  std::vector<Joints3Row> rows;
  Joints3Row row;
  while (reader.next(row)) rows.push_back(row);
  if (!reader.error().empty()) return Error{reader.error()};
  return rows;
}

std::int64_t count_complete_rows(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return 0;
  std::int64_t lines = 0;
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    for (std::streamsize i = 0; i < in.gcount(); ++i) lines += buffer[i] == '\n' ? 1 : 0;
    if (!in) break;
  }
  return lines > 0 ? lines - 1 : 0;  // the header
}

std::vector<MarkerRow> read_markers_csv(const std::string& path) {
  std::vector<MarkerRow> markers;
  std::ifstream in(path, std::ios::binary);
  std::string line;
  if (!std::getline(in, line)) return markers;  // header
  while (std::getline(in, line)) {
    if (in.eof()) break;  // no newline: torn
    MarkerRow m;
    char* next = nullptr;
    m.frame = std::strtoll(line.c_str(), &next, 10);
    if (next == line.c_str() || *next != ',') continue;
    m.t = std::strtod(next + 1, nullptr);
    markers.push_back(m);
  }
  return markers;
}

}  // namespace mocap::firmware
