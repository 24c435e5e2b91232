// A simulated rehearsal for `mocapbox --platform sim --scenario FILE`: the dancer's clip, how long
// it runs, the button presses and the faults, all at times in seconds from the box's start.
//   {"bvh": PATH, "map": PATH (optional), "duration": seconds,
//    "events": [{"t": s, "button": "record"|"mark", "action": "press"|"release"}],
//    "faults": [{"t": s, "kind": "camera_stall", "seconds": s} |
//               {"t": s, "kind": "camera_loss", "seconds": s (optional; none: for good)} |
//               {"t": s, "kind": "drop_frames", "count": n} | {"t": s, "kind": "disk_full"} |
//               {"t": s, "kind": "kill"}],
//    "truth_noise_px": px (optional, default 1), "seed": n (optional),
//    "pixel_format": "bgr"|"yuv420" (optional, default bgr: what the simulated camera delivers),
//    "joints": "tracker"|"truth" (optional, default tracker; truth: the camera's true 2D joints
//    plus truth_noise_px noise, for tests that need exact joints),
//    "calibration_pose": true|false (optional, default true: the dancer takes the calibration
//    pose at every RECORD press; false: dances straight on),
//    "camera_connected_at": s (optional, default 0: there at start-up; later, the box starts
//    without a camera, as one that boots before its camera is ready),
//    "realtime": true|false (optional, default false: as fast as the host can; true: at the
//    wall clock's pace, frames at the camera's rate, the writer on its own as on the board, so
//    that a browser or a load test acts on a live box)}
// Paths are relative to the scenario file.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "mocap/core/result.h"
#include "mocap/platform/gpio.h"

namespace mocap::firmware {

enum class FaultKind : std::uint8_t { camera_stall, camera_loss, drop_frames, disk_full, kill };

struct ScenarioEvent {
  double t = 0;
  platform::Button button = platform::Button::record;
  bool press = true;
};

struct ScenarioFault {
  double t = 0;
  FaultKind kind = FaultKind::kill;
  double seconds = 0;  // camera_stall; camera_loss (-1: for good)
  int count = 0;       // drop_frames
};

struct Scenario {
  std::string bvh_path;                                  // resolved against the scenario's folder
  std::vector<std::pair<std::string, std::string>> map;  // model joint -> BVH joint
  double duration = 0;
  std::vector<ScenarioEvent> events;
  std::vector<ScenarioFault> faults;
  double truth_noise_px = 1.0;
  std::uint64_t seed = 1;
  bool yuv420 = false;
  bool truth_joints = false;  // "joints": "truth": the camera's true joints instead of the tracker
  bool calibration_pose = true;    // the dancer takes the calibration pose at each RECORD press
  double camera_connected_at = 0;  // seconds; > 0: no camera at start-up until then
  bool realtime = false;           // simulated time follows the wall clock
};

// Parses the scenario text; `path` names it in errors and anchors relative paths. Reads the map
// file if there is one. Unknown keys and bad values are refused by name ("events[2].button").
Result<Scenario> parse_scenario(const std::string& text, const std::string& path);
Result<Scenario> load_scenario(const std::string& path);

}  // namespace mocap::firmware
