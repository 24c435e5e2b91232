// mocapbox: the capture box. On the board: libcamera, libgpiod, the steady clock. On the host:
// `--platform sim --scenario FILE --out DIR` runs a simulated rehearsal. Both start the web server
// for phones (config web.*, box_web.h); `--first-boot-password` only turns the SD card's clear
// password file into the password file (the unit runs it as root before the box).
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "mocap/firmware/box.h"
#include "mocap/firmware/box_models.h"
#include "mocap/firmware/box_web.h"
#include "mocap/firmware/config.h"
#include "mocap/firmware/joints_sources.h"
#include "mocap/firmware/recovery.h"
#include "mocap/firmware/sim_box.h"
#include "mocap/platform/clock.h"
#include "mocap/platform/gpiod_gpio.h"
#include "mocap/platform/libcamera_camera.h"

namespace {

void on_signal(int) { mocap::firmware::Box::request_stop(); }

void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
}

int fail(const std::string& message) {
  std::fprintf(stderr, "mocapbox: %s\n", message.c_str());
  return 1;
}

void log_line(const std::string& line) {
  std::printf("%s\n", line.c_str());
  std::fflush(stdout);
}

int run_board(const mocap::firmware::BoxConfig& config) {
  using namespace mocap;
  // Which builds the box runs with: on a Pi 5, Debian's libcamera (no PiSP pipeline) finds no
  // camera where Raspberry Pi OS's does (docs/BOX.md).
  std::printf("libcamera %s, libgpiod %s\n", platform::libcamera_build_version().c_str(),
              platform::gpiod_library_version().c_str());
  for (const auto& r : firmware::recover_takes(config.output_dir))
    std::printf("%s\n", firmware::describe(r).c_str());
  // Before the models load: a phone sees the box starting. Whatever stops the server, the box
  // records.
  firmware::BoxControl control;
  const auto web = firmware::BoxWeb::start(config, control, log_line);
  platform::GpiodOptions go;
  go.chip = config.gpio.chip;
  go.record_line = static_cast<unsigned>(config.gpio.record_line);
  go.mark_line = static_cast<unsigned>(config.gpio.mark_line);
  go.ready_led_line = static_cast<unsigned>(config.gpio.ready_led_line);
  go.rec_led_line = static_cast<unsigned>(config.gpio.rec_led_line);
  go.fault_led_line = static_cast<unsigned>(config.gpio.fault_led_line);
  go.buttons_active_low = config.gpio.buttons_active_low;
  auto gpio = platform::open_gpiod(go);
  if (!gpio) return fail(gpio.error());

  platform::LibcameraOptions co;
  co.camera_id = config.camera.id;
  co.width = config.camera.width;
  co.height = config.camera.height;
  co.fps = config.camera.fps;
  co.buffer_count = config.camera.buffers;
  co.rotate_180 = config.camera.rotate_180;
  auto camera = platform::open_libcamera(co);

  // The joints source (the pose network by default; the skin tracker learns its background from
  // the box's first frame, the empty hall at start-up). A data file that fails to load leaves
  // the box in FAULT, recording nothing, with the reason in its log.
  std::string setup_error;
  std::unique_ptr<firmware::JointsSource> joints;
  auto models = firmware::load_box_models(config);
  if (!models) {
    setup_error = models.error();
  } else if (auto made = firmware::make_joints_source(config, **models); !made) {
    setup_error = made.error();
  } else {
    joints = std::move(*made);
  }

  platform::SteadyClock clock;
  firmware::BoxDevices devices;
  devices.camera = camera ? camera->get() : nullptr;
  devices.camera_error = camera ? "" : camera.error();
  // No camera yet (the service may start before the camera is probed, or the cable is seated
  // after power-on): the box looks again every camera.retry_interval_s.
  std::unique_ptr<platform::Camera> late_camera;
  if (!camera)
    devices.find_camera = [&late_camera, co]() -> Result<platform::Camera*> {
      late_camera.reset();  // libcamera allows one camera manager at a time
      auto found = platform::open_libcamera(co);
      if (!found) return Error{found.error()};
      late_camera = std::move(*found);
      return late_camera.get();
    };
  devices.gpio = gpio->get();
  devices.clock = &clock;
  devices.control = &control;
  devices.joints = joints.get();
  devices.setup_error = setup_error;
  if (models) {
    devices.unary_costs = (*models)->unary_costs;
    devices.prior_path = (*models)->prior_path;
  }
  if (!camera) std::fprintf(stderr, "mocapbox: %s\n", camera.error().c_str());
  firmware::Box box(config, devices, {});
  return box.run();
}

}  // namespace

// What throws out of here is a bug, not an input error (those are Results): std::terminate's
// message and a non-zero exit are the right end for it.
// NOLINTNEXTLINE(bugprone-exception-escape)
int main(int argc, char** argv) {
  CLI::App app{"mocapbox: the motion-capture box"};
  std::string config_path;
  std::string platform_name = "board";
  std::string scenario_path;
  std::string out_dir;
  bool report_memory = false;
  bool first_boot_password = false;
  app.add_option("--config", config_path, "Config file (JSON)")
      ->default_str(mocap::firmware::kDefaultConfigPath);
  app.add_option("--platform", platform_name, "board (camera, GPIO) or sim (host simulation)")
      ->check(CLI::IsMember({"board", "sim"}));
  app.add_option("--scenario", scenario_path, "Scenario file (JSON), with --platform sim");
  app.add_option("--out", out_dir, "Folder for takes (overrides the config's output_dir)");
  app.add_flag(
      "--report-memory", report_memory,
      "Print resident memory at 1 (simulated) minute, every 10 minutes after, and at the end");
  app.add_flag("--first-boot-password", first_boot_password,
               "Only hash web.first_boot_password_file into web.password_file if it is there "
               "(then remove it), and exit: the unit runs this as root before the box");
  CLI11_PARSE(app, argc, argv);

  mocap::firmware::BoxConfig config;
  std::error_code ec;
  if (!config_path.empty()) {
    auto loaded = mocap::firmware::load_config(config_path);
    if (!loaded) return fail(loaded.error());
    config = *loaded;
  } else if (std::filesystem::exists(mocap::firmware::kDefaultConfigPath, ec)) {
    auto loaded = mocap::firmware::load_config(mocap::firmware::kDefaultConfigPath);
    if (!loaded) return fail(loaded.error());
    config = *loaded;
  } else {
    std::fprintf(stderr, "mocapbox: no %s: using the built-in defaults\n",
                 mocap::firmware::kDefaultConfigPath);
  }
  if (!out_dir.empty()) config.output_dir = out_dir;
  if (first_boot_password) {  // never fails the unit's start: the box records without a password
    mocap::firmware::settle_first_boot_password(config.web, log_line);
    return 0;
  }
  install_signal_handlers();

  if (platform_name == "sim") {
    if (scenario_path.empty()) return fail("--platform sim needs --scenario FILE");
    mocap::firmware::SimRunOptions options;
    options.scenario_path = scenario_path;
    options.out_dir = out_dir;
    options.report_memory = report_memory;
    return mocap::firmware::run_sim_box(config, options);
  }
  if (!scenario_path.empty()) return fail("--scenario needs --platform sim");
  return run_board(config);
}
