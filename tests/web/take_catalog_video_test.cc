// The list's review-video state per take (ready / preparing / none) and its frame rate.
#include <algorithm>
#include <filesystem>

#include <gtest/gtest.h>

#include "mocap/web/take_catalog.h"
#include "takes_fixture.h"

namespace mocap::web::test {
namespace {

const nlohmann::json* find_take(const nlohmann::json& list, const std::string& name) {
  for (const auto& t : list)
    if (t["name"] == name) return &t;
  return nullptr;
}

TEST(TakeCatalogVideo, SaysReadyPreparingOrNoneFromTheFilesPresent) {
  const TakesFixture dir;
  TakesFixture::write(dir.takes / kNewest / "review.avi", "avi");
  TakesFixture::write(dir.takes / kNewest / "review.mp4", "mp4");
  TakesFixture::write(dir.takes / kMiddle / "review.avi", "avi");
  // The encoder's temporary is neither a served file nor a ready video.
  TakesFixture::write(dir.takes / kMiddle / ".review.partial.mp4", "half");
  auto catalog = TakeCatalog::open(dir.takes.string());
  ASSERT_TRUE(catalog.ok()) << catalog.error();
  const auto list = catalog->list();
  const auto* newest = find_take(list, kNewest);
  const auto* middle = find_take(list, kMiddle);
  const auto* oldest = find_take(list, kOldest);
  ASSERT_TRUE(newest && middle && oldest) << list;
  EXPECT_EQ((*newest)["video"], "ready");
  EXPECT_EQ((*middle)["video"], "preparing");
  EXPECT_EQ((*oldest)["video"], "none");
  EXPECT_NE(std::find((*newest)["files"].begin(), (*newest)["files"].end(), "review.mp4"),
            (*newest)["files"].end());
  for (const auto& f : (*middle)["files"]) EXPECT_NE(f, ".review.partial.mp4");
}

TEST(TakeCatalogVideo, AnMp4ThroughASymlinkIsNotReady) {
  const TakesFixture dir;
  TakesFixture::write(dir.takes / kMiddle / "review.avi", "avi");
  std::filesystem::create_symlink(dir.secret_file, dir.takes / kMiddle / "review.mp4");
  auto catalog = TakeCatalog::open(dir.takes.string());
  ASSERT_TRUE(catalog.ok()) << catalog.error();
  EXPECT_EQ((*find_take(catalog->list(), kMiddle))["video"], "preparing");
}

TEST(TakeCatalogVideo, GivesTheFrameRateFromTakeJsonOrNull) {
  const TakesFixture dir;
  const auto json_path = dir.takes / kOldest / "take.json";
  auto doc = nlohmann::json::parse(TakesFixture::read(json_path));
  doc["frame_rate"] = 60;
  TakesFixture::write(json_path, doc.dump());
  auto catalog = TakeCatalog::open(dir.takes.string());
  ASSERT_TRUE(catalog.ok()) << catalog.error();
  const auto list = catalog->list();
  EXPECT_EQ((*find_take(list, kOldest))["frame_rate"], 60);
  EXPECT_TRUE((*find_take(list, kMiddle))["frame_rate"].is_null());  // the fixture has none
}

}  // namespace
}  // namespace mocap::web::test
