// A live box: mocapbox on the simulated platform in real time with its web server on a free port,
// driven over HTTP as a phone does: the first-boot password logs in, RECORD starts a take that
// /api/state shows recording, MARK marks it, RECORD stops it and the take is listed.
#include <poll.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <thread>

#include <gtest/gtest.h>
#include <sys/wait.h>

#include "../firmware/box_test_support.h"
#include "../web/http_client.h"

namespace mocap::firmware {
namespace {

using namespace testing;
using nlohmann::json;
namespace http = web::test;

// mocapbox running in the background, its stdout read line by line.
class LiveBox {
 public:
  LiveBox(const std::filesystem::path& dir, const std::string& args) {
    const std::string command = "echo $$; exec " + std::string(MOCAP_BOX_COMMAND) + " " + args +
                                " 2>" + (dir / "stderr.txt").string();
    pipe_ = ::popen(command.c_str(), "r");
    if (pipe_) pid_ = std::stoi(wait_for("", 30));
  }
  ~LiveBox() {
    if (!pipe_) return;
    if (pid_ > 0) ::kill(pid_, SIGKILL);
    ::pclose(pipe_);
  }
  // The first line from now on containing `text` ("" when none came within `timeout_s`).
  std::string wait_for(const std::string& text, double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    for (;;) {
      for (auto nl = buffer_.find('\n'); nl != std::string::npos; nl = buffer_.find('\n')) {
        std::string line = buffer_.substr(0, nl);
        buffer_.erase(0, nl + 1);
        lines_.push_back(line);
        if (line.find(text) != std::string::npos) return line;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                            end - std::chrono::steady_clock::now())
                            .count();
      if (left <= 0 || eof_) return "";
      pollfd p{::fileno(pipe_), POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left)) <= 0) continue;
      char buf[4096];
      const ssize_t n = ::read(::fileno(pipe_), buf, sizeof buf);
      if (n <= 0)
        eof_ = true;
      else
        buffer_.append(buf, static_cast<std::size_t>(n));
    }
  }
  // SIGTERM, then its exit status (-1: no clean exit within `timeout_s`).
  int stop(double timeout_s) {
    ::kill(pid_, SIGTERM);
    wait_for("\x01never", timeout_s);  // reads to the end
    const int status = ::pclose(pipe_);
    pipe_ = nullptr;
    return eof_ && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  const std::vector<std::string>& lines() const { return lines_; }

 private:
  FILE* pipe_ = nullptr;
  int pid_ = -1;
  std::string buffer_;
  bool eof_ = false;
  std::vector<std::string> lines_;
};

std::string all(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

TEST(LiveBox, APhoneLogsInWithTheFirstBootPasswordAndRecordsAMarkedTake) {
  const auto dir = scratch_dir();
  std::filesystem::create_directories(dir / "boot");
  write_text(dir / "boot" / "mocapbox-password.txt", "phone at rehearsal\n");
  const json web = {
      {"bind", "127.0.0.1"},
      {"port", 0},
      {"password_file", (dir / "web-password").string()},
      {"first_boot_password_file", (dir / "boot" / "mocapbox-password.txt").string()}};
  json s = scenario(600, json::array());  // ended by SIGTERM
  s["realtime"] = true;
  write_text(dir / "s.json", s.dump());
  LiveBox box(dir, "--platform sim --scenario " + (dir / "s.json").string() + " --out " +
                       (dir / "takes").string() + " " + config_arg(dir, {{"web", web}}));
  const std::string listening = box.wait_for("web: http://127.0.0.1:", 60);
  ASSERT_FALSE(listening.empty()) << all(box.lines()) << read_text(dir / "stderr.txt");
  const int port = std::stoi(listening.substr(listening.find("127.0.0.1:") + 10));
  EXPECT_FALSE(std::filesystem::exists(dir / "boot" / "mocapbox-password.txt"));
  ASSERT_FALSE(box.wait_for("state ready", 60).empty()) << all(box.lines());

  const http::HttpReply login =
      http::request(port, "POST", "/login", {{"Content-Type", "application/x-www-form-urlencoded"}},
                    "password=phone+at+rehearsal");
  ASSERT_EQ(login.status, 200) << login.body;
  const std::string set_cookie = login.header("Set-Cookie");
  const std::string cookie = set_cookie.substr(0, set_cookie.find(';'));
  const std::string csrf = json::parse(login.body)["csrf_token"];
  const auto state = [&] {
    const http::HttpReply r = http::request(port, "GET", "/api/state", {{"Cookie", cookie}});
    EXPECT_EQ(r.status, 200) << r.body;
    return json::parse(r.body, nullptr, false);
  };
  const std::string origin = "http://127.0.0.1:" + std::to_string(port);
  const auto press = [&](const char* path) {
    return http::request(port, "POST", path,
                         {{"Cookie", cookie}, {"Origin", origin}, {"X-CSRF-Token", csrf}})
        .status;
  };
  json j = state();
  EXPECT_EQ(j["box"], true);
  EXPECT_EQ(j["state"], "ready");
  EXPECT_TRUE(j["takes_left"].is_null());  // no take yet to go by
  EXPECT_GT(j["free_bytes"].get<double>(), 0);

  ASSERT_EQ(press("/api/record"), 200);
  ASSERT_FALSE(box.wait_for("take started", 30).empty()) << all(box.lines());
  for (int i = 0; i < 100 && j["state"] != "recording"; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    j = state();
  }
  EXPECT_EQ(j["state"], "recording") << j.dump();
  EXPECT_EQ(j["take"].get<std::string>().rfind("take-", 0), 0u) << j.dump();
  EXPECT_GE(j["recording_s"].get<double>(), 0);

  ASSERT_EQ(press("/api/mark"), 200);
  ASSERT_FALSE(box.wait_for("mark 1", 30).empty()) << all(box.lines());
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(press("/api/record"), 200);
  ASSERT_FALSE(box.wait_for("take closed", 30).empty()) << all(box.lines());

  const http::HttpReply list = http::request(port, "GET", "/api/takes", {{"Cookie", cookie}});
  ASSERT_EQ(list.status, 200);
  const json takes_list = json::parse(list.body);
  ASSERT_EQ(takes_list.size(), 1u) << list.body;
  EXPECT_EQ(takes_list[0]["name"], j["take"]);
  EXPECT_EQ(takes_list[0]["markers"].size(), 1u);
  EXPECT_TRUE(state()["takes_left"].is_number());  // now there is one to go by

  EXPECT_EQ(box.stop(60), 0) << all(box.lines());
  const std::string log = all(box.lines());
  EXPECT_NE(log.find("web: record pressed"), std::string::npos);
  EXPECT_NE(log.find("web: mark pressed"), std::string::npos);
  EXPECT_NE(log.find("signal: finishing"), std::string::npos);
  EXPECT_EQ(take_json(takes(dir).at(0))["stop_reason"], "web_record");
}

TEST(LiveBox, RealTimeRunsAtTheWallClocksPace) {
  const auto dir = scratch_dir();
  json s = scenario(1.5, json::array());
  s["realtime"] = true;
  const auto t0 = std::chrono::steady_clock::now();
  const RunResult r = run_scenario(dir, s, config_arg(dir, {{"web", {{"enabled", false}}}}));
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("[    1.500] scenario over"), std::string::npos) << r.out;
  EXPECT_GE(wall_s, 1.5);  // simulated time never runs ahead of the wall clock
}

}  // namespace
}  // namespace mocap::firmware
