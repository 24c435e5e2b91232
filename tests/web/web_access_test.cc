// Who gets in: without a valid session nothing is served and no take is named; wrong passwords
// are refused and rate-limited; forged and expired cookies are worth nothing; cross-site POSTs
// change nothing.
#include <gtest/gtest.h>

#include "server_fixture.h"

namespace mocap::web::test {
namespace {

TEST_F(WebServerTest, WithoutACookieEveryRouteAnswers401AndNamesNoTake) {
  const std::string bvh = std::string("/takes/") + kOldest + "/take.bvh";
  for (const std::string target : {"/api/takes", "/api/state", bvh.c_str()}) {
    const HttpReply r = get(target);
    EXPECT_EQ(r.status, 401) << target;
    EXPECT_FALSE(reveals(r)) << target << ": " << r.body;
  }
  const HttpReply out = request(port(), "POST", "/logout");
  EXPECT_EQ(out.status, 401);
}

TEST_F(WebServerTest, AWrongPasswordIsRefusedWithoutACookie) {
  const HttpReply r = login("rehearsal on monday");
  EXPECT_EQ(r.status, 401);
  EXPECT_EQ(r.header("Set-Cookie"), "");
  EXPECT_FALSE(reveals(r));
}

TEST_F(WebServerTest, AForgedCookieIsRefused) {
  const Session real = logged_in();
  // A well-formed token the server never issued, the CSRF token offered as the cookie, and
  // the real token with one digit changed.
  std::string changed = real.cookie;
  changed.back() = changed.back() == '0' ? '1' : '0';
  for (const std::string& cookie : {std::string(kSessionCookie) + "=" + std::string(64, 'a'),
                                    std::string(kSessionCookie) + "=" + real.csrf, changed,
                                    std::string(kSessionCookie) + "="}) {
    const HttpReply r = get("/api/takes", cookie);
    EXPECT_EQ(r.status, 401) << cookie;
    EXPECT_FALSE(reveals(r));
  }
  EXPECT_EQ(get("/api/takes", real.cookie).status, 200);
}

TEST_F(WebServerTest, ACookieExpiresOnTheServerAfterItsLifetime) {
  const Session s = logged_in();
  advance_ms(kLifetimeMs - 1);
  EXPECT_EQ(get("/api/takes", s.cookie).status, 200);
  advance_ms(2);
  const HttpReply r = get("/api/takes", s.cookie);
  EXPECT_EQ(r.status, 401);
  EXPECT_FALSE(reveals(r));
}

TEST_F(WebServerTest, TheSessionCookieIsHttpOnlySameSiteStrictAndExpires) {
  const HttpReply r = login(kPassword);
  ASSERT_EQ(r.status, 200);
  const std::string set = r.header("Set-Cookie");
  EXPECT_EQ(set.find(std::string(kSessionCookie) + "="), 0u) << set;
  EXPECT_NE(set.find("; HttpOnly"), std::string::npos) << set;
  EXPECT_NE(set.find("; SameSite=Strict"), std::string::npos) << set;
  EXPECT_NE(set.find("; Path=/"), std::string::npos) << set;
  EXPECT_NE(set.find("; Max-Age=" + std::to_string(kLifetimeMs / 1000)), std::string::npos) << set;
}

TEST_F(WebServerTest, RepeatedWrongPasswordsMakeEvenTheRightOneWait) {
  for (int i = 0; i < 3; ++i) EXPECT_EQ(login("guess " + std::to_string(i)).status, 401);
  const HttpReply limited = login(kPassword);
  EXPECT_EQ(limited.status, 429);
  EXPECT_EQ(limited.header("Set-Cookie"), "");
  EXPECT_EQ(limited.header("Retry-After"), "1");
  advance_ms(1000);
  EXPECT_EQ(login(kPassword).status, 200);
}

TEST_F(WebServerTest, ACrossSiteLoginIsRefused) {
  for (const auto& header : {std::pair<std::string, std::string>{"Origin", "http://evil.example"},
                             {"Referer", "http://evil.example/page"},
                             {"Origin", "null"}}) {
    const HttpReply r = login(kPassword, {header});
    EXPECT_EQ(r.status, 403) << header.first << ": " << header.second;
    EXPECT_EQ(r.header("Set-Cookie"), "");
  }
  const std::string self = "http://127.0.0.1:" + std::to_string(port());
  EXPECT_EQ(login(kPassword, {{"Origin", self}}).status, 200);
}

TEST_F(WebServerTest, ACrossSitePostChangesNothing) {
  const Session s = logged_in();
  const std::string self = "http://127.0.0.1:" + std::to_string(port());
  // Another site's page (even with the token, which it cannot read), then our own page without
  // the token, then with a wrong one: each refused, and the session lives on.
  const std::vector<std::vector<std::pair<std::string, std::string>>> attempts = {
      {{"Cookie", s.cookie}, {"Origin", "http://evil.example"}, {kCsrfHeader, s.csrf}},
      {{"Cookie", s.cookie}, {"Referer", "https://evil.example/"}, {kCsrfHeader, s.csrf}},
      {{"Cookie", s.cookie}, {"Origin", self}},
      {{"Cookie", s.cookie}, {"Origin", self}, {kCsrfHeader, std::string(64, '0')}},
  };
  for (const auto& headers : attempts) {
    const HttpReply r = request(port(), "POST", "/logout", headers);
    EXPECT_EQ(r.status, 403) << r.body;
    EXPECT_EQ(get("/api/takes", s.cookie).status, 200);
  }
  const HttpReply out = request(port(), "POST", "/logout",
                                {{"Cookie", s.cookie}, {"Origin", self}, {kCsrfHeader, s.csrf}});
  EXPECT_EQ(out.status, 200);
  EXPECT_EQ(get("/api/takes", s.cookie).status, 401);
}

TEST_F(WebServerTest, ABrowserFormLoginIsRedirectedToThePages) {
  const HttpReply r = login(kPassword, {{"Accept", "text/html,*/*"}});
  EXPECT_EQ(r.status, 303);
  EXPECT_EQ(r.header("Location"), "/");
  EXPECT_NE(r.header("Set-Cookie"), "");
}

TEST_F(WebServerTest, ANewPasswordFileTakesEffectAtTheNextLogin) {
  ASSERT_TRUE(write_password_file(password_file_, hash_password("new one").value()));
  EXPECT_EQ(login(kPassword).status, 401);
  EXPECT_EQ(login("new one").status, 200);
}

}  // namespace
}  // namespace mocap::web::test
