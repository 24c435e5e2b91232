// Sessions: random tokens, found only by their own cookie, ended by logout or by time.
#include "mocap/web/sessions.h"

#include <set>

#include <gtest/gtest.h>

namespace mocap::web {
namespace {

TEST(Sessions, TokensAreRandom256BitHex) {
  std::set<std::string> seen;
  for (int i = 0; i < 100; ++i) {
    const std::string t = random_token();
    EXPECT_EQ(t.size(), 64u);
    EXPECT_EQ(t.find_first_not_of("0123456789abcdef"), std::string::npos);
    seen.insert(t);
  }
  EXPECT_EQ(seen.size(), 100u);
}

TEST(Sessions, OnlyTheCookieFindsTheSessionUntilItExpires) {
  Sessions sessions(1000);
  const SessionTokens t = sessions.create(5000);
  EXPECT_EQ(sessions.find(t.cookie, 5999), t.csrf);
  EXPECT_FALSE(sessions.find(t.csrf, 5500));
  EXPECT_FALSE(sessions.find("", 5500));
  EXPECT_FALSE(sessions.find(t.cookie, 6000));
  EXPECT_EQ(sessions.live(6000), 0u);
}

TEST(Sessions, LogoutEndsOnlyThatSession) {
  Sessions sessions(1000);
  const SessionTokens a = sessions.create(0), b = sessions.create(0);
  EXPECT_TRUE(sessions.end(a.cookie));
  EXPECT_FALSE(sessions.end(a.cookie));
  EXPECT_FALSE(sessions.find(a.cookie, 1));
  EXPECT_TRUE(sessions.find(b.cookie, 1));
}

TEST(Sessions, BeyondCapacityTheSoonestToExpireEnds) {
  Sessions sessions(1000, 2);
  const SessionTokens first = sessions.create(0), second = sessions.create(10);
  const SessionTokens third = sessions.create(20);
  EXPECT_FALSE(sessions.find(first.cookie, 30));
  EXPECT_TRUE(sessions.find(second.cookie, 30));
  EXPECT_TRUE(sessions.find(third.cookie, 30));
}

TEST(Sessions, ConstantTimeCompareIsEquality) {
  EXPECT_TRUE(equal_constant_time("abc", "abc"));
  EXPECT_FALSE(equal_constant_time("abc", "abd"));
  EXPECT_FALSE(equal_constant_time("abc", "abcd"));
  EXPECT_TRUE(equal_constant_time("", ""));
}

}  // namespace
}  // namespace mocap::web
