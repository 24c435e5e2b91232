// Helpers shared by the `mocap` subcommands.
#include "cli_support.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "mocap/core/frame_geometry.h"

namespace mocap::cli {

bool read_file(const std::string& path, std::string& text, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = "cannot open " + path;
    return false;
  }
  std::ostringstream s;
  s << in.rdbuf();
  text = s.str();
  return true;
}

bool bvh_files(const std::vector<std::string>& dirs, std::vector<std::string> files,
               std::vector<std::string>& out, std::string& error) {
  out = std::move(files);
  for (const std::string& dir : dirs) {
    std::error_code ec;
    std::vector<std::string> found;
    for (const auto& entry : std::filesystem::directory_iterator(dir, ec))
      if (entry.path().extension() == ".bvh") found.push_back(entry.path().string());
    if (ec) {
      error = dir + ": " + ec.message();
      return false;
    }
    std::sort(found.begin(), found.end());
    out.insert(out.end(), found.begin(), found.end());
  }
  return true;
}

std::string resolution_help() {
  const GeometryOptions defaults;
  std::ostringstream s;
  s << "links with depth below this share of sqrt(2 L noise) count as in the plane (both bodies; "
       "default "
    << defaults.resolution_share_upper << " upper body, " << defaults.resolution_share_full
    << " full)";
  return s.str();
}

std::string default_clip() {
  std::error_code ec;
  const auto exe = std::filesystem::canonical("/proc/self/exe", ec);
  if (!ec) {
    const auto installed = exe.parent_path().parent_path() / "share/mocapbox/clips" /
                           std::filesystem::path(MOCAP_DEFAULT_CLIP).filename();
    if (std::filesystem::exists(installed, ec)) return installed.string();
  }
  return MOCAP_DEFAULT_CLIP;
}

int fail(const std::string& message) {
  std::fprintf(stderr, "mocap: %s\n", message.c_str());
  return 1;
}

bool read_map(const std::string& path, std::vector<std::pair<std::string, std::string>>& map,
              std::string& error) {
  std::string text;
  if (!read_file(path, text, error)) return false;
  const auto j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    error = path + ": expected a JSON object from model joint name to BVH joint name";
    return false;
  }
  for (const auto& [key, value] : j.items()) {
    if (!value.is_string()) {
      error = path + ": the value of \"" + key + "\" must be a string (a BVH joint name)";
      return false;
    }
    map.emplace_back(key, value.get<std::string>());
  }
  return true;
}

void print(const nlohmann::json& j, bool json) {
  if (json) {
    std::cout << j.dump(2) << "\n";
    return;
  }
  // A short human summary; --json gives everything.
  for (const char* key : {"clip", "configuration", "body", "cost", "frames", "flip_accuracy",
                          "mpjpe_mm", "pa_mpjpe_mm", "mpjve_mm", "decode_us_per_frame"})
    if (j.contains(key)) std::cout << key << ": " << j[key].dump() << "\n";
  if (j.contains("baselines"))
    for (const auto& [name, b] : j["baselines"].items())
      std::cout << "baseline " << name << ": flip_accuracy " << b["flip_accuracy"].dump()
                << ", mpjpe_mm " << b["mpjpe_mm"].dump() << "\n";
  if (!j.contains("clip"))
    for (const auto& [key, value] : j.items()) std::cout << key << ": " << value.dump() << "\n";
}

}  // namespace mocap::cli
