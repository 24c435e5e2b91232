// Take files: CSV rows written and read back, a torn last line (a power cut) skipped.
#include "mocap/firmware/take_files.h"

#include <gtest/gtest.h>

#include "box_test_support.h"

namespace mocap::firmware {
namespace {

TEST(TakeFiles, RowsReadBackAndATornLastLineIsSkipped) {
  const auto dir = testing::scratch_dir();
  std::string text = joints3d_header(BodyKind::full);
  std::array<char, 4096> buf{};
  std::array<float, kJointCount> confidence{};
  confidence.fill(0.75f);
  for (int f = 0; f < 3; ++f) {
    Joints3 m{};
    for (int j = 0; j < kJointCount; ++j)
      m[static_cast<std::size_t>(j)] =
          Eigen::Vector3f(0.01f * static_cast<float>(f), 0.1f * static_cast<float>(j), -0.2f);
    const std::size_t n = format_joints3d_row(buf, f, f / 30.0, m, confidence, BodyKind::full);
    ASSERT_GT(n, 0u);
    text.append(buf.data(), n);
  }
  text += "3,0.1000,0.5,0.2";  // cut off mid-row, no newline
  testing::write_text(dir / "joints3d.csv", text);
  auto rows = read_joints3d_csv((dir / "joints3d.csv").string(), BodyKind::full);
  ASSERT_TRUE(rows.ok()) << rows.error();
  ASSERT_EQ(rows->size(), 3u);
  EXPECT_EQ((*rows)[2].frame, 2);
  EXPECT_NEAR((*rows)[2].joints[index(Joint::right_ankle)].y(), 1.4f, 1e-6f);
  EXPECT_NEAR((*rows)[1].t, 1 / 30.0, 1e-4);
  EXPECT_EQ(count_complete_rows((dir / "joints3d.csv").string()), 3);
}

TEST(TakeFiles, Joints2dRowsReadBackWithTheirConfidence) {
  const auto dir = testing::scratch_dir();
  std::string text = joints2d_header(BodyKind::upper);
  std::array<char, 4096> buf{};
  std::array<float, kJointCount> confidence{};
  confidence.fill(0.5f);
  confidence[index(Joint::waist)] = 0.25f;
  for (int f = 0; f < 2; ++f) {
    Joints2 px{};
    for (int j = 0; j < kJointCount; ++j)
      px[static_cast<std::size_t>(j)] = {10.0f * static_cast<float>(j),
                                         300.0f + static_cast<float>(f)};
    const std::size_t n = format_joints2d_row(buf, f, f / 30.0, px, confidence, BodyKind::upper);
    ASSERT_GT(n, 0u);
    text.append(buf.data(), n);
  }
  text += "2,0.0667,1.5";  // torn
  testing::write_text(dir / "joints2d.csv", text);
  auto rows = read_joints2d_csv((dir / "joints2d.csv").string(), BodyKind::upper);
  ASSERT_TRUE(rows.ok()) << rows.error();
  ASSERT_EQ(rows->size(), 2u);
  EXPECT_EQ((*rows)[1].frame, 1);
  EXPECT_FLOAT_EQ((*rows)[1].joints[index(Joint::waist)].x(), 80.0f);
  EXPECT_FLOAT_EQ((*rows)[1].joints[index(Joint::waist)].y(), 301.0f);
  EXPECT_FLOAT_EQ((*rows)[1].confidence[index(Joint::waist)], 0.25f);
  EXPECT_FLOAT_EQ((*rows)[0].confidence[index(Joint::head)], 0.5f);
  // A 3D file is not a 2D one.
  EXPECT_FALSE(read_joints2d_csv((dir / "joints2d.csv").string(), BodyKind::full).ok());
}

TEST(TakeFiles, ABadCompleteRowIsAnErrorNamingItsLine) {
  const auto dir = testing::scratch_dir();
  testing::write_text(dir / "j.csv", joints3d_header(BodyKind::upper) + "0,0.0,1,2\n");
  auto rows = read_joints3d_csv((dir / "j.csv").string(), BodyKind::upper);
  ASSERT_FALSE(rows.ok());
  EXPECT_NE(rows.error().find("line 2"), std::string::npos) << rows.error();
  auto wrong_body = read_joints3d_csv((dir / "j.csv").string(), BodyKind::full);
  ASSERT_FALSE(wrong_body.ok());
  EXPECT_NE(wrong_body.error().find("header"), std::string::npos);
}

TEST(TakeFiles, HeadersNameEveryColumn) {
  const std::string h = joints2d_header(BodyKind::upper);
  EXPECT_EQ(h.rfind("frame,t,head_x,head_y,head_c,neck_x", 0), 0u) << h;
  EXPECT_NE(h.find("waist_c\n"), std::string::npos);
  EXPECT_EQ(h.find("left_hip"), std::string::npos);
}

}  // namespace
}  // namespace mocap::firmware
