// No path outside the takes folder is ever served, however it is spelled: `..`, percent-encoded,
// double-encoded, absolute, NUL, symlinks inside the folder, open takes, files not on the list.
#include <gtest/gtest.h>

#include "server_fixture.h"

namespace mocap::web::test {
namespace {

TEST_F(WebServerTest, NoSpellingOfAPathOutsideATakeIsServed) {
  const Session s = logged_in();
  const std::string take = std::string("/takes/") + kOldest;
  const std::string secret = takes_.secret_file.string();
  const std::vector<std::string> targets = {
      "/takes/../secret.txt",
      take + "/../../secret.txt",
      take + "/../" + kMiddle + "/take.bvh",
      "/takes/%2e%2e/secret.txt",
      "/takes/%2E%2E%2Fsecret.txt",
      take + "/%2e%2e%2f%2e%2e%2fsecret.txt",
      take + "%2ftake.bvh",
      "/takes/%252e%252e/secret.txt",
      take + "/%252e%252e%252fsecret.txt",
      "/takes/" + secret,
      "/takes/" + std::string(kOldest) + "/" + secret,
      "/takes/" + std::string(kOldest) + "//etc/passwd",
      take + "/take.bvh%00.txt",
      take + "/take.bvh/",
      take + "/./take.bvh",
      "/takes/./" + std::string(kOldest) + "/take.bvh",
      "/takes/TAKE-20261224-180000/take.bvh",
      take + "/TAKE.BVH",
      take + "/notes.txt",
      take + "/markers.csv",  // a symlink to the secret
      std::string("/takes/") + kSymlinkedTake + "/take.bvh",
      std::string("/takes/") + kSymlinkedTake + "/take.json",
      std::string("/takes/") + kOpenTake + "/take.bvh",  // still recording
      "/takes/take-20261224-220000/take.bvh",            // a file, not a folder
      "/takes/" + std::string(kOldest),
      "/takes/",
  };
  for (const std::string& target : targets) {
    const HttpReply r = get(target, s.cookie);
    EXPECT_EQ(r.status, 404) << target;
    EXPECT_FALSE(reveals(r)) << target << ": " << r.body;
  }
}

TEST_F(WebServerTest, RawRequestTargetsThatAreNotPlainPathsServeNothing) {
  const Session s = logged_in();
  const std::string tail =
      " HTTP/1.1\r\nHost: x\r\nCookie: " + s.cookie + "\r\nConnection: close\r\n\r\n";
  const std::string secret = takes_.secret_file.string();
  const std::vector<std::string> raws = {
      "GET ../secret.txt" + tail,
      "GET takes/../secret.txt" + tail,
      "GET http://x/takes/../secret.txt" + tail,
      "GET " + secret + tail,
      "GET /takes/" + std::string(kOldest) + "/take.bvh\\..\\..\\secret.txt" + tail,
  };
  for (const std::string& raw : raws) {
    const HttpReply r = exchange_raw(port(), raw);
    EXPECT_NE(r.status, 200) << raw;
    EXPECT_EQ(r.body.find(kSecret), std::string::npos) << raw;
  }
  // libmicrohttpd hands the path over as a C string, so a NUL ends it: what is left names the
  // take's own take.bvh, and that is all that may come back.
  const HttpReply nul = exchange_raw(port(), std::string("GET /takes/") + kOldest + "/take.bvh" +
                                                 std::string(1, '\0') + "/../../secret.txt" + tail);
  EXPECT_EQ(nul.body.find(kSecret), std::string::npos);
  if (nul.status == 200) {
    EXPECT_EQ(nul.body, takes_.bvh_of(kOldest));
  }
}

TEST_F(WebServerTest, SymlinkedAndOpenTakesAreNotListed) {
  const Session s = logged_in();
  const auto list = nlohmann::json::parse(get("/api/takes", s.cookie).body);
  for (const auto& t : list) {
    EXPECT_NE(t["name"], kSymlinkedTake);
    EXPECT_NE(t["name"], kOpenTake);
    EXPECT_NE(t["name"], "take-20261224-220000");
  }
}

}  // namespace
}  // namespace mocap::web::test
