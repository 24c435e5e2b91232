// Truth CSVs and the 2D error of a take against one (see truth_csv.h).
#include "truth_csv.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace mocap::cli {
namespace {

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> v;
  std::stringstream s(line);
  for (std::string c; std::getline(s, c, ',');) v.push_back(c);
  return v;
}

int column(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  return it == header.end() ? -1 : static_cast<int>(it - header.begin());
}

}  // namespace

Result<TruthFrames> load_truth_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Error{path + ": cannot read the truth CSV"};
  std::string line;
  if (!std::getline(in, line)) return Error{path + ": empty truth CSV"};
  const auto header = cells(line);
  std::array<int, kJointCount> col{};
  for (int j = 0; j < kJointCount; ++j)
    col[static_cast<std::size_t>(j)] =
        column(header, std::string(joint_name(static_cast<Joint>(j))) + "_u");
  if (col[0] < 0) return Error{path + ": no head_u column: not a `mocap render --truth` CSV"};
  TruthFrames t;
  t.body = col[index(Joint::left_hip)] >= 0 ? BodyKind::full : BodyKind::upper;
  for (int row = 2; std::getline(in, line); ++row) {
    const auto v = cells(line);
    Joints2 f{};
    for (int j = 0; j < joint_count(t.body); ++j) {
      const int c = col[static_cast<std::size_t>(j)];
      if (c < 0 || c + 1 >= static_cast<int>(v.size()))
        return Error{path + ": line " + std::to_string(row) + ": too few columns"};
      f[static_cast<std::size_t>(j)] = {
          std::strtof(v[static_cast<std::size_t>(c)].c_str(), nullptr),
          std::strtof(v[static_cast<std::size_t>(c) + 1].c_str(), nullptr)};
    }
    t.joints.push_back(f);
  }
  return t;
}

Result<nlohmann::json> compare_joints2d(const std::string& joints2d_csv, const TruthFrames& truth,
                                        BodyKind body) {
  std::ifstream in(joints2d_csv);
  std::string line;
  if (!in || !std::getline(in, line)) return Error{joints2d_csv + ": cannot read"};
  const auto header = cells(line);
  const int joints = std::min(joint_count(body), joint_count(truth.body));
  std::vector<double> errors;
  double worst_frame = 0;
  long frames = 0;
  while (std::getline(in, line)) {
    const auto v = cells(line);
    if (v.empty()) continue;
    const long frame = std::strtol(v[0].c_str(), nullptr, 10);
    if (frame < 0 || frame >= static_cast<long>(truth.joints.size())) continue;
    double sum = 0;
    for (int j = 0; j < joints; ++j) {
      const std::string name(joint_name(static_cast<Joint>(j)));
      const int cx = column(header, name + "_x");
      if (cx < 0 || cx + 1 >= static_cast<int>(v.size()))
        return Error{joints2d_csv + ": no " + name + "_x column"};
      const Eigen::Vector2f p(std::strtof(v[static_cast<std::size_t>(cx)].c_str(), nullptr),
                              std::strtof(v[static_cast<std::size_t>(cx) + 1].c_str(), nullptr));
      const double e =
          (p - truth.joints[static_cast<std::size_t>(frame)][static_cast<std::size_t>(j)]).norm();
      errors.push_back(e);
      sum += e;
    }
    worst_frame = std::max(worst_frame, sum / joints);
    ++frames;
  }
  if (errors.empty()) return Error{joints2d_csv + ": no rows to compare"};
  double mean = 0;
  for (double e : errors) mean += e;
  mean /= static_cast<double>(errors.size());
  std::nth_element(errors.begin(), errors.begin() + static_cast<long>(errors.size() * 95 / 100),
                   errors.end());
  return nlohmann::json{{"frames", frames},
                        {"error_px_mean", mean},
                        {"error_px_p95", errors[errors.size() * 95 / 100]},
                        {"error_px_max_frame_mean", worst_frame}};
}

}  // namespace mocap::cli
