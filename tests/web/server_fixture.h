// A web server on an ephemeral port of 127.0.0.1 over a TakesFixture, with a password file, a
// clock the test moves, and helpers to log in. One per test.
#pragma once

#include <atomic>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "http_client.h"
#include "mocap/web/password_file.h"
#include "mocap/web/web_routes.h"
#include "mocap/web/web_server.h"
#include "takes_fixture.h"

namespace mocap::web::test {

inline constexpr const char* kPassword = "rehearsal on tuesday";

struct Session {
  std::string cookie;  // "mocap_session=<token>"
  std::string csrf;
};

class WebServerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (hash().empty()) hash() = hash_password(kPassword).value();
  }
  void SetUp() override { start(WebLimits{}); }
  void start(const WebLimits& limits) {
    server_.reset();
    password_file_ = (takes_.root / "password").string();
    ASSERT_TRUE(write_password_file(password_file_, hash()));
    WebServerOptions options;
    options.takes_dir = takes_.takes.string();
    options.password_file = password_file_;
    options.bind = "127.0.0.1";
    options.port = 0;
    options.limits = limits;
    options.session_lifetime_ms = kLifetimeMs;
    options.now_ms = [this] { return now_ms_.load(); };
    auto s = WebServer::start(options);
    ASSERT_TRUE(s) << s.error();
    server_ = std::move(*s);
  }
  int port() const { return server_->port(); }
  void advance_ms(std::int64_t ms) { now_ms_ += ms; }

  HttpReply login(const std::string& password,
                  std::vector<std::pair<std::string, std::string>> headers = {}) {
    headers.emplace_back("Content-Type", "application/x-www-form-urlencoded");
    return request(port(), "POST", "/login", headers, "password=" + url_encode(password));
  }
  Session logged_in() {
    const HttpReply r = login(kPassword);
    EXPECT_EQ(r.status, 200) << r.body;
    const std::string set = r.header("Set-Cookie");
    Session s{set.substr(0, set.find(';')), ""};
    const auto j = nlohmann::json::parse(r.body, nullptr, false);
    if (j.is_object()) s.csrf = j.value("csrf_token", "");
    return s;
  }
  HttpReply get(const std::string& target, const std::string& cookie = "") {
    if (cookie.empty()) return request(port(), "GET", target);
    return request(port(), "GET", target, {{"Cookie", cookie}});
  }
  static std::string url_encode(const std::string& s) {
    std::string out;
    for (unsigned char c : s) {
      char buf[4];
      std::snprintf(buf, sizeof buf, "%%%02X", c);
      out += std::isalnum(c) ? std::string(1, static_cast<char>(c)) : std::string(buf);
    }
    return out;
  }
  // Whether a reply says anything about the takes or the secret.
  static bool reveals(const HttpReply& r) {
    return r.body.find("take-2026") != std::string::npos ||
           r.head.find("take-2026") != std::string::npos ||
           r.body.find(kSecret) != std::string::npos ||
           r.body.find("HIERARCHY") != std::string::npos;
  }

  static constexpr std::int64_t kLifetimeMs = 3600 * 1000;
  TakesFixture takes_;
  std::string password_file_;
  std::atomic<std::int64_t> now_ms_{1'000'000};
  std::unique_ptr<WebServer> server_;

 private:
  static std::string& hash() {
    static std::string h;
    return h;
  }
};

}  // namespace mocap::web::test
