// Helpers for the box's end-to-end tests: scratch folders, scenario files, running mocapbox.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "mocap/core/body_model.h"

namespace mocap::firmware::testing {

// A pose's image joints (camera frame px, y up) as the tracker gives them (v down).
inline Joints2 project(const Joints3& p) {
  Joints2 j{};
  for (std::size_t i = 0; i < p.size(); ++i) j[i] = {p[i].x(), -p[i].y()};
  return j;
}

// A fresh folder under the build's temp area, named after the running test.
inline std::filesystem::path scratch_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  auto dir = std::filesystem::temp_directory_path() / "mocapbox-tests" /
             (std::string(info->test_suite_name()) + "." + info->name() + "." +
              std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

inline nlohmann::json press(double t, const char* button) {
  return {{"t", t}, {"button", button}, {"action", "press"}};
}
inline nlohmann::json release(double t, const char* button) {
  return {{"t", t}, {"button", button}, {"action", "release"}};
}
// A press and a release 0.1 s later.
inline void click(nlohmann::json& events, double t, const char* button) {
  events.push_back(press(t, button));
  events.push_back(release(t + 0.1, button));
}

// On the truth joints source (exact joints, fast): these tests check states, takes, markers,
// recovery and faults, which do not depend on where the joints come from.
inline nlohmann::json scenario(double duration, nlohmann::json events,
                               nlohmann::json faults = nlohmann::json::array()) {
  return {{"bvh", std::string(MOCAP_FIXTURES_DIR) + "/cmu_05_02.bvh"},
          {"joints", "truth"},
          {"duration", duration},
          {"events", std::move(events)},
          {"faults", std::move(faults)}};
}

struct RunResult {
  int exit_code = -1;  // -1: killed by a signal
  int signal = 0;
  std::string out;
  std::string err;
};

// Runs mocapbox with the arguments; stdout and stderr are captured in files in `dir`.
inline RunResult run_box(const std::filesystem::path& dir, const std::string& args) {
  const auto out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string command =
      std::string(MOCAP_BOX_COMMAND) + " " + args + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(command.c_str());
  RunResult r;
  // std::system runs the shell; a child killed by a signal shows as 128 + signal.
  if (WIFEXITED(status)) {
    const int code = WEXITSTATUS(status);
    if (code > 128) {
      r.signal = code - 128;
    } else {
      r.exit_code = code;
    }
  }
  r.out = read_text(out);
  r.err = read_text(err);
  return r;
}

inline RunResult run_scenario(const std::filesystem::path& dir, const nlohmann::json& s,
                              const std::string& extra = "") {
  const auto path = dir / "scenario.json";
  write_text(path, s.dump(2));
  return run_box(dir, "--platform sim --scenario " + path.string() + " --out " +
                          (dir / "takes").string() + " " + extra);
}

// The take folders under dir/takes, sorted by name (= start time).
inline std::vector<std::filesystem::path> takes(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> v;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir / "takes", ec))
    if (e.is_directory()) v.push_back(e.path());
  std::sort(v.begin(), v.end());
  return v;
}

inline nlohmann::json take_json(const std::filesystem::path& take) {
  return nlohmann::json::parse(read_text(take / "take.json"));
}

// A config with the review video off (faster tests) unless asked.
inline std::filesystem::path config_file(const std::filesystem::path& dir,
                                         nlohmann::json extra = {}) {
  nlohmann::json c = {{"take", {{"review_video", false}}}};
  if (!extra.is_null()) c.merge_patch(extra);
  const auto path = dir / "mocapbox.conf";
  write_text(path, c.dump(2));
  return path;
}

// `--config FILE` for mocapbox, with config_file()'s config.
inline std::string config_arg(const std::filesystem::path& dir, nlohmann::json extra = {}) {
  return "--config " + config_file(dir, std::move(extra)).string();
}

}  // namespace mocap::firmware::testing
