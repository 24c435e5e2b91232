// libFuzzer target: what the box reads back at start-up after a power cut (recovery.h): a take
// folder's take.json and the CSVs of a take cut off mid-write. The input is up to four files
// separated by NUL bytes, in this order: take.json, joints3d.csv, joints2d.csv, markers.csv (a
// file not given is absent). They are written into a take folder in a scratch output folder and
// recover_takes runs over it, as at start-up. Any bytes must give a recovered take or an error
// naming the take, never a crash or an exception; a take it recovered is complete, marked
// recovered, and left alone by the next start.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "mocap/firmware/recovery.h"
#include "mocap/firmware/take_files.h"
#include "scratch_dir.h"

namespace {

namespace fs = std::filesystem;

const fs::path& output_dir() {
  static const mocap::fuzz::ScratchDir dir("mocap-recovery-fuzz");
  return dir.path();
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path take = output_dir() / "take-20240101-000000";
  std::error_code ec;
  fs::remove_all(take, ec);
  fs::create_directory(take);
  std::string_view rest(reinterpret_cast<const char*>(data), size);  // NOLINT
  const char* names[] = {mocap::firmware::kTakeJson, mocap::firmware::kJoints3dCsv,
                         mocap::firmware::kJoints2dCsv, mocap::firmware::kMarkersCsv};
  for (const char* name : names) {
    const std::size_t end = rest.find('\0');
    std::ofstream(take / name, std::ios::binary) << rest.substr(0, end);
    if (end == std::string_view::npos) break;
    rest.remove_prefix(end + 1);
  }

  const auto recovered = mocap::firmware::recover_takes(output_dir().string());
  if (recovered.size() > 1) std::abort();
  if (recovered.empty()) return 0;  // a complete take (or no take.json): left alone
  const auto& r = recovered.front();
  if (r.dir != take.string() || r.frames < 0) std::abort();
  if (!r.ok) {
    if (r.error.empty()) std::abort();
    return 0;
  }
  // Recovered: take.json says so, and the next start leaves the take alone.
  const auto doc =
      nlohmann::json::parse(read_text(take / mocap::firmware::kTakeJson), nullptr, false);
  if (doc.is_discarded() || !doc.is_object() || doc.value("complete", false) != true ||
      doc.value("recovered", false) != true)
    std::abort();
  if (!mocap::firmware::recover_takes(output_dir().string()).empty()) std::abort();
  return 0;
}
