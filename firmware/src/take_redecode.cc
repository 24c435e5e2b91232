// A closed take decoded again with the first pass's final link lengths (see take_redecode.h).
#include "mocap/firmware/take_redecode.h"

#include <fstream>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "mocap/firmware/box_models.h"
#include "mocap/firmware/take_files.h"
#include "mocap/firmware/take_finalize.h"
#include "mocap/firmware/take_pipeline.h"
#include "mocap/firmware/take_recorder.h"

namespace mocap::firmware {
namespace {

Result<nlohmann::json> read_take_json(const std::string& dir) {
  const std::string path = dir + "/" + kTakeJson;
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot read (not a take folder?)"};
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json doc = nlohmann::json::parse(text.str(), nullptr, false);
  if (!doc.is_object()) return Error{path + ": not a JSON object"};
  if (!doc.value("complete", false))
    return Error{path +
                 ": the take is not closed (the box closes a take cut short by a power "
                 "cut when it next starts)"};
  return doc;
}

Status write_joints3d(const std::string& dir, BodyKind body, const std::vector<Joints2Row>& rows2,
                      const std::vector<Pose3Row>& rows3) {
  AtomicFile out(dir, kJoints3dCsv, nullptr);
  out.write(joints3d_header(body));
  std::vector<char> line(4096);
  for (const Pose3Row& r : rows3) {
    const double t = r.frame < static_cast<std::int64_t>(rows2.size())
                         ? rows2[static_cast<std::size_t>(r.frame)].t
                         : 0.0;
    const std::size_t n = format_joints3d_row(line, r.frame, t, r.joints_m, r.confidence, body);
    out.write(line.data(), n);
  }
  return out.commit();
}

Result<RedecodeReport> redecode(const std::string& dir, const RedecodeOptions& options) {
  auto doc = read_take_json(dir);
  if (!doc) return Error{doc.error()};
  const std::string where = dir + "/" + kTakeJson;
  if (!doc->contains("config")) return Error{where + ": no \"config\""};
  auto config = parse_config((*doc)["config"].dump(), where + " config");
  if (!config) return Error{config.error()};
  const nlohmann::json calibration = doc->value("calibration", nlohmann::json::object());
  if (calibration.is_object() && calibration.value("calibrated", false))
    return Error{dir +
                 ": the take was calibrated: its link lengths were known from frame 0, so "
                 "a second pass has nothing to add"};

  if (!options.prior.empty()) config->prior = options.prior;
  auto models = load_box_models(*config, /*with_tracker=*/false);
  if (!models) return Error{models.error()};

  auto rows = read_joints2d_rows(dir, config->body);
  if (!rows) return Error{rows.error()};
  if (rows->empty()) return Error{dir + "/" + kJoints2dCsv + ": no frames"};

  PipelineOptions po = pipeline_options(*config, (*models)->unary_costs);
  po.calibrate = false;
  TakePipeline pipeline(po);
  pipeline.begin_take();
  decode_joints2d_rows(pipeline, *rows);  // the first pass, for its final lengths
  RedecodeReport report;
  report.body = config->body;
  report.lengths = pipeline.lengths();
  pipeline.begin_take(report.lengths);
  const std::vector<Pose3Row> rows3 = decode_joints2d_rows(pipeline, *rows);
  report.frames = static_cast<std::int64_t>(rows3.size());

  if (auto s = write_joints3d(dir, config->body, *rows, rows3); !s) return Error{s.error()};
  nlohmann::json lengths_px;
  for (int l = 0; l < link_count(config->body); ++l)
    lengths_px[link_name(l)] = report.lengths.px[static_cast<std::size_t>(l)];
  (*doc)["second_pass"] = {{"link_lengths_px", lengths_px},
                           {"frames_3d", report.frames},
                           {"pose_prior", (*models)->prior_path}};
  if (auto s = finalize_take(dir, std::move(*doc), nullptr); !s) return Error{s.error()};
  return report;
}

}  // namespace

Result<std::vector<Joints2Row>> read_joints2d_rows(const std::string& dir, BodyKind body) {
  const std::string path = dir + "/" + kJoints2dCsv;
  auto rows = read_joints2d_csv(path, body);
  if (!rows) return Error{rows.error()};
  for (std::size_t f = 0; f < rows->size(); ++f)
    if ((*rows)[f].frame != static_cast<std::int64_t>(f))
      return Error{path + ": row " + std::to_string(f + 1) + " is frame " +
                   std::to_string((*rows)[f].frame) + ", not " + std::to_string(f)};
  return rows;
}

std::vector<Pose3Row> decode_joints2d_rows(TakePipeline& pipeline,
                                           const std::vector<Joints2Row>& rows) {
  std::vector<Pose3Row> out, chunk(static_cast<std::size_t>(pipeline.max_rows_per_push()));
  TrackedFrame frame;
  for (const Joints2Row& r : rows) {
    frame.joints = r.joints;
    frame.confidence = r.confidence;
    const int n = pipeline.push(frame, chunk);
    out.insert(out.end(), chunk.begin(), chunk.begin() + n);
  }
  int n = 0;
  do {
    n = pipeline.finish(chunk);
    out.insert(out.end(), chunk.begin(), chunk.begin() + n);
  } while (n == static_cast<int>(chunk.size()));
  return out;
}

Result<RedecodeReport> redecode_take(const std::string& dir, const RedecodeOptions& options) {
  // take.json comes from disk: a field of the wrong type is an error, not a crash.
  try {
    return redecode(dir, options);
  } catch (const nlohmann::json::exception& e) {
    return Error{dir + "/" + kTakeJson + ": " + e.what()};
  }
}

}  // namespace mocap::firmware
