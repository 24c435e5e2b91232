// GET /takes/NAME/take.zip: the whole take as one zip, streamed, under the same access rules as a
// take's files; a client hanging up midway leaves nothing open.
#include <dirent.h>

#include <chrono>
#include <filesystem>
#include <random>
#include <set>
#include <thread>

#include <gtest/gtest.h>

#include "server_fixture.h"
#include "zip_reader.h"

namespace mocap::web::test {
namespace {

// The files a take serves (the contract's list), in any order.
const char* const kServed[] = {"take.json",   "take.bvh",   "joints2d.csv", "joints3d.csv",
                               "markers.csv", "review.mp4", "review.avi"};

// NAME/FILE -> bytes for each served file of the take that is a regular file (not a symlink).
std::map<std::string, std::string> served_files(const std::filesystem::path& take) {
  std::map<std::string, std::string> files;
  for (const char* f : kServed)
    if (std::filesystem::is_regular_file(std::filesystem::symlink_status(take / f)))
      files[take.filename().string() + "/" + f] = TakesFixture::read(take / f);
  return files;
}

std::string random_bytes(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::string s(n, '\0');
  for (char& c : s) c = static_cast<char>(rng() & 0xff);
  return s;
}

int open_fds() {
  int n = 0;
  DIR* d = ::opendir("/proc/self/fd");
  while (d && ::readdir(d)) ++n;
  if (d) ::closedir(d);
  return n;
}

class WebArchiveTest : public WebServerTest {
 protected:
  // The zip of `take` as downloaded with `cookie`; `complete`: the last chunk came.
  HttpReply download(const std::string& take, const std::string& cookie, bool* complete) {
    HttpReply r = get("/takes/" + take + "/take.zip", cookie);
    if (r.status == 200) r.body = dechunk(r.body, complete);
    return r;
  }

  // Checks the zip against the files present in the take, byte for byte, both ways of reading.
  void expect_zip_of(const char* take, const std::string& zip_bytes) {
    const auto expected = served_files(takes_.takes / take);
    for (const bool seekable : {true, false}) {
      const Zip zip = read_zip(zip_bytes, seekable);
      ASSERT_TRUE(zip.ok) << zip.error;
      std::set<std::string> names, expected_names;
      for (const auto& [name, e] : zip.entries) names.insert(name);
      for (const auto& [name, bytes] : expected) expected_names.insert(name);
      EXPECT_EQ(names, expected_names);
      for (const auto& [name, bytes] : expected) {
        const auto it = zip.entries.find(name);
        if (it == zip.entries.end()) continue;
        EXPECT_TRUE(it->second.bytes == bytes)
            << name << ": " << it->second.bytes.size() << " bytes, the take's " << bytes.size();
      }
    }
  }
};

TEST_F(WebArchiveTest, ATakeDownloadsAsOneZipOfItsFilesInAFolderNamedAfterIt) {
  const Session s = logged_in();
  bool complete = false;
  const HttpReply r = download(kMiddle, s.cookie, &complete);
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_TRUE(complete);
  EXPECT_EQ(r.header("Content-Type"), "application/zip");
  EXPECT_EQ(r.header("Content-Disposition"),
            std::string("attachment; filename=\"") + kMiddle + ".zip\"");
  EXPECT_EQ(r.header("Transfer-Encoding"), "chunked");
  expect_zip_of(kMiddle, r.body);
  // The text is deflated.
  const Zip zip = read_zip(r.body);
  for (const auto& [name, e] : zip.entries)
    EXPECT_NE(e.method.find("deflat"), std::string::npos) << name << ": " << e.method;
}

TEST_F(WebArchiveTest, AFewMegabytesOfVideoStreamWholeAndStored) {
  const auto take = takes_.takes / kNewest;
  TakesFixture::write(take / "review.avi", random_bytes(5 << 20, 1));
  TakesFixture::write(take / "review.mp4", random_bytes(3 << 20, 2));
  const Session s = logged_in();
  bool complete = false;
  const HttpReply r = download(kNewest, s.cookie, &complete);
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_TRUE(complete);
  EXPECT_GT(r.body.size(), std::size_t{8} << 20);
  expect_zip_of(kNewest, r.body);
  const Zip zip = read_zip(r.body);
  for (const char* video : {"review.avi", "review.mp4"}) {
    const auto it = zip.entries.find(std::string(kNewest) + "/" + video);
    ASSERT_NE(it, zip.entries.end()) << video;
    EXPECT_NE(it->second.method.find("uncompressed"), std::string::npos) << it->second.method;
  }
}

TEST_F(WebArchiveTest, WithoutASessionTheZipIs401AndNamesNoTake) {
  for (const std::string& cookie : {std::string(), std::string(kSessionCookie) + "=forged"}) {
    const HttpReply r = get(std::string("/takes/") + kMiddle + "/take.zip", cookie);
    EXPECT_EQ(r.status, 401) << cookie;
    EXPECT_FALSE(reveals(r)) << r.body;
    EXPECT_EQ(r.header("Content-Disposition"), "");
  }
}

TEST_F(WebArchiveTest, NoZipOfWhatIsNotAClosedTakeAndNoTakeNamed) {
  const Session s = logged_in();
  const std::vector<std::string> targets = {
      std::string("/takes/") + kOpenTake + "/take.zip",       // still recording
      std::string("/takes/") + kSymlinkedTake + "/take.zip",  // a symlink to a take outside
      "/takes/take-20261224-220000/take.zip",                 // a file, not a folder
      "/takes/take-20261224-230000/take.zip",                 // no such take
      "/takes/../take.zip",
      "/takes/%2e%2e/take.zip",
      std::string("/takes/") + kOldest + "/../" + kMiddle + "/take.zip",
      std::string("/takes/") + kOldest + "%2ftake.zip",
      "/takes/" + takes_.root.string() + "/outside-take/take.zip",
      "/takes/take.zip",
      std::string("/takes/") + kOldest + "/take.zip/",
  };
  for (const std::string& target : targets) {
    const HttpReply r = get(target, s.cookie);
    EXPECT_EQ(r.status, 404) << target;
    EXPECT_FALSE(reveals(r)) << target << ": " << r.body;
    EXPECT_EQ(r.header("Content-Disposition"), "") << target;
  }
}

TEST_F(WebArchiveTest, SymlinksInATakeAreNeitherFollowedNorZipped) {
  // The fixture's kOldest has markers.csv -> the secret, and notes.txt (not a take's file); plant
  // two more served names pointing out of the take.
  const auto take = takes_.takes / kOldest;
  std::filesystem::create_symlink(takes_.secret_file, take / "review.avi");
  std::filesystem::create_symlink(takes_.takes / kMiddle / "take.bvh", take / "review.mp4");
  const Session s = logged_in();
  bool complete = false;
  const HttpReply r = download(kOldest, s.cookie, &complete);
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_TRUE(complete);
  expect_zip_of(kOldest, r.body);
  const Zip zip = read_zip(r.body);
  const std::string prefix = std::string(kOldest) + "/";
  for (const char* f : {"markers.csv", "review.avi", "review.mp4", "notes.txt"})
    EXPECT_EQ(zip.entries.count(prefix + f), 0u) << f;
  for (const auto& [name, e] : zip.entries)
    EXPECT_EQ(e.bytes.find(kSecret), std::string::npos) << name;
  EXPECT_EQ(zip.entries.size(), 4u);  // take.json, take.bvh, joints2d.csv, joints3d.csv
}

TEST_F(WebArchiveTest, AClientHangingUpMidwayLeavesNothingOpenAndTheNextIsServed) {
  // More than the loopback's socket buffers hold, so that the server is still zipping when the
  // client goes.
  TakesFixture::write(takes_.takes / kNewest / "review.avi", random_bytes(24 << 20, 3));
  const Session s = logged_in();
  const int before = open_fds();
  {
    const Connection c(port());
    ASSERT_GE(c.fd, 0);
    ASSERT_TRUE(c.send(std::string("GET /takes/") + kNewest +
                       "/take.zip HTTP/1.1\r\nHost: x\r\nCookie: " + s.cookie + "\r\n\r\n"));
    std::string got;
    char buf[16384];
    while (got.size() < (256u << 10)) {
      const ssize_t n = ::recv(c.fd, buf, sizeof buf, 0);
      ASSERT_GT(n, 0);
      got.append(buf, static_cast<std::size_t>(n));
    }
    ASSERT_EQ(parse_reply(got).status, 200);
    EXPECT_GT(open_fds(), before);  // the server holds the take's files open, midway
  }                                 // hangs up with most of the zip unsent
  // The take's files and the connection are closed once the server notices.
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (open_fds() > before && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_LE(open_fds(), before);
  bool complete = false;
  const HttpReply r = download(kMiddle, s.cookie, &complete);
  ASSERT_EQ(r.status, 200);
  EXPECT_TRUE(complete);
  expect_zip_of(kMiddle, r.body);
}

}  // namespace
}  // namespace mocap::web::test
