// What a choreographer's phone does: log in, list the takes, download a take's BVH (whole, and a
// byte range as a video player seeks), see what serves.
#include <thread>

#include <gtest/gtest.h>

#include "server_fixture.h"

namespace mocap::web::test {
namespace {

TEST_F(WebServerTest, TheListHoldsTheClosedTakesNewestFirst) {
  const Session s = logged_in();
  const HttpReply r = get("/api/takes", s.cookie);
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(r.header("Content-Type"), "application/json");
  const auto list = nlohmann::json::parse(r.body);
  ASSERT_EQ(list.size(), 3u) << r.body;
  EXPECT_EQ(list[0]["name"], kNewest);
  EXPECT_EQ(list[1]["name"], kMiddle);
  EXPECT_EQ(list[2]["name"], kOldest);
  EXPECT_EQ(list[2]["duration_s"], 10.5);
  EXPECT_EQ(list[2]["markers"].size(), 2u);
  EXPECT_EQ(list[2]["calibrated"], true);
  EXPECT_EQ(list[1]["recovered"], true);
  EXPECT_EQ(list[1]["calibrated"], false);
  // markers.csv of the oldest take is a symlink: neither counted nor offered.
  const auto files = list[2]["files"];
  EXPECT_EQ(std::find(files.begin(), files.end(), "markers.csv"), files.end()) << files;
  EXPECT_NE(std::find(files.begin(), files.end(), "take.bvh"), files.end()) << files;
  EXPECT_EQ(list[2]["size_bytes"].get<std::uint64_t>(),
            std::filesystem::file_size(takes_.takes / kOldest / "take.bvh") +
                std::filesystem::file_size(takes_.takes / kOldest / "take.json") +
                std::filesystem::file_size(takes_.takes / kOldest / "joints2d.csv") +
                std::filesystem::file_size(takes_.takes / kOldest / "joints3d.csv"));
}

TEST_F(WebServerTest, ADownloadedBvhIsByteIdenticalToTheTakes) {
  const Session s = logged_in();
  const HttpReply r = get(std::string("/takes/") + kMiddle + "/take.bvh", s.cookie);
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(r.body, takes_.bvh_of(kMiddle));
  EXPECT_EQ(r.header("Content-Disposition"),
            std::string("attachment; filename=\"") + kMiddle + "-take.bvh\"");
  EXPECT_EQ(r.header("Accept-Ranges"), "bytes");
}

TEST_F(WebServerTest, EightPhonesDownloadingAtOnceEachGetTheWholeTake) {
  // Phones have an address each; here all eight and the login share 127.0.0.1, and a connection
  // just closed may still count against the per-address limit for a moment.
  WebLimits limits;
  limits.per_ip_connections = 16;
  start(limits);
  const Session s = logged_in();
  const std::string target = std::string("/takes/") + kOldest + "/take.bvh";
  std::vector<std::string> bodies(8);
  std::vector<std::thread> phones;
  for (auto& body : bodies) phones.emplace_back([&, this] { body = get(target, s.cookie).body; });
  for (auto& p : phones) p.join();
  for (const auto& body : bodies) EXPECT_EQ(body, takes_.bvh_of(kOldest));
}

TEST_F(WebServerTest, AByteRangeIsServedAsAsked) {
  const Session s = logged_in();
  const std::string bvh = takes_.bvh_of(kNewest);
  const std::string target = std::string("/takes/") + kNewest + "/take.bvh";
  const HttpReply part =
      request(port(), "GET", target, {{"Cookie", s.cookie}, {"Range", "bytes=1000-1999"}});
  ASSERT_EQ(part.status, 206);
  EXPECT_EQ(part.body, bvh.substr(1000, 1000));
  EXPECT_EQ(part.header("Content-Range"), "bytes 1000-1999/" + std::to_string(bvh.size()));
  const HttpReply last =
      request(port(), "GET", target, {{"Cookie", s.cookie}, {"Range", "bytes=-10"}});
  EXPECT_EQ(last.body, bvh.substr(bvh.size() - 10));
  const HttpReply beyond =
      request(port(), "GET", target, {{"Cookie", s.cookie}, {"Range", "bytes=999999999-"}});
  EXPECT_EQ(beyond.status, 416);
}

TEST_F(WebServerTest, TheStateSaysThisIsNotABox) {
  const Session s = logged_in();
  const HttpReply r = get("/api/state", s.cookie);
  ASSERT_EQ(r.status, 200);
  const auto j = nlohmann::json::parse(r.body);
  EXPECT_EQ(j["box"], false);
  EXPECT_EQ(j["state"], "folder");
  EXPECT_EQ(j["takes"], 3);
  EXPECT_EQ(j["csrf_token"], s.csrf);
}

TEST_F(WebServerTest, RepliesAreNeitherCachedNorFramed) {
  const Session s = logged_in();
  const HttpReply r = get("/api/takes", s.cookie);
  EXPECT_EQ(r.header("Cache-Control"), "no-store");
  EXPECT_EQ(r.header("X-Frame-Options"), "DENY");
  EXPECT_EQ(r.header("X-Content-Type-Options"), "nosniff");
}

}  // namespace
}  // namespace mocap::web::test
