// The network's input: a region resampled from BGR, RGB or I420 frames.
#include "mocap/core/keypoints/tensor_input.h"

#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace mocap::keypoints {
namespace {

// A frame whose colour varies smoothly: R with x, G with y, B constant.
cv::Mat gradient_frame() {
  cv::Mat m(96, 128, CV_8UC3);
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x)
      m.at<cv::Vec3b>(y, x) =
          cv::Vec3b(60, static_cast<std::uint8_t>(2 * y), static_cast<std::uint8_t>(2 * x));
  return m;
}

TEST(TensorInput, AnUnturnedRegionSamplesPixelCentresInRgbOrder) {
  const cv::Mat m = gradient_frame();
  const auto view = tracking::packed_view(tracking::PixelFormat::bgr, m.data, m.cols, m.rows,
                                          static_cast<int>(m.step));
  // The region 16..48 x 8..40 onto 32 x 32: tensor pixel (i, j) is image pixel (16 + i, 8 + j).
  const Region r{{32, 24}, 32, 0};
  std::vector<float> t(32 * 32 * 3);
  region_to_tensor(view, r, 32, {0, 255}, t.data());
  for (int j : {0, 10, 31})
    for (int i : {0, 5, 31}) {
      const float* p = &t[static_cast<std::size_t>((j * 32 + i) * 3)];
      EXPECT_NEAR(p[0], 2 * (16 + i), 1e-3) << i << "," << j;  // R
      EXPECT_NEAR(p[1], 2 * (8 + j), 1e-3);                    // G
      EXPECT_NEAR(p[2], 60, 1e-3);                             // B
    }
}

TEST(TensorInput, MapsValuesToTheRangeAndReadsBlackOutsideTheFrame) {
  const cv::Mat m(48, 64, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto view = tracking::packed_view(tracking::PixelFormat::bgr, m.data, m.cols, m.rows,
                                          static_cast<int>(m.step));
  const Region r{{0, 24}, 64, 0};  // its left half lies left of the frame
  std::vector<float> t(16 * 16 * 3);
  region_to_tensor(view, r, 16, {-1, 1}, t.data());
  EXPECT_FLOAT_EQ(t[(8 * 16 + 1) * 3], -1.0f);  // outside: black
  EXPECT_FLOAT_EQ(t[(8 * 16 + 12) * 3], 1.0f);  // inside: white
}

TEST(TensorInput, I420AndBgrOfTheSamePictureAgree) {
  const cv::Mat m = gradient_frame();
  cv::Mat yuv;
  cv::cvtColor(m, yuv, cv::COLOR_BGR2YUV_I420);
  const auto bgr = tracking::packed_view(tracking::PixelFormat::bgr, m.data, m.cols, m.rows,
                                         static_cast<int>(m.step));
  const auto i420 = tracking::i420_view(yuv.data, m.cols, m.rows);
  const Region r{{64, 48}, 60, 0.3f};
  std::vector<float> a(24 * 24 * 3), b(24 * 24 * 3);
  region_to_tensor(bgr, r, 24, {0, 255}, a.data());
  region_to_tensor(i420, r, 24, {0, 255}, b.data());
  double sum = 0;
  for (std::size_t k = 0; k < a.size(); ++k) sum += std::abs(a[k] - b[k]);
  // OpenCV's converter is BT.601 limited range, ours full range: a few levels apart.
  EXPECT_LT(sum / static_cast<double>(a.size()), 12.0);
}

}  // namespace
}  // namespace mocap::keypoints
