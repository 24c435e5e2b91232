// `mocap passwd` and `mocap serve` as a script would run them.
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <thread>

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include "http_client.h"
#include "mocap/web/password_file.h"
#include "takes_fixture.h"

namespace mocap::web::test {
namespace {

int run(const std::string& shell_command, std::string* output = nullptr) {
  FILE* p = ::popen((shell_command + " 2>&1").c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  std::size_t n = 0;
  std::string out;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int status = ::pclose(p);
  if (output) *output = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(fd);
  return ntohs(a.sin_port);
}

TEST(MocapCli, PasswdStoresTheHashOfTheLineOnStdinOwnerOnly) {
  const TakesFixture dir;
  const std::string file = (dir.root / "password").string();
  std::string out;
  ASSERT_EQ(run("printf 'grand jete\\n' | " MOCAP_CLI_COMMAND " passwd " + file, &out), 0) << out;
  struct stat st {};
  ASSERT_EQ(::stat(file.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  const std::string hash = read_password_file(file).value();
  EXPECT_TRUE(verify_password(hash, "grand jete"));
  EXPECT_EQ(TakesFixture::read(file).find("grand jete"), std::string::npos);
}

TEST(MocapCli, PasswdWithoutALineFails) {
  const TakesFixture dir;
  std::string out;
  EXPECT_NE(run(MOCAP_CLI_COMMAND " passwd " + (dir.root / "p").string() + " </dev/null", &out), 0);
  EXPECT_NE(out.find("no password on standard input"), std::string::npos) << out;
}

TEST(MocapCli, ServeNamesAMissingTakesFolder) {
  const TakesFixture dir;
  const std::string pw = (dir.root / "password").string();
  ASSERT_TRUE(write_password_file(pw, hash_password("x").value()));
  std::string out;
  EXPECT_NE(run(MOCAP_CLI_COMMAND " serve --takes " + (dir.root / "none").string() +
                    " --password-file " + pw + " --port 0",
                &out),
            0);
  EXPECT_NE(out.find("takes folder " + (dir.root / "none").string()), std::string::npos) << out;
}

TEST(MocapCli, ServeLetsAScriptLogInListAndDownload) {
  const TakesFixture dir;
  const std::string pw = (dir.root / "password").string();
  ASSERT_EQ(run("printf 'x\\n' | " MOCAP_CLI_COMMAND " passwd " + pw), 0);
  const int port = free_port();
  const std::string command = std::string("exec ") + MOCAP_CLI_COMMAND + " serve --takes " +
                              dir.takes.string() + " --password-file " + pw +
                              " --bind 127.0.0.1 --port " + std::to_string(port);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  HttpReply login;
  for (int i = 0; i < 100 && login.status == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    login = request(port, "POST", "/login", {}, "password=x");
  }
  EXPECT_EQ(login.status, 200) << login.body;
  const std::string set = login.header("Set-Cookie");
  const std::string cookie = set.substr(0, set.find(';'));
  const auto list = nlohmann::json::parse(
      request(port, "GET", "/api/takes", {{"Cookie", cookie}}).body, nullptr, false);
  EXPECT_EQ(list.size(), 3u) << list;
  EXPECT_EQ(
      request(port, "GET", std::string("/takes/") + kOldest + "/take.bvh", {{"Cookie", cookie}})
          .body,
      dir.bvh_of(kOldest));
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
}

}  // namespace
}  // namespace mocap::web::test
