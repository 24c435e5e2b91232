// `mocap process VIDEO --out DIR`: the box's pipeline on a recorded video (the configured tracker,
// the pose network by default, its fixed-lag smoother, the take pipeline and the take writer,
// through the same TakeRecorder as the box), writing one take in the box's layout (take.json,
// joints2d.csv, joints3d.csv, take.bvh, review video). Frame 0 is the video's first frame. `--truth
// CSV` (from `mocap render --truth`) also scores the take's 2D joints against it (truth_eval.json
// in the take).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "cli_support.h"
#include "command.h"
#include "mocap/firmware/box_models.h"
#include "mocap/firmware/config.h"
#include "mocap/firmware/joints_sources.h"
#include "mocap/firmware/skin_joints_source.h"
#include "mocap/firmware/take_files.h"
#include "mocap/firmware/take_naming.h"
#include "mocap/firmware/take_recorder.h"
#include "mocap/firmware/take_redecode.h"
#include "mocap/platform/clock.h"
#include "mocap/platform/video_file_camera.h"
#include "truth_csv.h"

#ifndef MOCAP_VERSION
#define MOCAP_VERSION "unknown"
#endif

namespace mocap::cli {
namespace {

struct ProcessArgs {
  std::string video, out, truth, config, background, tracker;
  int threads = 0;
  bool no_video = false, second_pass = false;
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

platform::FrameView bgr_view(const cv::Mat& image) {
  platform::FrameView v;
  v.format = platform::PixelFormat::bgr24;
  v.width = image.cols;
  v.height = image.rows;
  v.planes[0] = image.data;
  v.strides[0] = static_cast<int>(image.step[0]);
  return v;
}

// The empty hall for the tracker's background: the --background picture, or else the per-pixel
// median of frames spread over the video (a dancer who moves about leaves the hall behind).
Result<cv::Mat> background(const ProcessArgs& a, const platform::VideoFileInfo& info) {
  if (!a.background.empty()) {
    cv::Mat image = cv::imread(a.background, cv::IMREAD_COLOR);
    if (image.empty()) return Error{a.background + ": cannot read the background picture"};
    if (image.cols != info.width || image.rows != info.height)
      return Error{a.background + ": the background is " + std::to_string(image.cols) + "x" +
                   std::to_string(image.rows) + ", the video " + std::to_string(info.width) + "x" +
                   std::to_string(info.height)};
    return image;
  }
  cv::VideoCapture capture(a.video);
  constexpr long kSamples = 31;
  const long step = std::max(1L, info.frames / kSamples);
  std::vector<cv::Mat> samples;
  cv::Mat frame;
  for (long f = 0; capture.read(frame) && !frame.empty(); ++f)
    if (f % step == 0 && static_cast<long>(samples.size()) < kSamples)
      samples.push_back(frame.clone());
  if (samples.empty()) return Error{a.video + ": no frame to learn the background from"};
  cv::Mat median(samples[0].size(), samples[0].type());
  std::vector<std::uint8_t> values(samples.size());
  const std::size_t bytes = median.total() * median.elemSize();
  for (std::size_t i = 0; i < bytes; ++i) {
    for (std::size_t s = 0; s < samples.size(); ++s) values[s] = samples[s].data[i];
    std::nth_element(values.begin(), values.begin() + static_cast<long>(values.size() / 2),
                     values.end());
    median.data[i] = values[values.size() / 2];
  }
  return median;
}

int run_process(const ProcessArgs& a) {
  // OpenCV's backends log every one they try on a file they cannot read; our error says it once.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  firmware::BoxConfig config;
  if (!a.config.empty()) {
    auto c = firmware::load_config(a.config);
    if (!c) return fail(c.error());
    config = *c;
  }
  std::optional<TruthFrames> truth;
  if (!a.truth.empty()) {
    auto t = load_truth_csv(a.truth);
    if (!t) return fail(t.error());
    truth = std::move(*t);
  }
  auto camera = platform::open_video_file(a.video);
  if (!camera) return fail(camera.error());
  const platform::VideoFileInfo info = (*camera)->info();
  config.camera.width = info.width;
  config.camera.height = info.height;
  config.camera.fps = static_cast<int>(std::lround(info.fps));
  if (a.no_video) config.take.review_video = false;

  if (!a.tracker.empty()) {
    if (a.tracker != "network" && a.tracker != "skin")
      return fail("--tracker: network or skin, not '" + a.tracker + "'");
    config.tracker =
        a.tracker == "skin" ? firmware::TrackerKind::skin : firmware::TrackerKind::network;
  }
  if (a.threads > 0) config.keypoints.threads = a.threads;
  auto models = firmware::load_box_models(config);
  if (!models) return fail(models.error());
  auto source = firmware::make_joints_source(config, **models);
  if (!source) return fail(source.error());
  if (auto* skin = dynamic_cast<firmware::SkinJointsSource*>(source->get())) {
    auto hall = background(a, info);
    if (!hall) return fail(hall.error());
    if (auto s = skin->learn_background(bgr_view(*hall)); !s) return fail(s.error());
  } else if (!a.background.empty()) {
    std::fprintf(
        stderr, "mocap process: --background is the skin tracker's; the pose network needs none\n");
  }

  firmware::WriterOptions wo;
  wo.width = info.width;
  wo.height = info.height;
  wo.lockstep = true;  // offline: waiting for the disk is fine, losing rows is not
  wo.video_slots = config.take.review_video ? 6 + (*source)->delay() : 0;
  firmware::TakeWriter writer(wo);
  firmware::TakeRecorder recorder(config, (*models)->unary_costs, (*source)->delay(), writer);

  firmware::TakeInfo take;
  take.software_version = std::string("mocap process ") + MOCAP_VERSION;
  take.start_unix_ms = firmware::unix_now_ms();
  take.frame_rate = info.fps;
  take.camera = (*camera)->name();
  take.joints_source = (*source)->name();
  take.pose_prior = (*models)->prior_path;
  nlohmann::json doc = firmware::take_start_doc(config, take);
  doc["source_video"] = a.video;
  const std::string dir = firmware::unique_take_dir(a.out, take.start_unix_ms);
  recorder.begin(dir, std::move(doc));

  firmware::TrackedFrame tracked;
  platform::FrameView frame;
  const long total = info.frames;
  while ((*camera)->next_frame(frame, 0) == platform::FrameWait::frame) {
    const std::int64_t k = recorder.add_frame(frame, platform::seconds(frame.timestamp_ns), false);
    if ((*source)->locate(frame, tracked)) recorder.add_joints(tracked);
    (*camera)->release(frame);
    if ((k + 1) % 10 == 0) progress(static_cast<long>(k + 1), total);
    if (writer.disk_failed()) break;
  }
  const long frames = static_cast<long>(recorder.frames());
  const std::string video_error = (*camera)->at_end() ? "" : (*camera)->error();
  recorder.finish(source->get(),
                  {{"stop_reason", video_error.empty() ? "end_of_video" : "video_error"},
                   {"dropped_frames", 0},
                   {"frames_seen", frames}});
  progress(frames, std::max(total, frames));
  if (::isatty(STDERR_FILENO)) std::fputc('\n', stderr);
  writer.wait_idle();
  if (writer.disk_failed()) return fail(dir + ": " + writer.disk_error());
  if (!writer.last_close_error().empty()) return fail(writer.last_close_error());
  if (frames == 0) return fail(a.video + ": no frame could be decoded");
  if (!video_error.empty()) return fail(video_error + " (the frames before it are in " + dir + ")");
  if (truth) {
    auto score = compare_joints2d(dir + "/" + firmware::kJoints2dCsv, *truth, config.body);
    if (!score) return fail(score.error());
    (*score)["truth"] = a.truth;
    std::ofstream(dir + "/truth_eval.json") << score->dump(2) << "\n";
    std::fprintf(stderr,
                 "mocap process: 2D joints against %s: %.1f px mean, %.1f px p95 (%ld frames)\n",
                 a.truth.c_str(), (*score)["error_px_mean"].get<double>(),
                 (*score)["error_px_p95"].get<double>(), (*score)["frames"].get<long>());
  }
  if (a.second_pass && recorder.calibration().calibrated) {
    std::fprintf(stderr, "mocap process: the take is calibrated: no second pass needed\n");
  } else if (a.second_pass) {
    auto r = firmware::redecode_take(dir, {(*models)->prior_path});
    if (!r) return fail(r.error() + " (the first pass is in " + dir + ")");
    std::fprintf(stderr, "mocap process: second pass: %ld frames decoded again\n",
                 static_cast<long>(r->frames));
  }
  std::printf("%s\n", dir.c_str());
  return 0;
}

}  // namespace

Command add_process_command(CLI::App& app) {
  auto a = std::make_shared<ProcessArgs>();
  CLI::App* process = app.add_subcommand(
      "process",
      "Run the box's pipeline (tracker, decoder) on a recorded video and write a take "
      "(take.json, CSVs, BVH)");
  process->add_option("video", a->video, "Video file (any format OpenCV reads)")->required();
  process->add_option("--out", a->out, "Folder to write the take folder into")->required();
  process->add_option("--tracker", a->tracker,
                      "network (the pose network, the default) or skin (the paper's skin-colour "
                      "tracker); overrides the config's `tracker`");
  process->add_option("--threads", a->threads,
                      "The pose network's threads (default: the config's keypoints.threads, 0 = "
                      "one per core, at most 4)");
  process->add_option("--background", a->background,
                      "With --tracker skin: picture of the empty hall (e.g. `mocap render "
                      "--empty-hall`); default: the per-pixel median of frames across the video");
  process->add_option("--truth", a->truth,
                      "True 2D joints per frame (`mocap render --truth`): writes truth_eval.json");
  process->add_option("--config", a->config,
                      "Box config file (body, decoder, calibration, take options)");
  process->add_flag("--no-video", a->no_video, "Do not write the review video");
  process->add_flag("--second-pass", a->second_pass,
                    "If the video does not start with the calibration pose: decode the take again "
                    "with the link lengths known from frame 0 (as `mocap redecode`)");
  return {process, [a] { return run_process(*a); }};
}

}  // namespace mocap::cli
