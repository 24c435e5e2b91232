// Recovery at start-up (firmware/recovery.h) on cut-off take folders written here: when the 3D of
// the frames inside the decoder's lag cannot be decoded, the take is still recovered and the log
// line says why. (Decoding them: BoxScenario.KillHalfwayLeavesATakeTheNextStartRecovers.)
#include "mocap/firmware/recovery.h"

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "box_test_support.h"
#include "mocap/firmware/take_files.h"

namespace mocap::firmware {
namespace {

// A cut-off full-body take of one still pose: `rows2` 2D rows (the first at `first_u` px across),
// `rows3` 3D rows.
std::filesystem::path cut_take(const std::filesystem::path& out, const std::string& take_json,
                               int rows2, int rows3, float first_u = 300.0f) {
  const auto dir = out / "take-20240101-000000";
  std::filesystem::create_directories(dir);
  testing::write_text(dir / kTakeJson, take_json);
  Joints2 px{};
  Joints3 m{};
  std::array<float, kJointCount> confidence{};
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const auto k = static_cast<float>(j);
    px[j] = {300.0f + 5 * k, 100.0f + 20 * k};
    m[j] = {0.01f * k, -0.1f * k, 0.0f};
    confidence[j] = 1.0f;
  }
  std::vector<char> line(4096);
  std::string two = joints2d_header(BodyKind::full), three = joints3d_header(BodyKind::full);
  for (int f = 0; f < rows2; ++f) {
    Joints2 p = px;
    if (f == 0) p[0].x() = first_u;
    two.append(line.data(), format_joints2d_row(line, f, f / 30.0, p, confidence, BodyKind::full));
  }
  for (int f = 0; f < rows3; ++f)
    three.append(line.data(),
                 format_joints3d_row(line, f, f / 30.0, m, confidence, BodyKind::full));
  testing::write_text(dir / kJoints2dCsv, two);
  testing::write_text(dir / kJoints3dCsv, three);
  return dir;
}

TEST(Recovery, WithoutTheTakesConfigTheLastFramesAreNotDecodedAndTheTakeIsStillRecovered) {
  const auto out = testing::scratch_dir();
  const auto dir = cut_take(out, R"({"body": "full", "complete": false})", 12, 2);
  const auto r = recover_takes(out.string());
  ASSERT_EQ(r.size(), 1u);
  EXPECT_TRUE(r[0].ok) << r[0].error;
  EXPECT_EQ(r[0].frames, 12);
  EXPECT_EQ(r[0].frames_3d_decoded, 0);
  EXPECT_EQ(describe(r[0]), "recovered take " + dir.string() +
                                " (12 frames, 0 decoded now); the last frames' 3D not decoded: "
                                "take.json has no \"config\"");
  EXPECT_EQ(count_complete_rows((dir / kJoints3dCsv).string()), 2);
  EXPECT_TRUE(std::filesystem::exists(dir / kTakeBvh));
}

TEST(Recovery, RowsWithAPointFarOutsideTheImageAreNotDecoded) {
  const auto out = testing::scratch_dir();
  const auto dir =
      cut_take(out, R"({"body": "full", "complete": false, "config": {}})", 12, 2, 1.0e6f);
  const auto r = recover_takes(out.string());
  ASSERT_EQ(r.size(), 1u);
  EXPECT_TRUE(r[0].ok) << r[0].error;
  EXPECT_EQ(r[0].frames_3d_decoded, 0);
  EXPECT_EQ(r[0].not_decoded, "joints2d.csv: frame 0: a point far outside the image");
  EXPECT_EQ(count_complete_rows((dir / kJoints3dCsv).string()), 2);
}

}  // namespace
}  // namespace mocap::firmware
