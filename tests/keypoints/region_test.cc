// The network's region: alignment, and the maps between it and the image.
#include "mocap/core/keypoints/region.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace mocap::keypoints {
namespace {

TEST(Region, AnUprightBodyGivesAnUnturnedRegionTwiceItsAlignmentSpanTimesTheMargin) {
  const Region r = region_from_alignment({100, 200}, {100, 150}, 1.25f);
  EXPECT_FLOAT_EQ(r.rotation, 0.0f);
  EXPECT_FLOAT_EQ(r.size, 2 * 50 * 1.25f);
  EXPECT_EQ(r.centre, Eigen::Vector2f(100, 200));
}

TEST(Region, TheHeadEndComesOutOnTopOfTheTensor) {
  // A body lying with its head to the image right: the tensor's top row looks at it.
  const Region r = region_from_alignment({100, 200}, {160, 200}, 1.0f);
  EXPECT_NEAR(r.rotation, std::numbers::pi / 2, 1e-6);
  const Eigen::Vector2f top_centre = tensor_to_image(r, {128, 0}, 256);
  EXPECT_NEAR(top_centre.x(), 160, 1e-3);
  EXPECT_NEAR(top_centre.y(), 200, 1e-3);
}

TEST(Region, ImageAndTensorMapsAreInverse) {
  const Region r{{320.5f, 241.0f}, 300.0f, 0.7f};
  for (const Eigen::Vector2f& p :
       {Eigen::Vector2f(0, 0), Eigen::Vector2f(255, 3), Eigen::Vector2f(17.25f, 200)}) {
    const Eigen::Vector2f back = image_to_tensor(r, tensor_to_image(r, p, 256), 256);
    EXPECT_NEAR(back.x(), p.x(), 1e-3);
    EXPECT_NEAR(back.y(), p.y(), 1e-3);
  }
}

TEST(Region, TheLetterboxCoversTheWholeFrame) {
  const Region r = letterbox_region(640, 480);
  EXPECT_EQ(r.size, 640.0f);
  const Eigen::Vector2f corner = tensor_to_image(r, {0, 0}, 224);
  EXPECT_NEAR(corner.x(), 0, 1e-3);
  EXPECT_NEAR(corner.y(), -80, 1e-3);  // the letterbox's band above the frame
}

}  // namespace
}  // namespace mocap::keypoints
