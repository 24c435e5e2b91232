// Google Benchmark: the box's whole per-frame work at 640x480, 30 fps, as the frame loop does it
// while recording: joints from the frame, the take's 2D row, the decoder (full body, lag 10), the
// 3D rows, the review-video copy (first arg 1), and the hand-off to the writer thread, which writes
// a real take to a temp folder meanwhile. Rendering the simulated frame is the camera's job and is
// not timed (manual time). 900 frames = a 30 s take starting with the calibration pose. Counters:
// frame_us_mean (the same as the reported time), frame_us_worst (the slowest frame, the calibration
// decision included, where the window's 30 frames reach the decoder at once),
// frame_us_worst_after_calibration, and budget_share (mean / 33.3 ms). Second arg 1: the take
// follows the body's scale from the feet (decoder.follow_floor; its scale counters).
//
// The joints source is the simulated camera's truth until the tracker lands; then the tracker
// belongs in this loop.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <benchmark/benchmark.h>

#include "mocap/firmware/take_pipeline.h"
#include "mocap/firmware/take_writer.h"
#include "mocap/firmware/truth_joints_source.h"
#include "mocap/platform/scenario_camera.h"

namespace {

using namespace mocap;

void BM_BoxFramePipeline(benchmark::State& state) {
  const bool video = state.range(0) != 0;
  const bool follow_floor = state.range(1) != 0;
  std::ifstream in(MOCAP_BENCH_CLIP);
  std::stringstream text;
  text << in.rdbuf();
  auto dancer = platform::DancerMotion::from_bvh(text.str(), {});
  if (!dancer) {
    state.SkipWithError(dancer.error().c_str());
    return;
  }
  dancer->set_calibration_times({0});
  platform::SimClock clock;
  auto camera = platform::ScenarioCamera::create(clock, *dancer, {}, {});
  if (!camera) {
    state.SkipWithError(camera.error().c_str());
    return;
  }
  (void)(*camera)->start();
  firmware::TruthJointsSource source(**camera, 1.0, 1);
  firmware::PipelineOptions po;
  po.follow_floor = follow_floor;
  firmware::TakePipeline pipeline(po);
  firmware::WriterOptions wo;
  wo.video_slots = video ? 6 : 0;
  firmware::TakeWriter writer(wo);
  const auto dir = std::filesystem::temp_directory_path() / "mocapbox-bench-take";
  std::filesystem::remove_all(dir);
  firmware::TakeStart start;
  start.dir = dir.string();
  start.review_video = video;
  start.doc = {{"body", "full"}, {"frame_rate", 30}};
  writer.open(start);
  pipeline.begin_take();
  std::vector<firmware::Pose3Row> rows(static_cast<std::size_t>(pipeline.max_rows_per_push()));
  std::vector<double> times(4096);
  firmware::TrackedFrame tracked;
  platform::FrameView frame;
  double sum_us = 0, worst_us = 0, worst_after_us = 0;
  std::int64_t k = 0;
  for (auto _ : state) {
    if ((*camera)->next_frame(frame, platform::kNsPerSecond) != platform::FrameWait::frame) {
      state.SkipWithError("the sim camera stopped");
      break;
    }
    const auto t0 = std::chrono::steady_clock::now();
    source.locate(frame, tracked);
    const double t = platform::seconds(frame.timestamp_ns);
    times[static_cast<std::size_t>(k) % times.size()] = t;
    writer.push_joints2d(k, t, tracked.joints, tracked.confidence);
    const int n = pipeline.push(tracked, rows);
    for (int i = 0; i < n; ++i)
      writer.push_joints3d(
          rows[static_cast<std::size_t>(i)].frame,
          times[static_cast<std::size_t>(rows[static_cast<std::size_t>(i)].frame) % times.size()],
          rows[static_cast<std::size_t>(i)].joints_m, rows[static_cast<std::size_t>(i)].confidence);
    if (video) writer.push_video(frame, tracked.joints, tracked.found, t, false);
    if (k % 15 == 14) writer.flush();
    const double us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    state.SetIterationTime(us * 1e-6);
    (*camera)->release(frame);
    sum_us += us;
    worst_us = std::max(worst_us, us);
    if (pipeline.calibration_decided() && k > 31) worst_after_us = std::max(worst_after_us, us);
    ++k;
  }
  writer.close({{"stop_reason", "benchmark"}});
  writer.wait_idle();
  const double mean = k > 0 ? sum_us / static_cast<double>(k) : 0;
  state.counters["frame_us_mean"] = mean;
  state.counters["frame_us_worst"] = worst_us;
  state.counters["frame_us_worst_after_calibration"] = worst_after_us;
  state.counters["budget_share"] = mean / (1e6 / 30.0);
  state.counters["writer_overruns"] = static_cast<double>(writer.stats().ring_overruns);
  state.counters["video_frames_dropped"] = static_cast<double>(writer.stats().video_dropped);
  state.counters["follows_scale"] = pipeline.follows_scale() ? 1 : 0;
  state.counters["last_body_scale"] = pipeline.body_scale();
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_BoxFramePipeline)
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({0, 1})
    ->Iterations(900)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

}  // namespace
