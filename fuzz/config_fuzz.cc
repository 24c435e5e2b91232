// libFuzzer target: the box's config file (/etc/mocapbox/mocapbox.conf, `mocapbox --config`),
// parsed by parse_config as the box parses it at start-up. Bad text must give an error that names
// the file, never a crash or an exception; a config it accepts must have its values inside the
// ranges parse_config checks, and config_to_json of it (what take.json records) must parse back
// to the same config.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "mocap/firmware/config.h"

namespace {

// The checks of parse_config that a caller relies on (the tracker's even frame size, distinct
// GPIO lines); a value outside them that parsed is a bug.
bool in_ranges(const mocap::firmware::BoxConfig& c) {
  return !c.output_dir.empty() && c.camera.width >= 64 && c.camera.width <= 4096 &&
         c.camera.height >= 48 && c.camera.height <= 4096 &&
         (c.camera.fps == 30 || c.camera.fps == 60) && c.camera.buffers >= 2 &&
         c.camera.buffers <= 32 && !c.gpio.chip.empty() && c.decoder.lag >= 1 &&
         c.decoder.lag <= 120 && c.take.flush_interval_s >= 0.05 &&
         c.take.flush_interval_s <= 1.0 && c.gpio.record_line != c.gpio.mark_line;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);  // NOLINT
  const auto config = mocap::firmware::parse_config(text, "fuzz.conf");
  if (!config.ok()) {
    if (config.error().rfind("fuzz.conf: ", 0) != 0) std::abort();  // errors name the file
    return 0;
  }
  if (!in_ranges(*config)) std::abort();
  const std::string recorded = mocap::firmware::config_to_json(*config).dump();
  const auto again = mocap::firmware::parse_config(recorded, "recorded");
  if (!again.ok() || mocap::firmware::config_to_json(*again).dump() != recorded) std::abort();
  return 0;
}
