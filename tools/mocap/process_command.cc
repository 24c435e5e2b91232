// `mocap process VIDEO --out DIR`: the box's per-frame pipeline on a recorded video, writing one
// take in the box's layout (take.json, joints2d.csv, joints3d.csv, take.bvh, review video).
//
// The 2D joints come from the tracker once it lands (the tracking issue); until then `--truth`
// reads them from the truth CSV that `mocap render --truth` writes beside a rendered video.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.h"
#include "command.h"
#include "mocap/firmware/box.h"
#include "mocap/firmware/config.h"
#include "mocap/firmware/take_pipeline.h"
#include "mocap/firmware/take_writer.h"
#include "mocap/platform/video_file_camera.h"

namespace mocap::cli {
namespace {

struct ProcessArgs {
  std::string video, out, truth, config;
  bool no_video = false;
};

// 2D joints per frame from a `mocap render --truth` CSV (a stand-in for the tracker).
class CsvTruthSource final : public firmware::JointsSource {
 public:
  static Result<CsvTruthSource> load(const std::string& path) {
    std::ifstream in(path);
    if (!in) return Error{path + ": cannot read the truth CSV"};
    std::string line;
    if (!std::getline(in, line)) return Error{path + ": empty truth CSV"};
    CsvTruthSource s;
    // Columns: frame,sequence,time_s,repeated, then <joint>_u,<joint>_v,<joint>_visible.
    std::vector<std::string> names;
    std::stringstream header(line);
    for (std::string cell; std::getline(header, cell, ',');) names.push_back(cell);
    for (int j = 0; j < kJointCount; ++j) {
      const std::string u = std::string(joint_name(static_cast<Joint>(j))) + "_u";
      for (std::size_t c = 0; c < names.size(); ++c)
        if (names[c] == u) s.column_[static_cast<std::size_t>(j)] = static_cast<int>(c);
    }
    if (s.column_[0] < 0)
      return Error{path + ": no head_u column: not a `mocap render --truth` CSV"};
    s.body_ = s.column_[static_cast<std::size_t>(index(Joint::left_hip))] >= 0 ? BodyKind::full
                                                                               : BodyKind::upper;
    int row = 1;
    while (std::getline(in, line)) {
      ++row;
      std::vector<double> v;
      std::stringstream cells(line);
      for (std::string cell; std::getline(cells, cell, ',');)
        v.push_back(std::strtod(cell.c_str(), nullptr));
      Frame f;
      for (int j = 0; j < joint_count(s.body_); ++j) {
        const int c = s.column_[static_cast<std::size_t>(j)];
        if (c < 0 || c + 2 >= static_cast<int>(v.size()))
          return Error{path + ": line " + std::to_string(row) + ": too few columns"};
        f.joints[static_cast<std::size_t>(j)] =
            Eigen::Vector2f(static_cast<float>(v[static_cast<std::size_t>(c)]),
                            static_cast<float>(v[static_cast<std::size_t>(c) + 1]));
        f.confidence[static_cast<std::size_t>(j)] =
            v[static_cast<std::size_t>(c) + 2] > 0.5 ? 1.0f : 0.5f;
      }
      s.frames_.push_back(f);
    }
    return s;
  }

  void locate(const platform::FrameView& frame, firmware::TrackedFrame& out) override {
    out.evidence.clear();
    out.found = frame.sequence >= 0 && frame.sequence < static_cast<std::int64_t>(frames_.size());
    if (!out.found) return;
    const Frame& f = frames_[static_cast<std::size_t>(frame.sequence)];
    out.joints = f.joints;
    out.confidence = f.confidence;
  }
  const char* name() const override { return "truth CSV (stand-in until the tracker lands)"; }
  BodyKind body() const { return body_; }
  std::size_t frames() const { return frames_.size(); }

 private:
  struct Frame {
    Joints2 joints{};
    std::array<float, kJointCount> confidence{};
  };
  std::array<int, kJointCount> column_ = [] {
    std::array<int, kJointCount> c{};
    c.fill(-1);
    return c;
  }();
  BodyKind body_ = BodyKind::upper;
  std::vector<Frame> frames_;
};

void progress(long done, long total) {
  if (!::isatty(STDERR_FILENO)) return;
  constexpr int kWidth = 40;
  const double share =
      total > 0 ? std::min(1.0, static_cast<double>(done) / static_cast<double>(total)) : 0.0;
  const int filled = static_cast<int>(share * kWidth);
  std::fprintf(stderr, "\r[%.*s%*s] %3d%% frame %ld/%ld", filled,
               "########################################", kWidth - filled, "",
               static_cast<int>(share * 100), done, total);
  std::fflush(stderr);
}

int run_process(const ProcessArgs& a) {
  firmware::BoxConfig config;
  if (!a.config.empty()) {
    auto c = firmware::load_config(a.config);
    if (!c) return fail(c.error());
    config = *c;
  }
  if (a.truth.empty())
    return fail(
        "no tracker in this build yet (it comes with the tracking issue): give --truth CSV "
        "(from `mocap render --truth`) to run the pipeline on a rendered video");
  auto source = CsvTruthSource::load(a.truth);
  if (!source) return fail(source.error());
  auto camera = platform::open_video_file(a.video);
  if (!camera) return fail(camera.error());
  const platform::VideoFileInfo info = (*camera)->info();

  config.body = source->body();
  config.camera.width = info.width;
  config.camera.height = info.height;
  config.camera.fps = static_cast<int>(std::lround(info.fps));
  if (a.no_video) config.take.review_video = false;

  firmware::PipelineOptions po;
  po.body = config.body;
  po.fps = info.fps;
  po.lag = config.decoder.lag;
  po.cost = config.decoder.cost;
  po.noise_px = config.decoder.noise_px;
  po.calibrate = config.calibration.enabled;
  po.calibration_s = config.calibration.seconds;
  po.dancer_height_m = config.dancer_height_m;
  po.default_metres_per_pixel = config.metres_per_pixel;
  po.width = info.width;
  po.height = info.height;
  firmware::TakePipeline pipeline(po);
  firmware::WriterOptions wo;
  wo.width = info.width;
  wo.height = info.height;
  wo.lockstep = true;  // offline: waiting for the disk is fine, losing rows is not
  wo.video_slots = config.take.review_video ? 4 : 0;
  firmware::TakeWriter writer(wo);

  const auto now_ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                          std::chrono::system_clock::now().time_since_epoch())
                          .count();
  const std::string dir = a.out + "/" + firmware::take_folder_name(now_ms);
  firmware::TakeStart start;
  start.dir = dir;
  start.body = config.body;
  start.fps = info.fps;
  start.review_video = config.take.review_video;
  start.doc = {{"software_version", "mocap process"},
               {"start_time", firmware::take_folder_name(now_ms).substr(5)},
               {"source_video", a.video},
               {"frame_rate", info.fps},
               {"resolution", {info.width, info.height}},
               {"camera", (*camera)->name()},
               {"joints_source", source->name()},
               {"body", std::string(body_name(config.body))},
               {"units",
                {{"joints2d", "px, u right, v down"},
                 {"joints3d", "m, x right, y up, z toward the camera"}}},
               {"config", firmware::config_to_json(config)},
               {"calibration", {{"calibrated", false}, {"pending", true}}}};
  writer.open(std::move(start));
  pipeline.begin_take();

  std::vector<firmware::Pose3Row> rows(static_cast<std::size_t>(pipeline.max_rows_per_push()));
  std::vector<double> times;
  bool calibration_sent = false;
  auto emit = [&](int n) {
    for (int i = 0; i < n; ++i) {
      const auto& r = rows[static_cast<std::size_t>(i)];
      writer.push_joints3d(r.frame, times[static_cast<std::size_t>(r.frame)], r.joints_m,
                           r.confidence);
    }
    if (!calibration_sent && pipeline.calibration_decided()) {
      calibration_sent = true;
      const auto& c = pipeline.calibration();
      nlohmann::json j = {{"calibrated", c.calibrated},
                          {"pose_frames", c.pose_frames},
                          {"window_frames", c.window_frames},
                          {"metres_per_pixel", pipeline.metres_per_pixel()}};
      if (c.calibrated) {
        for (int l = 0; l < link_count(config.body); ++l)
          j["link_lengths_m"][link_name(l)] =
              c.lengths.px[static_cast<std::size_t>(l)] * pipeline.metres_per_pixel();
      }
      writer.set_calibration(std::move(j));
    }
  };

  firmware::TrackedFrame tracked;
  platform::FrameView frame;
  std::int64_t k = 0;
  double last_flush = 0;
  const long total = info.frames > 0 ? info.frames : static_cast<long>(source->frames());
  while ((*camera)->next_frame(frame, 0) == platform::FrameWait::frame) {
    source->locate(frame, tracked);
    const double t = static_cast<double>(frame.timestamp_ns) * 1e-9;
    times.push_back(t);
    writer.push_joints2d(k, t, tracked.joints, tracked.confidence);
    emit(pipeline.push(tracked, rows));
    if (config.take.review_video) writer.push_video(frame, tracked.joints, tracked.found, t, false);
    (*camera)->release(frame);
    if (t - last_flush >= config.take.flush_interval_s) {
      writer.flush();
      last_flush = t;
    }
    if (++k % 10 == 0) progress(static_cast<long>(k), total);
    if (writer.disk_failed()) break;
  }
  int n = 0;
  do {
    n = pipeline.finish(rows);
    emit(n);
  } while (n == static_cast<int>(rows.size()));
  progress(static_cast<long>(k), total);
  if (::isatty(STDERR_FILENO)) std::fputc('\n', stderr);
  const std::string video_error = (*camera)->at_end() ? "" : (*camera)->error();
  writer.close({{"stop_reason", video_error.empty() ? "end_of_video" : "video_error"},
                {"dropped_frames", 0}});
  writer.wait_idle();
  if (writer.disk_failed()) return fail(dir + ": " + writer.disk_error());
  if (!writer.last_close_error().empty()) return fail(writer.last_close_error());
  if (!video_error.empty()) return fail(video_error + " (the frames before it are in " + dir + ")");
  std::printf("%s\n", dir.c_str());
  return 0;
}

}  // namespace

Command add_process_command(CLI::App& app) {
  auto a = std::make_shared<ProcessArgs>();
  CLI::App* process = app.add_subcommand(
      "process",
      "Run the box's pipeline on a recorded video and write a take (take.json, CSVs, BVH)");
  process->add_option("video", a->video, "Video file (any format OpenCV reads)")->required();
  process->add_option("--out", a->out, "Folder to write the take folder into")->required();
  process->add_option("--truth", a->truth,
                      "2D joints per frame from `mocap render --truth` (a stand-in until the "
                      "tracker lands)");
  process->add_option("--config", a->config,
                      "Box config file (decoder, calibration, take options)");
  process->add_flag("--no-video", a->no_video, "Do not write the review video");
  return {process, [a] { return run_process(*a); }};
}

}  // namespace mocap::cli
