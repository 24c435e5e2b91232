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

Status JointsCsvReader::open_csv(const std::string& path, BodyKind body, const std::string& header,
                                 int axes) {
  path_ = path;
  body_ = body;
  axes_ = axes;
  line_number_ = 1;
  error_.clear();
  in_.open(path, std::ios::binary);
  if (!in_) return Error{path + ": cannot read"};
  std::string line;
  if (!std::getline(in_, line) || line + "\n" != header)
    return Error{path + ": the header does not name the " + std::string(body_name(body)) +
                 " body's joints"};
  return Ok{};
}

bool JointsCsvReader::next_values() {
  if (!std::getline(in_, line_) || in_.eof()) return false;  // the end, or a torn last line
  ++line_number_;
  const int values = (axes_ + 1) * joint_count(body_);
  const char* s = line_.c_str();
  char* next = nullptr;
  frame_ = std::strtoll(s, &next, 10);
  bool ok = next != s && *next == ',';
  if (ok) {
    s = next + 1;
    t_ = std::strtod(s, &next);
    ok = next != s;
  }
  for (int v = 0; ok && v < values; ++v) {
    if (*next != ',') {
      ok = false;
      break;
    }
    s = next + 1;
    values_[static_cast<std::size_t>(v)] = std::strtod(s, &next);
    ok = next != s;
  }
  if (!ok || *next != '\0') {
    error_ = path_ + ": line " + std::to_string(line_number_) + ": expected " +
             std::to_string(2 + values) + " numbers";
    return false;
  }
  return true;
}

Status Joints3CsvReader::open(const std::string& path, BodyKind body) {
  return open_csv(path, body, joints3d_header(body), 3);
}

bool Joints3CsvReader::next(Joints3Row& row) {
  if (!next_values()) return false;
  row.frame = frame_;
  row.t = t_;
  row.joints.fill(Eigen::Vector3f::Zero());
  for (int j = 0; j < joint_count(body_); ++j)
    for (int a = 0; a < 3; ++a)
      row.joints[static_cast<std::size_t>(j)][a] =
          static_cast<float>(values_[static_cast<std::size_t>(4 * j + a)]);
  return true;
}

Status Joints2CsvReader::open(const std::string& path, BodyKind body) {
  return open_csv(path, body, joints2d_header(body), 2);
}

bool Joints2CsvReader::next(Joints2Row& row) {
  if (!next_values()) return false;
  row.frame = frame_;
  row.t = t_;
  row.joints.fill(Eigen::Vector2f::Zero());
  row.confidence.fill(0.0f);
  for (int j = 0; j < joint_count(body_); ++j) {
    const auto at = [&](int v) {
      return static_cast<float>(values_[static_cast<std::size_t>(3 * j + v)]);
    };
    row.joints[static_cast<std::size_t>(j)] = {at(0), at(1)};
    row.confidence[static_cast<std::size_t>(j)] = at(2);
  }
  return true;
}

namespace {
template <typename Reader, typename Row>
Result<std::vector<Row>> read_all(const std::string& path, BodyKind body) {
  Reader reader;
  if (auto s = reader.open(path, body); !s) return Error{s.error()};
  std::vector<Row> rows;
  Row row;
  while (reader.next(row)) rows.push_back(row);
  if (!reader.error().empty()) return Error{reader.error()};
  return rows;
}
}  // namespace

Result<std::vector<Joints3Row>> read_joints3d_csv(const std::string& path, BodyKind body) {
  return read_all<Joints3CsvReader, Joints3Row>(path, body);
}

Result<std::vector<Joints2Row>> read_joints2d_csv(const std::string& path, BodyKind body) {
  return read_all<Joints2CsvReader, Joints2Row>(path, body);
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
