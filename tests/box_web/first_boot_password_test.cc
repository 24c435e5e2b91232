// The box's web server starting beside the frame loop: the first-boot password (a clear file on
// the SD card hashed into the password file, then removed), and every reason the server does not
// start, each logged once while the box records all the same.
#include <fcntl.h>
#include <unistd.h>

#include <mutex>

#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>

#include "../firmware/box_test_support.h"
#include "mocap/firmware/box_web.h"
#include "mocap/firmware/sim_box.h"
#include "mocap/web/password_file.h"

namespace mocap::firmware {
namespace {

using namespace testing;

struct Log {
  std::mutex mutex;
  std::vector<std::string> lines;
  LogLine sink() {
    return [this](const std::string& l) {
      const std::lock_guard lock(mutex);
      lines.push_back(l);
    };
  }
  int count(const std::string& text) {
    const std::lock_guard lock(mutex);
    return static_cast<int>(std::count_if(lines.begin(), lines.end(), [&](const auto& l) {
      return l.find(text) != std::string::npos;
    }));
  }
};

WebConfig web_in(const std::filesystem::path& dir) {
  WebConfig w;
  w.bind = "127.0.0.1";
  w.port = 0;
  w.password_file = (dir / "web-password").string();
  w.first_boot_password_file = (dir / "boot" / "mocapbox-password.txt").string();
  std::filesystem::create_directories(dir / "boot");
  return w;
}

TEST(FirstBootPassword, TheClearFileIsHashedIntoThePasswordFileAndRemoved) {
  const auto dir = scratch_dir();
  const WebConfig w = web_in(dir);
  // As a Windows editor saves it: a BOM, the password, CRLF, and a second line that is no part.
  write_text(w.first_boot_password_file, "\xEF\xBB\xBFstudio 4 tuesday\r\nsecond line\r\n");
  Log log;
  EXPECT_TRUE(settle_first_boot_password(w, log.sink()));
  EXPECT_FALSE(std::filesystem::exists(w.first_boot_password_file));
  const auto hash = web::read_password_file(w.password_file);
  ASSERT_TRUE(hash) << hash.error();
  EXPECT_TRUE(web::verify_password(*hash, "studio 4 tuesday"));
  EXPECT_FALSE(web::verify_password(*hash, "studio 4 tuesday\r"));
  struct stat st {};
  ASSERT_EQ(::stat(w.password_file.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  EXPECT_EQ(read_text(w.password_file).find("studio"), std::string::npos);
  EXPECT_EQ(log.count("web: password set from the first-boot file " + w.first_boot_password_file),
            1);
  // Nothing left to do at the next start: the password stays.
  EXPECT_TRUE(settle_first_boot_password(w, log.sink()));
  EXPECT_TRUE(
      web::verify_password(web::read_password_file(w.password_file).value(), "studio 4 tuesday"));
  EXPECT_EQ(log.lines.size(), 1u);
}

TEST(FirstBootPassword, ANewClearFileReplacesAForgottenPassword) {
  const auto dir = scratch_dir();
  const WebConfig w = web_in(dir);
  ASSERT_TRUE(web::write_password_file(w.password_file, web::hash_password("old").value()));
  write_text(w.first_boot_password_file, "new one\n");
  Log log;
  EXPECT_TRUE(settle_first_boot_password(w, log.sink()));
  const auto hash = web::read_password_file(w.password_file).value();
  EXPECT_TRUE(web::verify_password(hash, "new one"));
  EXPECT_FALSE(web::verify_password(hash, "old"));
  EXPECT_EQ(log.count("web: password replaced from the first-boot file"), 1);
  EXPECT_FALSE(std::filesystem::exists(w.first_boot_password_file));
}

TEST(FirstBootPassword, AnEmptyFirstLineSetsNothingAndSaysSo) {
  const auto dir = scratch_dir();
  const WebConfig w = web_in(dir);
  write_text(w.first_boot_password_file, "\r\nsecret on line two\n");
  Log log;
  EXPECT_FALSE(settle_first_boot_password(w, log.sink()));
  EXPECT_FALSE(std::filesystem::exists(w.password_file));
  EXPECT_EQ(log.count("has no password on its first line"), 1);
}

TEST(FirstBootPassword, NeitherFileMeansNoPasswordAndNothingLogged) {
  const auto dir = scratch_dir();
  Log log;
  EXPECT_FALSE(settle_first_boot_password(web_in(dir), log.sink()));
  EXPECT_TRUE(log.lines.empty());
}

BoxConfig box_config(const std::filesystem::path& dir) {
  BoxConfig c;
  c.output_dir = (dir / "takes").string();
  c.take.review_video = false;
  c.web = web_in(dir);
  return c;
}

TEST(BoxWebStart, WithoutAPasswordTheServerIsOffAndSaysHowToSetOne) {
  const auto dir = scratch_dir();
  BoxControl control;
  Log log;
  EXPECT_EQ(BoxWeb::start(box_config(dir), control, log.sink()), nullptr);
  ASSERT_EQ(log.lines.size(), 1u);
  EXPECT_NE(log.lines[0].find("web: not started: no password set. Set one with `sudo -u mocapbox "
                              "mocap passwd " +
                              (dir / "web-password").string() + "`"),
            std::string::npos)
      << log.lines[0];
  EXPECT_NE(log.lines[0].find("mocapbox-password.txt on the SD card's boot partition"),
            std::string::npos);
}

TEST(BoxWebStart, APortInUseIsLoggedOnce) {
  const auto dir = scratch_dir();
  BoxConfig c = box_config(dir);
  ASSERT_TRUE(web::write_password_file(c.web.password_file, web::hash_password("x").value()));
  const int taken = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(taken, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  ASSERT_EQ(::listen(taken, 1), 0);
  socklen_t length = sizeof a;
  ::getsockname(taken, reinterpret_cast<sockaddr*>(&a), &length);
  c.web.port = ntohs(a.sin_port);
  BoxControl control;
  Log log;
  EXPECT_EQ(BoxWeb::start(c, control, log.sink()), nullptr);
  ::close(taken);
  ASSERT_EQ(log.lines.size(), 1u);
  EXPECT_NE(log.lines[0].find("web: not started: port " + std::to_string(c.web.port) +
                              " on 127.0.0.1 is in use"),
            std::string::npos)
      << log.lines[0];
}

TEST(BoxWebStart, OffInTheConfigIsOff) {
  const auto dir = scratch_dir();
  BoxConfig c = box_config(dir);
  c.web.enabled = false;
  write_text(c.web.first_boot_password_file, "not read\n");
  BoxControl control;
  Log log;
  EXPECT_EQ(BoxWeb::start(c, control, log.sink()), nullptr);
  EXPECT_EQ(log.count("web: off (web.enabled is false)"), 1);
  EXPECT_TRUE(std::filesystem::exists(c.web.first_boot_password_file));
}

TEST(BoxWebStart, ABoxWithoutAPasswordRecordsAllTheSame) {
  const auto dir = scratch_dir();
  nlohmann::json events = nlohmann::json::array();
  click(events, 0.5, "record");
  click(events, 2.0, "record");
  write_text(dir / "s.json", scenario(3, events).dump());
  SimRunOptions o;
  o.scenario_path = (dir / "s.json").string();
  o.out_dir = (dir / "takes").string();
  Log log;
  const LogLine sink = log.sink();
  o.hooks.log = [&sink](const char* line) {
    std::string l(line);
    if (!l.empty() && l.back() == '\n') l.pop_back();
    sink(l);
  };
  ASSERT_EQ(run_sim_box(box_config(dir), o), 0);
  EXPECT_EQ(log.count("web: not started: no password set"), 1);
  const auto t = takes(dir);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_TRUE(take_json(t[0])["complete"].get<bool>());
}

}  // namespace
}  // namespace mocap::firmware
