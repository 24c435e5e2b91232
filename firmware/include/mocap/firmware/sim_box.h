// `mocapbox --platform sim`: the whole box on the host, on a scenario (scenario.h). Builds the
// simulated dancer, camera (with the scenario's camera faults) and buttons (the scenario's
// presses), runs the box's frame loop in simulated time, and injects disk_full and kill.
#pragma once

#include <functional>
#include <string>

#include "mocap/firmware/box.h"
#include "mocap/firmware/box_control.h"
#include "mocap/firmware/config.h"
#include "mocap/firmware/scenario.h"
#include "mocap/platform/scenario_camera.h"

namespace mocap::firmware {

struct SimRunOptions {
  std::string scenario_path;
  std::string out_dir;         // overrides config.output_dir
  bool report_memory = false;  // prints peak RSS now and then (simulated minutes)
  // Called with the box before it runs (tests: allocation counting).
  std::function<void(Box&)> before_run;
  BoxHooks hooks;  // after_frame / log, for tests (log is called from the web server's threads too)
  // Tests: the box's web side (presses, its state) here, instead of the sim box's own. The web
  // server (config.web) is started on it either way.
  BoxControl* control = nullptr;
  // Tests: every camera frame with its truth, before the joints source sees it.
  std::function<void(const platform::FrameView&, const platform::SimTruth&)> on_camera_frame;
};

// Runs the scenario. Returns the exit status (0 when the scenario ends); errors in the scenario
// or its clip are printed and give 1. Recovers cut-off takes in the output folder first, then
// starts the web server when config.web.enabled (box_web.h; it prints "web: http://ADDR:PORT/").
int run_sim_box(BoxConfig config, const SimRunOptions& options);

// Peak and current resident set size of this process, kB (from /proc/self/status).
struct MemoryUse {
  long rss_kb = 0;
  long peak_rss_kb = 0;
};
MemoryUse memory_use();

}  // namespace mocap::firmware
