// The skin-colour model: training, the file format and its errors, and the shipped model's
// held-out score on the real samples.
#include "mocap/core/tracking/skin_model.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "mocap/core/tracking/colour_lut.h"
#include "mocap/eval/skin_eval.h"

namespace mocap::tracking {
namespace {

std::vector<SkinSample> toy_samples() {
  std::vector<SkinSample> s;
  for (int i = 0; i < 200; ++i) {
    s.push_back({static_cast<std::uint8_t>(180 + i % 40), static_cast<std::uint8_t>(120 + i % 30),
                 static_cast<std::uint8_t>(90 + i % 25), true});
    s.push_back({static_cast<std::uint8_t>(i % 80), static_cast<std::uint8_t>(100 + i % 60),
                 static_cast<std::uint8_t>(150 + i % 80), false});
  }
  return s;
}

TEST(SkinModel, SeparatesSkinFromBlueAndRoundTripsThroughItsFile) {
  auto m = SkinModel::train(toy_samples());
  ASSERT_TRUE(m.ok()) << m.error();
  EXPECT_TRUE(m->is_skin(200, 135, 100));
  EXPECT_FALSE(m->is_skin(40, 120, 200));
  auto back = SkinModel::parse(m->save());
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(back->save(), m->save());
}

TEST(SkinModel, NeedsBothClasses) {
  std::vector<SkinSample> only_skin = {{200, 140, 100, true}};
  EXPECT_FALSE(SkinModel::train(only_skin).ok());
}

TEST(SkinModel, DamagedFilesGiveClearErrors) {
  const std::string good = SkinModel::train(toy_samples())->save();
  auto bad_magic = SkinModel::parse("hello\n");
  ASSERT_FALSE(bad_magic.ok());
  EXPECT_NE(bad_magic.error().find("not a mocap skin model"), std::string::npos);
  std::string flipped = good;
  const std::size_t row = flipped.find("\n", flipped.find("note")) + 1;
  flipped[row] = flipped[row] == '0' ? '1' : '0';
  auto damaged = SkinModel::parse(flipped);
  ASSERT_FALSE(damaged.ok());
  EXPECT_NE(damaged.error().find("checksum"), std::string::npos) << damaged.error();
  auto truncated = SkinModel::parse(good.substr(0, good.size() / 2));
  ASSERT_FALSE(truncated.ok());
  EXPECT_NE(truncated.error().find("line"), std::string::npos);
}

TEST(SkinSamples, ReadsCsvAndUciAndNamesBadLines) {
  auto csv = parse_skin_samples("r,g,b,label\n200,140,100,1\n10,20,30,0\n");
  ASSERT_TRUE(csv.ok()) << csv.error();
  ASSERT_EQ(csv->size(), 2u);
  EXPECT_EQ((*csv)[0].r, 200);
  EXPECT_TRUE((*csv)[0].skin);
  auto uci = parse_skin_samples("74\t85\t123\t1\n255\t128\t0\t2\n");
  ASSERT_TRUE(uci.ok()) << uci.error();
  EXPECT_EQ((*uci)[0].r, 123);  // UCI is B G R
  EXPECT_EQ((*uci)[0].b, 74);
  EXPECT_FALSE((*uci)[1].skin);
  auto bad = parse_skin_samples("r,g,b,label\n1,2,3,1\n1,2,300,0\n");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().find("line 3"), std::string::npos) << bad.error();
  EXPECT_FALSE(parse_skin_samples("r,g,b,label\n1,2,3,7\n").ok());
}

TEST(SkinModel, ShippedModelScoresOnTheHeldOutSamples) {
  const std::string path =
      std::string(MOCAP_SHARED_DATA_DIR) + "/skin/uci_skin_segmentation/Skin_NonSkin.txt";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no shared data at " << path;
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  auto all = parse_skin_samples(text.str());
  ASSERT_TRUE(all.ok()) << all.error();
  std::vector<SkinSample> train, held_out;
  split_samples(*all, 5, train, held_out);  // as data/skin/SOURCE.md says the model was trained
  auto model = eval::load_skin_model(eval::default_skin_model_path());
  ASSERT_TRUE(model.ok()) << model.error();
  const auto score = eval::score_skin(*model, held_out);
  EXPECT_GE(score["f1"].get<double>(), 0.92);
  EXPECT_GT(score["samples"].get<int>(), 20000);
}

TEST(ColourLut, GoldBeatsSkinAndYuvAgreesWithRgb) {
  const SkinModel skin = *SkinModel::train(toy_samples());
  const ColourLut lut(skin, GoldColour{});
  EXPECT_EQ(lut.rgb(220, 170, 40), kGold);
  EXPECT_EQ(lut.rgb(200, 135, 100), kSkin);
  EXPECT_EQ(lut.rgb(40, 120, 200), kOther);
  const Ycc y = to_ycc(200, 135, 100);
  EXPECT_EQ(lut.yuv(y.y, y.cb, y.cr), kSkin);
}

}  // namespace
}  // namespace mocap::tracking
