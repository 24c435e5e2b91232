// The second pass over a take recorded without a calibration pose (firmware/take_redecode.h): on
// a take the simulated box records from exact joints, the lengths known from frame 0, every file
// rewritten whole; calibrated, open and damaged takes refused with nothing changed.
#include "mocap/firmware/take_redecode.h"

#include <gtest/gtest.h>

#include "box_test_support.h"
#include "mocap/firmware/config.h"
#include "mocap/firmware/take_files.h"

namespace mocap::firmware {
namespace {

using testing::read_text;

// One take of 6 s from the CMU fixture: its folder.
std::filesystem::path record_take(const std::filesystem::path& dir, bool calibrate) {
  nlohmann::json events = nlohmann::json::array();
  testing::click(events, 0.5, "record");
  testing::click(events, 6.5, "record");
  const nlohmann::json config = {{"calibration", {{"enabled", calibrate}}}};
  const auto r =
      testing::run_scenario(dir, testing::scenario(7, events), testing::config_arg(dir, config));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto takes = testing::takes(dir);
  EXPECT_EQ(takes.size(), 1u);
  return takes.empty() ? dir : takes.front();
}

// Per row of joints3d.csv: the sum of the body's 3D link lengths, m.
std::vector<float> total_lengths(const std::filesystem::path& take) {
  auto rows = read_joints3d_csv((take / kJoints3dCsv).string(), BodyKind::full);
  std::vector<float> totals;
  if (!rows.ok()) {
    ADD_FAILURE() << rows.error();
    return totals;
  }
  for (const Joints3Row& r : *rows) {
    float sum = 0;
    for (int l = 0; l < link_count(BodyKind::full); ++l)
      sum += (r.joints[index(kLinks[static_cast<std::size_t>(l)].child)] -
              r.joints[index(kLinks[static_cast<std::size_t>(l)].parent)])
                 .norm();
    totals.push_back(sum);
  }
  return totals;
}

TEST(TakeRedecode, KnowsTheFirstPassesFinalLengthsFromFrameZero) {
  const auto dir = testing::scratch_dir();
  const auto take = record_take(dir, false);
  const std::vector<float> online = total_lengths(take);
  ASSERT_GT(online.size(), 150u);
  // Online, the lengths grow toward the longest projection seen: frame 0's body is shorter.
  EXPECT_LT(online.front(), 0.995f * online.back());
  const std::string joints2d = read_text(take / kJoints2dCsv);

  auto r = redecode_take(take.string(), {});
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r->body, BodyKind::full);
  EXPECT_EQ(r->frames, static_cast<std::int64_t>(online.size()));
  const std::vector<float> known = total_lengths(take);
  ASSERT_EQ(known.size(), online.size());
  float total_px = 0;
  for (int l = 0; l < link_count(BodyKind::full); ++l)
    total_px += r->lengths.px[static_cast<std::size_t>(l)];
  const auto metres_per_pixel =
      static_cast<float>(BoxConfig{}.metres_per_pixel);  // the uncalibrated take's scale
  for (std::size_t f = 0; f < known.size(); ++f)
    ASSERT_NEAR(known[f], total_px * metres_per_pixel, 0.002f * known[f]) << "frame " << f;

  EXPECT_EQ(read_text(take / kJoints2dCsv), joints2d);  // the recording is never touched
  const nlohmann::json doc = testing::take_json(take);
  EXPECT_TRUE(doc["complete"].get<bool>());
  ASSERT_TRUE(doc.contains("second_pass"));
  EXPECT_EQ(doc["second_pass"]["frames_3d"].get<std::int64_t>(), r->frames);
  EXPECT_EQ(doc["frames_3d"].get<std::int64_t>(), r->frames);
  EXPECT_EQ(doc["files"]["bvh"], kTakeBvh);
  EXPECT_NE(read_text(take / kTakeBvh).find("Frames: " + std::to_string(r->frames)),
            std::string::npos);

  // Again: the same files (the passes are deterministic), so a run cut short can be redone.
  const std::string joints3d = read_text(take / kJoints3dCsv);
  ASSERT_TRUE(redecode_take(take.string(), {}).ok());
  EXPECT_EQ(read_text(take / kJoints3dCsv), joints3d);
}

TEST(TakeRedecode, RefusesACalibratedTakeAndChangesNothing) {
  const auto dir = testing::scratch_dir();
  const auto take = record_take(dir, true);
  ASSERT_TRUE(testing::take_json(take)["calibration"]["calibrated"].get<bool>());
  const std::string joints3d = read_text(take / kJoints3dCsv);
  auto r = redecode_take(take.string(), {});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("calibrated"), std::string::npos) << r.error();
  EXPECT_EQ(read_text(take / kJoints3dCsv), joints3d);
}

TEST(TakeRedecode, RefusesAnOpenOrDamagedTakeAndChangesNothing) {
  const auto dir = testing::scratch_dir();
  const auto take = record_take(dir, false);
  const std::string joints3d = read_text(take / kJoints3dCsv);
  const std::string take_text = read_text(take / kTakeJson);

  nlohmann::json unclosed = testing::take_json(take);
  unclosed["complete"] = false;
  testing::write_text(take / kTakeJson, unclosed.dump());
  auto r = redecode_take(take.string(), {});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("not closed"), std::string::npos) << r.error();
  nlohmann::json wrong_type = nlohmann::json::parse(take_text);
  wrong_type["calibration"]["calibrated"] = "no";
  testing::write_text(take / kTakeJson, wrong_type.dump());
  r = redecode_take(take.string(), {});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("take.json: [json.exception.type_error"), std::string::npos)
      << r.error();
  testing::write_text(take / kTakeJson, take_text);

  // A complete row cut short in the middle of the file.
  std::string joints2d = read_text(take / kJoints2dCsv);
  const std::size_t row3 = joints2d.find('\n', joints2d.find('\n', joints2d.find('\n') + 1) + 1);
  testing::write_text(take / kJoints2dCsv, joints2d.substr(0, row3 + 8) + "\n" +
                                               joints2d.substr(joints2d.find('\n', row3 + 1) + 1));
  r = redecode_take(take.string(), {});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("joints2d.csv: line 4"), std::string::npos) << r.error();

  std::filesystem::remove(take / kJoints2dCsv);
  r = redecode_take(take.string(), {});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("joints2d.csv: cannot read"), std::string::npos) << r.error();

  EXPECT_FALSE(redecode_take((dir / "no-such-take").string(), {}).ok());
  EXPECT_EQ(read_text(take / kJoints3dCsv), joints3d);
  EXPECT_EQ(read_text(take / kTakeJson), take_text);
}

}  // namespace
}  // namespace mocap::firmware
