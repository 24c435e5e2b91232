// The pose networks' files: checked against SHA256SUMS before they are read, errors naming them.
#include "mocap/firmware/model_files.h"

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "box_test_support.h"

namespace mocap::firmware {
namespace {

using namespace testing;

const std::string kShipped = std::string(MOCAP_SOURCE_DATA_DIR) + "/models";

// A scratch copy of the shipped folder.
std::filesystem::path copy_models() {
  const auto dir = scratch_dir() / "models";
  std::filesystem::create_directories(dir);
  for (const char* f : {"pose_detection.tflite", "pose_landmark_lite.tflite", "SHA256SUMS"})
    std::filesystem::copy_file(kShipped + "/" + f, dir / f);
  return dir;
}

TEST(ModelFiles, TheShippedModelsLoadAndMatchTheirChecksums) {
  for (const std::string& name :
       {std::string(kDetectorModel), landmark_model_file("lite"), landmark_model_file("full")}) {
    auto g = load_model_file(kShipped, name);
    ASSERT_TRUE(g.ok()) << g.error();
    EXPECT_FALSE(g->ops.empty()) << name;
  }
}

TEST(ModelFiles, Sha256IsTheStandardOne) {
  EXPECT_EQ(sha256_hex({}), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  const std::string abc = "abc";
  EXPECT_EQ(sha256_hex(std::span(reinterpret_cast<const std::uint8_t*>(abc.data()), abc.size())),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(ModelFiles, AMissingFileIsNamed) {
  const auto dir = copy_models();
  auto g = load_model_file(dir.string(), "pose_landmark_full.tflite");
  ASSERT_FALSE(g.ok());
  EXPECT_EQ(g.error(), (dir / "pose_landmark_full.tflite").string() +
                           ": cannot read the pose network (missing? set keypoints.models_dir)");
}

TEST(ModelFiles, AnEmptyFileIsNamed) {
  const auto dir = copy_models();
  std::filesystem::resize_file(dir / kDetectorModel, 0);
  auto g = load_model_file(dir.string(), kDetectorModel);
  ASSERT_FALSE(g.ok());
  EXPECT_EQ(g.error(), (dir / kDetectorModel).string() + ": the pose network file is empty");
}

TEST(ModelFiles, ATruncatedFileFailsItsChecksum) {
  const auto dir = copy_models();
  const auto path = dir / "pose_landmark_lite.tflite";
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 100);
  auto g = load_model_file(dir.string(), "pose_landmark_lite.tflite");
  ASSERT_FALSE(g.ok());
  EXPECT_EQ(g.error().rfind(path.string() + ": checksum mismatch (SHA-256 ", 0), 0u) << g.error();
  EXPECT_NE(
      g.error().find("expected f17bfbecadb61c3be1baa8b8d851cc6619c870a87167b32848ad20db306b9d61"),
      std::string::npos);
}

TEST(ModelFiles, AFileTheListDoesNotNameIsRefused) {
  const auto dir = copy_models();
  write_text(dir / "SHA256SUMS",
             read_text(dir / "SHA256SUMS").substr(0, 80));  // the detector's line only
  auto g = load_model_file(dir.string(), "pose_landmark_lite.tflite");
  ASSERT_FALSE(g.ok());
  EXPECT_EQ(g.error(), (dir / "pose_landmark_lite.tflite").string() + ": not listed in " +
                           (dir / "SHA256SUMS").string());
}

TEST(ModelFiles, AMissingChecksumListIsNamed) {
  const auto dir = copy_models();
  std::filesystem::remove(dir / "SHA256SUMS");
  auto g = load_model_file(dir.string(), kDetectorModel);
  ASSERT_FALSE(g.ok());
  EXPECT_EQ(g.error(), (dir / "SHA256SUMS").string() + ": cannot read the models' checksum list");
}

TEST(ModelFiles, AListedFileThatIsNotAModelIsAParseError) {
  // A file whose checksum the list vouches for, but which is not TFLite: the reader's error.
  const auto dir = copy_models();
  write_text(dir / "junk.tflite", "junk");
  const std::string junk = "junk";
  const std::string sum =
      sha256_hex(std::span(reinterpret_cast<const std::uint8_t*>(junk.data()), junk.size()));
  write_text(dir / "SHA256SUMS", sum + "  junk.tflite\n");
  auto g = load_model_file(dir.string(), "junk.tflite");
  ASSERT_FALSE(g.ok());
  EXPECT_EQ(g.error(),
            (dir / "junk.tflite").string() + ": not a TFLite model (no TFL3 identifier)");
}

}  // namespace
}  // namespace mocap::firmware
