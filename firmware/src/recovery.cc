// Recovery of cut-off takes (see recovery.h).
#include "mocap/firmware/recovery.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "mocap/firmware/box_models.h"
#include "mocap/firmware/config.h"
#include "mocap/firmware/take_files.h"
#include "mocap/firmware/take_finalize.h"
#include "mocap/firmware/take_recorder.h"
#include "mocap/firmware/take_redecode.h"

namespace mocap::firmware {
namespace {

// The first `lines` lines of the file (each with its newline), or fewer if it has fewer.
std::string first_lines(const std::filesystem::path& path, std::int64_t lines) {
  std::ifstream in(path, std::ios::binary);
  std::string out, line;
  for (std::int64_t i = 0; i < lines && std::getline(in, line) && !in.eof(); ++i)
    out += line + "\n";
  return out;
}

// The 3D rows of the frames after joints3d.csv's last whole row (RecoveredTake); how many.
Result<long long> decode_missing_3d_rows(const std::filesystem::path& dir,
                                         const nlohmann::json& doc) {
  if (!doc.contains("config")) return Error{"take.json has no \"config\""};
  auto config = parse_config(doc["config"].dump(), "take.json config");
  if (!config) return Error{config.error()};
  const std::filesystem::path csv = dir / kJoints3dCsv;
  const std::int64_t have = count_complete_rows(csv.string());
  auto rows = read_joints2d_rows(dir.string(), config->body);
  if (!rows) return Error{rows.error()};
  if (static_cast<std::int64_t>(rows->size()) <= have) return 0;
  // Rows the box wrote lie in or near the image; others are not from a tracker.
  const float bound =
      16.0f * static_cast<float>(std::max(config->camera.width, config->camera.height));
  for (const Joints2Row& r : *rows)
    for (const auto& p : r.joints)
      if (!(p.cwiseAbs().maxCoeff() <= bound))
        return Error{"joints2d.csv: frame " + std::to_string(r.frame) +
                     ": a point far outside the image"};
  auto models = load_box_models(*config, /*with_tracker=*/false);
  if (!models) return Error{models.error()};
  TakePipeline pipeline(pipeline_options(*config, (*models)->unary_costs));
  pipeline.begin_take();
  const std::vector<Pose3Row> decoded = decode_joints2d_rows(pipeline, *rows);

  // The header and the whole rows as they are, then the new rows, through a temporary file.
  std::string kept = first_lines(csv, have + 1);
  if (kept.empty()) kept = joints3d_header(config->body);
  AtomicFile out(dir.string(), kJoints3dCsv, nullptr);
  out.write(kept);
  std::vector<char> line(4096);
  long long added = 0;
  for (const Pose3Row& r : decoded) {
    if (r.frame < have || r.frame >= static_cast<std::int64_t>(rows->size())) continue;
    const double t = (*rows)[static_cast<std::size_t>(r.frame)].t;
    out.write(line.data(),
              format_joints3d_row(line, r.frame, t, r.joints_m, r.confidence, config->body));
    ++added;
  }
  if (auto s = out.commit(); !s) return Error{s.error()};
  return added;
}

RecoveredTake not_recovered(const std::filesystem::path& dir, std::string why) {
  RecoveredTake r;
  r.dir = dir.string();
  r.error = std::move(why);
  return r;
}

}  // namespace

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
      out.push_back(not_recovered(dir, json_path.string() + ": not a take.json"));
      continue;
    }
    const auto complete = doc.find("complete");
    if (complete != doc.end() && !complete->is_boolean()) {  // ours is true or false: not ours
      out.push_back(not_recovered(dir, json_path.string() + ": \"complete\" is not true or false"));
      continue;
    }
    if (complete != doc.end() && complete->get<bool>()) continue;
    doc["recovered"] = true;
    if (!doc.contains("stop_reason")) doc["stop_reason"] = "power_loss";
    RecoveredTake r;
    r.dir = dir.string();
    // A take.json from disk: a field of the wrong type is a reason, not a crash.
    try {
      auto decoded = decode_missing_3d_rows(dir, doc);
      if (decoded)
        r.frames_3d_decoded = *decoded;
      else
        r.not_decoded = decoded.error();
    } catch (const nlohmann::json::exception& e) {
      r.not_decoded = std::string("take.json: ") + e.what();
    }
    const Status status = finalize_take(r.dir, doc, nullptr);
    r.ok = status.ok();
    if (!r.ok) r.error = status.error();
    r.frames = count_complete_rows((dir / kJoints2dCsv).string());
    out.push_back(r);
  }
  return out;
}

std::string describe(const RecoveredTake& take) {
  if (!take.ok) return "could not recover " + take.dir + ": " + take.error;
  std::string s = "recovered take " + take.dir + " (" + std::to_string(take.frames) + " frames, " +
                  std::to_string(take.frames_3d_decoded) + " decoded now)";
  if (!take.not_decoded.empty()) s += "; the last frames' 3D not decoded: " + take.not_decoded;
  return s;
}

}  // namespace mocap::firmware
