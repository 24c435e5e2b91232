// The video-file camera: clear errors for a missing file and for a file that is no video.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "mocap/platform/video_file_camera.h"

namespace mocap::platform {
namespace {

TEST(VideoFileCamera, MissingFileIsNamed) {
  auto c = open_video_file("/no/such/video.avi");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().find("/no/such/video.avi: no such video file"), std::string::npos)
      << c.error();
}

TEST(VideoFileCamera, TextFileIsNotAVideo) {
  const auto path = std::filesystem::temp_directory_path() / "mocapbox-not-a-video.avi";
  std::ofstream(path) << "this is not a video\n";
  auto c = open_video_file(path.string());
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().find(path.string()), std::string::npos) << c.error();
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace mocap::platform
