// Graphs run by XNNPACK: arithmetic as hand-computed, heads left out, concatenation, threads.
#include "mocap/core/keypoints/network.h"

#include <random>

#include <gtest/gtest.h>

#include "keypoint_models.h"
#include "tiny_models.h"

namespace mocap::keypoints {
namespace {

using test::TinyTflite;

TEST(Network, RunsAConvolutionAsComputedByHand) {
  // out[c] = relu(bias[c] + sum_k w[c][k] in[k]) at each of the 2 x 2 pixels.
  auto g = read_tflite(test::dense_conv_model());
  ASSERT_TRUE(g.ok()) << g.error();
  auto n = Network::create(std::move(*g), {});
  ASSERT_TRUE(n.ok()) << n.error();
  const float input[12] = {1, 2, 3, 4, 5, 6, -1, 0, 1, 0.5f, 8, 0};
  std::copy(input, input + 12, (*n)->input());
  ASSERT_TRUE((*n)->run().ok());
  const auto o = (*n)->output(0);
  ASSERT_EQ(o.size(), 8u);
  for (int p = 0; p < 4; ++p) {
    const float* x = input + 3 * p;
    EXPECT_FLOAT_EQ(o[2 * p], std::max(0.0f, 0.5f + x[0] - 2 * x[2])) << p;
    EXPECT_FLOAT_EQ(o[2 * p + 1], std::max(0.0f, -0.5f + 0.5f * x[1])) << p;
  }
  EXPECT_EQ((*n)->multiply_adds(), 4 * 2 * 3);
}

TEST(Network, ConcatenatesOnlyWhatItComputes) {
  // Two heads, [1, 2, 1] and [1, 1, 1] (each input + itself), joined along axis 1.
  TinyTflite m;
  const int in = m.tensor({1, 3, 1}, TinyTflite::kFloat32, 0, "input");
  const int a = m.tensor({1, 3, 1}, TinyTflite::kFloat32, 0, "a");
  const int out = m.tensor({1, 6, 1}, TinyTflite::kFloat32, 0, "joined");
  m.op(TinyTflite::kAdd, {in, in}, {a}, TinyTflite::add_options());
  m.op(TinyTflite::kConcatenation, {a, in}, {out}, TinyTflite::concat_options(1));
  auto g = read_tflite(m.finish({in}, {out}));
  ASSERT_TRUE(g.ok()) << g.error();
  auto n = Network::create(std::move(*g), {});
  // The input itself is not a computed part: a concatenation needs computed heads.
  ASSERT_FALSE(n.ok());
  EXPECT_NE(n.error().find("a tensor the network does not compute"), std::string::npos)
      << n.error();
}

TEST(Network, ConcatenatesComputedHeadsInOrder) {
  auto g = read_tflite(test::two_heads_model());
  ASSERT_TRUE(g.ok()) << g.error();
  auto n = Network::create(std::move(*g), {});
  ASSERT_TRUE(n.ok()) << n.error();
  (*n)->input()[0] = 1;
  (*n)->input()[1] = 2;
  (*n)->input()[2] = 3;
  ASSERT_TRUE((*n)->run().ok());
  const auto o = (*n)->output(0);
  EXPECT_EQ(std::vector<float>(o.begin(), o.end()), (std::vector<float>{2, 4, 6, 2, 3, 4}));
}

TEST(Network, LeavesOutTheHeadsNobodyReads) {
  auto all = Network::create(test::shipped_graph("pose_landmark_lite.tflite"), {});
  ASSERT_TRUE(all.ok()) << all.error();
  NetworkOptions o;
  o.outputs = {"Identity", "Identity_1"};  // the points and the presence score
  auto some = Network::create(test::shipped_graph("pose_landmark_lite.tflite"), o);
  ASSERT_TRUE(some.ok()) << some.error();
  // BlazePose lite is 198 M multiply-adds with every head (its model card's figure).
  EXPECT_NEAR(static_cast<double>((*all)->multiply_adds()), 198e6, 2e6);
  EXPECT_LT((*some)->multiply_adds(), (*all)->multiply_adds() * 4 / 5);
  EXPECT_LT((*some)->operator_count(), (*all)->operator_count());
  EXPECT_EQ((*some)->output_count(), 2);
  EXPECT_EQ((*some)->output_shape(0), (std::vector<int>{1, 195}));
}

// A 1 x 5 x 5 x 3 input through a 3 x 3 convolution (2 outputs) of stride `stride`, its output
// declared `out_h` x `out_w`.
std::vector<std::uint8_t> conv3x3_model(bool same, int stride, int out_h, int out_w) {
  TinyTflite m;
  const int in = m.tensor({1, 5, 5, 3}, TinyTflite::kFloat32, 0, "input");
  const int w =
      m.tensor({2, 3, 3, 3}, TinyTflite::kFloat32, m.floats(std::vector<float>(54, 0.5f)), "w");
  const int out = m.tensor({1, out_h, out_w, 2}, TinyTflite::kFloat32, 0, "output");
  m.op(TinyTflite::kConv2d, {in, w}, {out}, TinyTflite::conv_options(same, stride));
  return m.finish({in}, {out});
}

Result<std::unique_ptr<Network>> network_of(const std::vector<std::uint8_t>& file) {
  auto g = read_tflite(file);
  if (!g.ok()) return Error{g.error()};
  return Network::create(std::move(*g), {});
}

TEST(Network, AcceptsTheOutputSizesTfliteDefinesForSameAndValidPadding) {
  // SAME: ceil(5 / 2) = 3; VALID: (5 - 3) / 2 + 1 = 2.
  for (auto [same, size] : {std::pair{true, 3}, std::pair{false, 2}}) {
    auto n = network_of(conv3x3_model(same, 2, size, size));
    ASSERT_TRUE(n.ok()) << n.error();
    std::fill((*n)->input(), (*n)->input() + 75, 1.0f);
    ASSERT_TRUE((*n)->run().ok());
    // The centre output sees the whole 3 x 3 x 3 window in both: 27 x 0.5.
    const auto o = (*n)->output(0);
    EXPECT_FLOAT_EQ(o[same ? 2 * 4 : 2 * 3], 13.5f);
  }
}

// XNNPACK (Debian 12's) sizes its buffers from the declared shapes and writes what an operator
// computes: a file whose shapes disagree would have it write past a buffer (a fuzz finding).
TEST(Network, RefusesAnOutputDeclaredOtherThanTheOperatorComputes) {
  auto n = network_of(conv3x3_model(false, 2, 3, 3));
  ASSERT_FALSE(n.ok());
  EXPECT_EQ(n.error(),
            "operator 0 (CONV_2D): computes [1,2,2,2] but its output is declared [1,3,3,2]");
  n = network_of(conv3x3_model(true, 0, 5, 5));
  ASSERT_FALSE(n.ok());
  EXPECT_EQ(n.error(),
            "operator 0 (CONV_2D): a stride, dilation, window or depth multiplier below 1");
}

TEST(Network, RefusesAnAdditionOfShapesThatDoNotBroadcast) {
  TinyTflite m;
  const int in = m.tensor({1, 3, 1}, TinyTflite::kFloat32, 0, "input");
  const int two = m.tensor({1, 2, 1}, TinyTflite::kFloat32, m.floats({1, 2}), "two");
  const int out = m.tensor({1, 3, 1}, TinyTflite::kFloat32, 0, "output");
  m.op(TinyTflite::kAdd, {in, two}, {out}, TinyTflite::add_options());
  auto n = network_of(m.finish({in}, {out}));
  ASSERT_FALSE(n.ok());
  EXPECT_EQ(n.error(), "operator 0 (ADD): its inputs [1,3,1] and [1,2,1] do not broadcast");
}

TEST(Network, AnUnknownOutputIsAnError) {
  NetworkOptions o;
  o.outputs = {"no_such_tensor"};
  auto n = Network::create(test::shipped_graph("pose_landmark_lite.tflite"), o);
  ASSERT_FALSE(n.ok());
  EXPECT_EQ(n.error(), "the model has no tensor named 'no_such_tensor'");
}

TEST(Network, GivesTheSameOutputOnOneThreadAndOnTwo) {
  NetworkOptions o;
  o.outputs = {"Identity", "Identity_1"};
  auto one = Network::create(test::shipped_graph("pose_landmark_lite.tflite"), o);
  o.threads = 2;
  auto two = Network::create(test::shipped_graph("pose_landmark_lite.tflite"), o);
  ASSERT_TRUE(one.ok() && two.ok());
  EXPECT_EQ((*two)->threads(), 2);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0, 1);
  const std::size_t n = 256 * 256 * 3;
  for (std::size_t i = 0; i < n; ++i) (*one)->input()[i] = (*two)->input()[i] = u(rng);
  ASSERT_TRUE((*one)->run().ok());
  ASSERT_TRUE((*two)->run().ok());
  const auto a = (*one)->output(0), b = (*two)->output(0);
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_NEAR(a[i], b[i], 1e-4f * (1 + std::abs(a[i]))) << i;
}

}  // namespace
}  // namespace mocap::keypoints
