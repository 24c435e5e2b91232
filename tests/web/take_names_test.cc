// Take and file names a URL may name.
#include "mocap/web/take_names.h"

#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace mocap::web {
namespace {

TEST(TakeNames, OnlyTheBoxsFolderNamesAreTakes) {
  for (const char* good :
       {"take-20261224-180000", "take-20261224-180000-2", "take-20261224-180000-9999"})
    EXPECT_TRUE(is_take_name(good)) << good;
  for (const char* bad :
       {"", "take-", "take-20261224-18000", "take-2026122-1800000", "take-20261224_180000",
        "Take-20261224-180000", "take-20261224-180000-", "take-20261224-180000-1",
        "take-20261224-180000-02", "take-20261224-180000-10000", "take-20261224-180000-2a",
        "take-20261224-180000/..", "take-2026122a-180000", "../take-20261224-180000",
        "take-20261224-180000%2f", "take-20261224-180000 "})
    EXPECT_FALSE(is_take_name(bad)) << bad;
}

TEST(TakeNames, OnlyListedFilesAreServed) {
  EXPECT_TRUE(take_file_kind("take.bvh"));
  EXPECT_TRUE(take_file_kind("joints3d.csv"));
  for (const char* bad : {"", ".", "..", "take.json.tmp", ".reserve", "TAKE.BVH", "take.bvh/",
                          "/etc/passwd", "../take.bvh"})
    EXPECT_FALSE(take_file_kind(bad)) << bad;
}

TEST(TakeNames, NewestFirstWithLaterSuffixesFirst) {
  std::vector<std::string> names = {"take-20261224-180000", "take-20261224-180000-10",
                                    "take-20261225-000000", "take-20261224-180000-2"};
  std::sort(names.begin(), names.end(), newer_take_first);
  EXPECT_EQ(names, (std::vector<std::string>{"take-20261225-000000", "take-20261224-180000-10",
                                             "take-20261224-180000-2", "take-20261224-180000"}));
}

}  // namespace
}  // namespace mocap::web
