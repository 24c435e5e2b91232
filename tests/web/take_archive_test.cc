// TakeArchive without the server: the same zip whatever size of piece is pulled, no piece larger
// than a bounded amount whatever the files' sizes, and a file that shrinks makes an error, never a
// zip that looks whole.
#include "mocap/web/take_archive.h"

#include <unistd.h>

#include <filesystem>
#include <random>

#include <gtest/gtest.h>

#include "takes_fixture.h"
#include "zip_reader.h"

namespace mocap::web::test {
namespace {

struct Pulled {
  std::string bytes;
  std::size_t largest_piece = 0;
  std::string error;  // empty: the zip ended
};

Pulled pull_all(TakeArchive& zip, std::size_t max) {
  Pulled p;
  std::string buf(max, '\0');
  for (;;) {
    auto n = zip.read(buf.data(), max);
    if (!n) {
      p.error = n.error();
      return p;
    }
    if (*n == 0) return p;
    p.largest_piece = std::max(p.largest_piece, *n);
    p.bytes.append(buf.data(), *n);
  }
}

class TakeArchiveTest : public ::testing::Test {
 protected:
  std::unique_ptr<TakeArchive> open(const char* take) {
    auto zip = TakeArchive::open(catalog_, take);
    EXPECT_TRUE(zip) << zip.error();
    if (!zip) return nullptr;
    return std::move(*zip);
  }
  TakesFixture takes_;
  TakeCatalog catalog_ = std::move(TakeCatalog::open(takes_.takes.string()).value());
};

TEST_F(TakeArchiveTest, ListsThePresentServedFilesInTheTakesFolder) {
  const auto zip = open(kOldest);  // markers.csv is a symlink there, notes.txt not a take's file
  ASSERT_TRUE(zip);
  const std::string p = std::string(kOldest) + "/";
  EXPECT_EQ(zip->entries(), (std::vector<std::string>{p + "take.json", p + "take.bvh",
                                                      p + "joints2d.csv", p + "joints3d.csv"}));
}

TEST_F(TakeArchiveTest, AnyPieceSizeMakesTheSameZip) {
  auto whole = open(kMiddle);
  auto bytewise = open(kMiddle);
  ASSERT_TRUE(whole && bytewise);
  const Pulled a = pull_all(*whole, 1 << 20);
  const Pulled b = pull_all(*bytewise, 7);
  ASSERT_EQ(a.error, "");
  ASSERT_EQ(b.error, "");
  EXPECT_TRUE(a.bytes == b.bytes) << a.bytes.size() << " vs " << b.bytes.size();
  const Zip zip = read_zip(a.bytes);
  ASSERT_TRUE(zip.ok) << zip.error;
  EXPECT_EQ(zip.entries.at(std::string(kMiddle) + "/take.bvh").bytes, takes_.bvh_of(kMiddle));
}

TEST_F(TakeArchiveTest, NoPieceHoldsMoreThanAFewPiecesOfAFileWhateverItsSize) {
  std::mt19937 rng(4);
  std::string video(16 << 20, '\0');
  for (char& c : video) c = static_cast<char>(rng() & 0xff);
  TakesFixture::write(takes_.takes / kNewest / "review.avi", video);
  // Text that deflates well, larger than a piece.
  std::string csv;
  while (csv.size() < (4u << 20)) csv += std::to_string(csv.size()) + ",0.123456,-0.654321\n";
  TakesFixture::write(takes_.takes / kNewest / "joints3d.csv", csv);
  auto zip = open(kNewest);
  ASSERT_TRUE(zip);
  const Pulled p = pull_all(*zip, 64 << 20);
  ASSERT_EQ(p.error, "");
  EXPECT_GT(p.bytes.size(), video.size());
  EXPECT_LE(p.largest_piece, 2 * TakeArchive::kPieceBytes);
  const Zip read = read_zip(p.bytes);
  ASSERT_TRUE(read.ok) << read.error;
  EXPECT_TRUE(read.entries.at(std::string(kNewest) + "/review.avi").bytes == video);
  EXPECT_TRUE(read.entries.at(std::string(kNewest) + "/joints3d.csv").bytes == csv);
}

TEST_F(TakeArchiveTest, AFileThatShrinksWhileZippedIsAnErrorThatSticks) {
  auto zip = open(kMiddle);
  ASSERT_TRUE(zip);
  std::filesystem::resize_file(takes_.takes / kMiddle / "take.bvh", 10);
  const Pulled p = pull_all(*zip, 4096);
  EXPECT_NE(p.error.find("take.bvh"), std::string::npos) << p.error;
  char byte = 0;
  EXPECT_FALSE(zip->read(&byte, 1));
}

TEST_F(TakeArchiveTest, OnlyClosedRealTakesOpen) {
  for (const char* name : {kOpenTake, kSymlinkedTake, "take-20261224-220000", "../takes", ""}) {
    const auto zip = TakeArchive::open(catalog_, name);
    EXPECT_FALSE(zip) << name;
  }
}

}  // namespace
}  // namespace mocap::web::test
