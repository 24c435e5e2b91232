// libFuzzer target: a scenario file (`mocapbox --platform sim --scenario FILE`), parsed by
// parse_scenario. The input is the scenario's JSON; if it holds a NUL byte, what follows it is the
// map file `map.json` beside the scenario (a scenario's "map": "map.json" reads it), written to a
// scratch folder. Bad text must give an error that names a file, never a crash or an exception;
// a scenario it accepts must hold what the simulated box relies on (a duration > 0, times >= 0, a
// stall's seconds > 0, a frame drop's count >= 1).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "mocap/firmware/scenario.h"
#include "scratch_dir.h"

namespace {

const std::filesystem::path& scratch() {
  static const mocap::fuzz::ScratchDir dir("mocap-scenario-fuzz");
  return dir.path();
}

bool holds_promises(const mocap::firmware::Scenario& s) {
  if (!(s.duration > 0) || !(s.truth_noise_px >= 0)) return false;
  for (const auto& e : s.events)
    if (!(e.t >= 0)) return false;
  for (const auto& f : s.faults) {
    if (!(f.t >= 0)) return false;
    if (f.kind == mocap::firmware::FaultKind::camera_stall && !(f.seconds > 0)) return false;
    if (f.kind == mocap::firmware::FaultKind::drop_frames && f.count < 1) return false;
  }
  return !s.bvh_path.empty();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);  // NOLINT
  const std::size_t nul = input.find('\0');
  const auto map_path = scratch() / "map.json";
  std::error_code ec;
  if (nul == std::string::npos) {
    std::filesystem::remove(map_path, ec);
  } else {
    std::ofstream(map_path, std::ios::binary | std::ios::trunc) << input.substr(nul + 1);
  }
  const std::string path = (scratch() / "scenario.json").string();
  const auto scenario = mocap::firmware::parse_scenario(input.substr(0, nul), path);
  if (!scenario.ok()) {
    // Errors name a file: the scenario, or the map file it names (which may be anywhere).
    if (scenario.error().find(": ") == std::string::npos) std::abort();
    return 0;
  }
  if (!holds_promises(*scenario)) std::abort();
  return 0;
}
