// Recovery of cut-off takes (see recovery.h).
#include "mocap/firmware/recovery.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "mocap/firmware/take_files.h"
#include "mocap/firmware/take_finalize.h"

namespace mocap::firmware {

std::vector<RecoveredTake> recover_takes(const std::string& output_dir) {
  std::vector<RecoveredTake> out;
  std::error_code ec;
  if (!std::filesystem::is_directory(output_dir, ec)) return out;
  std::vector<std::filesystem::path> dirs;
  for (const auto& entry : std::filesystem::directory_iterator(output_dir, ec))
    if (entry.is_directory() && entry.path().filename().string().rfind("take-", 0) == 0)
      dirs.push_back(entry.path());
  std::sort(dirs.begin(), dirs.end());
  for (const auto& dir : dirs) {
    const auto json_path = dir / kTakeJson;
    std::ifstream in(json_path, std::ios::binary);
    if (!in) continue;  // not one of ours, or never started: leave it
    std::ostringstream s;
    s << in.rdbuf();
    auto doc = nlohmann::json::parse(s.str(), nullptr, false);
    if (doc.is_discarded() || !doc.is_object()) {
      // take.json is replaced atomically, so this is not ours either: never touch it.
      out.push_back({dir.string(), false, json_path.string() + ": not a take.json", 0});
      continue;
    }
    const auto complete = doc.find("complete");
    if (complete != doc.end() && !complete->is_boolean()) {  // ours is true or false: not ours
      out.push_back(
          {dir.string(), false, json_path.string() + ": \"complete\" is not true or false", 0});
      continue;
    }
    if (complete != doc.end() && complete->get<bool>()) continue;
    doc["recovered"] = true;
    if (!doc.contains("stop_reason")) doc["stop_reason"] = "power_loss";
    RecoveredTake r;
    r.dir = dir.string();
    const Status status = finalize_take(r.dir, doc, nullptr);
    r.ok = status.ok();
    if (!r.ok) r.error = status.error();
    r.frames = count_complete_rows((dir / kJoints2dCsv).string());
    out.push_back(r);
  }
  return out;
}

}  // namespace mocap::firmware
