// The box on the simulated platform (see sim_box.h).
#include "mocap/firmware/sim_box.h"

#include <csignal>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <sstream>

#include "mocap/firmware/box_models.h"
#include "mocap/firmware/box_web.h"
#include "mocap/firmware/joints_sources.h"
#include "mocap/firmware/recovery.h"
#include "mocap/firmware/skin_joints_source.h"
#include "mocap/firmware/truth_joints_source.h"
#include "mocap/platform/debounce.h"
#include "mocap/platform/scenario_camera.h"
#include "mocap/platform/sim_gpio.h"

namespace mocap::firmware {

MemoryUse memory_use() {
  MemoryUse m;
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) m.rss_kb = std::stol(line.substr(6));
    if (line.rfind("VmHWM:", 0) == 0) m.peak_rss_kb = std::stol(line.substr(6));
  }
  return m;
}

namespace {

// Hands each frame's truth to a test, then the frame to the real source.
class TruthTap final : public JointsSource {
 public:
  TruthTap(JointsSource& inner, const platform::ScenarioCamera& camera,
           std::function<void(const platform::FrameView&, const platform::SimTruth&)> tap)
      : inner_(inner), camera_(camera), tap_(std::move(tap)) {}
  bool locate(const platform::FrameView& frame, TrackedFrame& out) override {
    tap_(frame, camera_.truth(frame.slot));
    return inner_.locate(frame, out);
  }
  bool flush(TrackedFrame& out) override { return inner_.flush(out); }
  int delay() const override { return inner_.delay(); }
  const char* name() const override { return inner_.name(); }

 private:
  JointsSource& inner_;
  const platform::ScenarioCamera& camera_;
  std::function<void(const platform::FrameView&, const platform::SimTruth&)> tap_;
};

}  // namespace

int run_sim_box(BoxConfig config, const SimRunOptions& options) {
  auto scenario = load_scenario(options.scenario_path);
  if (!scenario) {
    std::fprintf(stderr, "mocapbox: %s\n", scenario.error().c_str());
    return 1;
  }
  std::string bvh_text;
  {
    std::ifstream in(scenario->bvh_path, std::ios::binary);
    if (!in) {
      std::fprintf(stderr, "mocapbox: %s: bvh: cannot read %s\n", options.scenario_path.c_str(),
                   scenario->bvh_path.c_str());
      return 1;
    }
    std::ostringstream s;
    s << in.rdbuf();
    bvh_text = s.str();
  }
  if (!options.out_dir.empty()) config.output_dir = options.out_dir;

  for (const auto& r : recover_takes(config.output_dir)) std::printf("%s\n", describe(r).c_str());

  // The web server, as on the board; its lines go where the box's go.
  BoxControl own_control;
  BoxControl& control = options.control ? *options.control : own_control;
  std::mutex web_log_mutex;
  const LogLine web_log = [&options, &web_log_mutex](const std::string& line) {
    const std::lock_guard lock(web_log_mutex);
    if (options.hooks.log) {
      options.hooks.log((line + "\n").c_str());
    } else {
      std::printf("%s\n", line.c_str());
      std::fflush(stdout);
    }
  };
  const std::unique_ptr<BoxWeb> web = BoxWeb::start(config, control, web_log);

  platform::DancerMotionOptions dancer_options;
  dancer_options.fps = config.camera.fps;
  dancer_options.calibration_s = config.calibration.seconds + 0.2;
  dancer_options.map = scenario->map;
  auto dancer = platform::DancerMotion::from_bvh(bvh_text, dancer_options);
  if (!dancer) {
    std::fprintf(stderr, "mocapbox: %s: %s\n", scenario->bvh_path.c_str(), dancer.error().c_str());
    return 1;
  }
  // The dancer takes the calibration pose at every RECORD press (as debounced by the box), unless
  // the scenario says not to.
  std::vector<platform::ButtonEdge> script;
  for (const auto& e : scenario->events)
    script.push_back({e.button, e.press, platform::to_ns(e.t)});
  {
    std::vector<platform::ButtonEdge> sorted = script;
    std::stable_sort(sorted.begin(), sorted.end(),
                     [](const auto& a, const auto& b) { return a.t_ns < b.t_ns; });
    platform::Debouncer record(platform::to_ns(config.gpio.debounce_ms * 1e-3));
    std::vector<std::int64_t> presses;
    for (const auto& e : sorted)
      if (e.button == platform::Button::record)
        if (auto c = record.on_edge(e.pressed, e.t_ns); c && c->pressed) presses.push_back(c->t_ns);
    if (scenario->calibration_pose) dancer->set_calibration_times(std::move(presses));
  }

  platform::ScenarioCameraFaults camera_faults;
  std::vector<std::int64_t> disk_full_at, kill_at;
  for (const auto& f : scenario->faults) {
    const std::int64_t t = platform::to_ns(f.t);
    switch (f.kind) {
      case FaultKind::camera_stall:
        camera_faults.stalls.push_back({t, platform::to_ns(f.seconds)});
        break;
      case FaultKind::camera_loss:
        if (camera_faults.loss_ns < 0 || t < camera_faults.loss_ns) {  // the first one counts
          camera_faults.loss_ns = t;
          camera_faults.loss_duration_ns = f.seconds > 0 ? platform::to_ns(f.seconds) : -1;
        }
        break;
      case FaultKind::drop_frames: camera_faults.drops.push_back({t, f.count}); break;
      case FaultKind::disk_full: disk_full_at.push_back(t); break;
      case FaultKind::kill: kill_at.push_back(t); break;
    }
  }

  platform::SimClock clock;
  platform::ScenarioCameraOptions camera_options;
  camera_options.fps = config.camera.fps;
  camera_options.width = config.camera.width;
  camera_options.height = config.camera.height;
  camera_options.yuv420 = scenario->yuv420;
  camera_options.seed = scenario->seed;
  // On the truth joints the picture is only seen in the review video.
  camera_options.draw_dancer = !scenario->truth_joints || config.take.review_video;
  auto camera_made =
      platform::ScenarioCamera::create(clock, *dancer, camera_options, camera_faults);
  if (!camera_made) {
    std::fprintf(stderr, "mocapbox: %s\n", camera_made.error().c_str());
    return 1;
  }
  platform::ScenarioCamera& camera = **camera_made;
  const std::int64_t start_ns = clock.now_ns();
  platform::SimGpio gpio(clock, script, 1 << 16, [&](const platform::LedChange& c) {
    std::printf("[%9.3f] LED %s %s\n", platform::seconds(c.t_ns - start_ns),
                std::string(platform::led_name(c.led)).c_str(), c.on ? "on" : "off");
    std::fflush(stdout);
  });
  // As on the board: a data file that fails to load leaves the box in FAULT (the scenario runs on).
  std::string setup_error;
  auto models = load_box_models(config, /*with_tracker=*/!scenario->truth_joints);
  std::unique_ptr<JointsSource> joints;
  if (!models) {
    setup_error = models.error();
  } else if (scenario->truth_joints) {
    joints = std::make_unique<TruthJointsSource>(camera, scenario->truth_noise_px, scenario->seed);
  } else if (auto made = make_joints_source(config, **models); !made) {
    setup_error = made.error();
  } else {
    joints = std::move(*made);
    // As a box does at start-up: the skin tracker learns the empty hall, before the dancer steps
    // in.
    if (auto* skin = dynamic_cast<SkinJointsSource*>(joints.get())) {
      auto empty = camera.empty_hall();
      if (!empty) {
        std::fprintf(stderr, "mocapbox: %s\n", empty.error().c_str());
        return 1;
      }
      if (auto s = skin->learn_background(*empty); !s) {
        std::fprintf(stderr, "mocapbox: %s\n", s.error().c_str());
        return 1;
      }
    }
  }

  BoxHooks hooks = options.hooks;
  // In real time the writer runs on its own, as on the board.
  hooks.lockstep = !scenario->realtime;
  const std::int64_t end_ns = platform::to_ns(scenario->duration);
  hooks.done = [end_ns](std::int64_t now) { return now >= end_ns; };
  Box* box_ptr = nullptr;
  std::size_t next_disk = 0;
  std::sort(disk_full_at.begin(), disk_full_at.end());
  const std::int64_t kill_ns =
      kill_at.empty() ? -1 : *std::min_element(kill_at.begin(), kill_at.end());
  std::int64_t next_memory_ns = 60 * platform::kNsPerSecond;  // after start-up and a first take
  const bool report_memory = options.report_memory;
  hooks.on_tick = [&](std::int64_t now) {
    while (next_disk < disk_full_at.size() && disk_full_at[next_disk] <= now) {
      std::printf("[%9.3f] fault: disk full\n", platform::seconds(now - start_ns));
      box_ptr->writer().inject_disk_full();
      ++next_disk;
    }
    if (kill_ns >= 0 && now >= kill_ns) {
      std::printf("[%9.3f] fault: kill (SIGKILL, as a power cut)\n",
                  platform::seconds(now - start_ns));
      std::fflush(stdout);
      std::raise(SIGKILL);
    }
    if (report_memory && now >= next_memory_ns) {
      const MemoryUse m = memory_use();
      std::printf("[%9.3f] memory: rss %ld kB, peak rss %ld kB\n",
                  platform::seconds(now - start_ns), m.rss_kb, m.peak_rss_kb);
      std::fflush(stdout);
      next_memory_ns = now + 600 * platform::kNsPerSecond;
    }
  };

  BoxDevices devices;
  devices.camera = &camera;
  if (scenario->camera_connected_at > 0) {  // the box starts without it and looks again
    const std::int64_t connected_ns = platform::to_ns(scenario->camera_connected_at);
    const std::string missing = "camera: no camera found (simulated: not yet connected)";
    devices.camera = nullptr;
    devices.camera_error = missing;
    devices.find_camera = [&camera, &clock, connected_ns, missing]() -> Result<platform::Camera*> {
      if (clock.now_ns() < connected_ns) return Error{missing};
      return static_cast<platform::Camera*>(&camera);
    };
    hooks.wait_without_camera = [&clock](std::int64_t ns) {
      clock.advance_to(clock.now_ns() + ns);
    };
  }
  devices.gpio = &gpio;
  devices.clock = &clock;
  devices.control = &control;
  devices.setup_error = setup_error;
  if (!setup_error.empty())  // nothing paces the loop but simulated time
    hooks.wait_without_camera = [&clock](std::int64_t ns) {
      clock.advance_to(clock.now_ns() + ns);
    };
  std::unique_ptr<TruthTap> tap;
  if (options.on_camera_frame && joints)
    tap = std::make_unique<TruthTap>(*joints, camera, options.on_camera_frame);
  devices.joints = tap ? static_cast<JointsSource*>(tap.get()) : joints.get();
  if (models) {
    devices.unary_costs = (*models)->unary_costs;
    devices.prior_path = (*models)->prior_path;
  }
  Box box(config, devices, hooks);
  box_ptr = &box;
  if (options.before_run) options.before_run(box);
  if (scenario->realtime) clock.pace_with_steady_clock();
  const int status = box.run();
  if (report_memory) {
    const MemoryUse m = memory_use();
    std::printf("[%9.3f] memory: rss %ld kB, peak rss %ld kB (end)\n",
                platform::seconds(clock.now_ns() - start_ns), m.rss_kb, m.peak_rss_kb);
  }
  std::fflush(stdout);
  return status;
}

}  // namespace mocap::firmware
