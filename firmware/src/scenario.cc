// Scenario files (see scenario.h).
#include "mocap/firmware/scenario.h"

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

namespace mocap::firmware {
namespace {

using nlohmann::json;

bool read_text(const std::string& path, std::string& text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  text = s.str();
  return true;
}

// Checks that `object` has only `allowed` keys; returns the first other one.
std::string unknown_key(const json& object, const std::set<std::string>& allowed) {
  for (const auto& [key, value] : object.items())
    if (!allowed.count(key)) return key;
  return "";
}

// The string at `key`, or "" when it is missing or not a string (json::value would throw).
std::string string_at(const json& object, const char* key) {
  const auto it = object.find(key);
  return it != object.end() && it->is_string() ? it->get<std::string>() : "";
}

Result<double> time_of(const json& item, const std::string& where) {
  if (!item.contains("t") || !item["t"].is_number() || item["t"].get<double>() < 0)
    return Error{where + ".t: must be a time in seconds >= 0"};
  return item["t"].get<double>();
}

}  // namespace

Result<Scenario> parse_scenario(const std::string& text, const std::string& path) {
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return Error{path + ": expected a JSON object"};
  if (const auto k = unknown_key(
          j, {"bvh", "map", "duration", "events", "faults", "truth_noise_px", "seed",
              "pixel_format", "joints", "calibration_pose", "camera_connected_at", "realtime"});
      !k.empty())
    return Error{path + ": unknown key \"" + k + "\""};
  const auto dir = std::filesystem::path(path).parent_path();
  Scenario s;
  if (!j.contains("bvh") || !j["bvh"].is_string())
    return Error{path + ": bvh: must be the path of a BVH clip"};
  s.bvh_path = (dir / j["bvh"].get<std::string>()).string();
  if (j.contains("map")) {
    if (!j["map"].is_string()) return Error{path + ": map: must be the path of a JSON map file"};
    const std::string map_path = (dir / j["map"].get<std::string>()).string();
    std::string map_text;
    if (!read_text(map_path, map_text)) return Error{path + ": map: cannot read " + map_path};
    const json m = json::parse(map_text, nullptr, false);
    if (m.is_discarded() || !m.is_object())
      return Error{map_path + ": expected a JSON object from model joint name to BVH joint name"};
    for (const auto& [key, value] : m.items()) {
      if (!value.is_string()) return Error{map_path + ": " + key + ": must be a BVH joint name"};
      s.map.emplace_back(key, value.get<std::string>());
    }
  }
  if (!j.contains("duration") || !j["duration"].is_number() || !(j["duration"].get<double>() > 0))
    return Error{path + ": duration: must be a number of seconds > 0"};
  s.duration = j["duration"].get<double>();
  if (j.contains("truth_noise_px")) {
    if (!j["truth_noise_px"].is_number() || j["truth_noise_px"].get<double>() < 0)
      return Error{path + ": truth_noise_px: must be a number >= 0"};
    s.truth_noise_px = j["truth_noise_px"].get<double>();
  }
  if (j.contains("joints")) {
    const auto& v = j["joints"];
    if (!v.is_string() || (v != "tracker" && v != "truth"))
      return Error{path + ": joints: must be \"tracker\" or \"truth\""};
    s.truth_joints = v == "truth";
  }
  if (j.contains("calibration_pose")) {
    if (!j["calibration_pose"].is_boolean())
      return Error{path + ": calibration_pose: must be true or false"};
    s.calibration_pose = j["calibration_pose"].get<bool>();
  }
  if (j.contains("camera_connected_at")) {
    if (!j["camera_connected_at"].is_number() || !(j["camera_connected_at"].get<double>() >= 0))
      return Error{path + ": camera_connected_at: must be a number of seconds >= 0"};
    s.camera_connected_at = j["camera_connected_at"].get<double>();
  }
  if (j.contains("realtime")) {
    if (!j["realtime"].is_boolean()) return Error{path + ": realtime: must be true or false"};
    s.realtime = j["realtime"].get<bool>();
  }
  if (j.contains("seed")) {
    if (!j["seed"].is_number_unsigned()) return Error{path + ": seed: must be a whole number >= 0"};
    s.seed = j["seed"].get<std::uint64_t>();
  }
  if (j.contains("pixel_format")) {
    const json& f = j["pixel_format"];
    if (!f.is_string() || (f != "bgr" && f != "yuv420"))
      return Error{path + ": pixel_format: must be \"bgr\" or \"yuv420\""};
    s.yuv420 = f == "yuv420";
  }
  const json events = j.value("events", json::array());
  if (!events.is_array()) return Error{path + ": events: must be a list"};
  for (std::size_t i = 0; i < events.size(); ++i) {
    const json& e = events[i];
    const std::string where = path + ": events[" + std::to_string(i) + "]";
    if (!e.is_object()) return Error{where + ": must be an object"};
    if (const auto k = unknown_key(e, {"t", "button", "action"}); !k.empty())
      return Error{where + ": unknown key \"" + k + "\""};
    auto t = time_of(e, where);
    if (!t) return Error{t.error()};
    ScenarioEvent ev;
    ev.t = *t;
    const std::string button = string_at(e, "button");
    if (button == "record")
      ev.button = platform::Button::record;
    else if (button == "mark")
      ev.button = platform::Button::mark;
    else
      return Error{where + ".button: must be \"record\" or \"mark\""};
    const std::string action = string_at(e, "action");
    if (action != "press" && action != "release")
      return Error{where + ".action: must be \"press\" or \"release\""};
    ev.press = action == "press";
    s.events.push_back(ev);
  }
  const json faults = j.value("faults", json::array());
  if (!faults.is_array()) return Error{path + ": faults: must be a list"};
  for (std::size_t i = 0; i < faults.size(); ++i) {
    const json& f = faults[i];
    const std::string where = path + ": faults[" + std::to_string(i) + "]";
    if (!f.is_object()) return Error{where + ": must be an object"};
    auto t = time_of(f, where);
    if (!t) return Error{t.error()};
    ScenarioFault fault;
    fault.t = *t;
    const std::string kind = string_at(f, "kind");
    std::set<std::string> allowed{"t", "kind"};
    if (kind == "camera_stall") {
      fault.kind = FaultKind::camera_stall;
      allowed.insert("seconds");
      if (!f.contains("seconds") || !f["seconds"].is_number() || !(f["seconds"].get<double>() > 0))
        return Error{where + ".seconds: camera_stall needs a duration in seconds > 0"};
      fault.seconds = f["seconds"].get<double>();
    } else if (kind == "camera_loss") {
      fault.kind = FaultKind::camera_loss;
      allowed.insert("seconds");
      fault.seconds = -1;  // for good
      if (f.contains("seconds")) {
        if (!f["seconds"].is_number() || !(f["seconds"].get<double>() > 0))
          return Error{where +
                       ".seconds: camera_loss takes a duration in seconds > 0 (or none: "
                       "for good)"};
        fault.seconds = f["seconds"].get<double>();
      }
    } else if (kind == "drop_frames") {
      fault.kind = FaultKind::drop_frames;
      allowed.insert("count");
      if (!f.contains("count") || !f["count"].is_number_integer() || f["count"].get<int>() < 1)
        return Error{where + ".count: drop_frames needs a whole number of frames >= 1"};
      fault.count = f["count"].get<int>();
    } else if (kind == "disk_full") {
      fault.kind = FaultKind::disk_full;
    } else if (kind == "kill") {
      fault.kind = FaultKind::kill;
    } else {
      return Error{where +
                   ".kind: must be camera_stall, camera_loss, drop_frames, disk_full or "
                   "kill"};
    }
    if (const auto k = unknown_key(f, allowed); !k.empty())
      return Error{where + ": unknown key \"" + k + "\" for " + kind};
    s.faults.push_back(fault);
  }
  return s;
}

Result<Scenario> load_scenario(const std::string& path) {
  std::string text;
  if (!read_text(path, text)) return Error{path + ": cannot read the scenario file"};
  return parse_scenario(text, path);
}

}  // namespace mocap::firmware
