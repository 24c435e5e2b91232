// Inputs that the fuzz targets (fuzz/) once found mishandled, kept in tests/fixtures/fuzz/<target>/
// (scripts/fuzz replays them too). Each test says what went wrong and checks the clear error.
#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mocap/core/keypoints/network.h"
#include "mocap/core/keypoints/tflite_graph.h"
#include "mocap/core/pose_prior.h"
#include "mocap/core/tracking/cell_masks.h"
#include "mocap/core/tracking/tracker.h"

namespace {

std::vector<std::uint8_t> read_fixture(const std::string& name) {
  std::ifstream in(std::string(MOCAP_FIXTURES_DIR) + "/fuzz/" + name, std::ios::binary);
  EXPECT_TRUE(in.good()) << name;
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A prior with a valid checksum and a nonzero reserved header field parsed, and serialized back
// to different bytes (the reserved field was ignored, then written as 0).
TEST(FuzzRegressions, PosePriorWithNonzeroReservedFieldIsRefusedByName) {
  const auto bytes = read_fixture("pose_prior/reserved_field_nonzero.bin");
  ASSERT_EQ(bytes.size(), 368U);
  const auto prior = mocap::PosePrior::parse(bytes);
  ASSERT_FALSE(prior.ok());
  EXPECT_NE(prior.error().find("reserved field is 9"), std::string::npos) << prior.error();
}

// tests/fixtures/fuzz/tracker/two_pixel_wide_frame.bin: a tracker set up for 2 x 48 frames (which
// create() allows) has cell masks one cell wide, and dilate3x3 read the cell left of each row's
// only cell: a heap overflow at the first row (ASan), a neighbour's value elsewhere.
TEST(FuzzRegressions, DilateOfAOneCellWideMaskReadsOnlyItsOwnCells) {
  // A column of three empty cells between two set bytes that are not part of the mask.
  std::uint8_t buffer[5] = {1, 0, 0, 0, 1};
  std::uint8_t dst[3] = {9, 9, 9}, tmp[3] = {};
  mocap::tracking::dilate3x3(buffer + 1, dst, tmp, 1, 3);
  EXPECT_EQ(dst[0], 0);
  EXPECT_EQ(dst[1], 0);
  EXPECT_EQ(dst[2], 0);
}

TEST(FuzzRegressions, TrackerTracksATwoPixelWideFrame) {
  mocap::tracking::TrackerConfig config;
  config.width = 2;
  config.height = 48;
  auto tracker = mocap::tracking::Tracker::create(config, mocap::tracking::SkinModel{});
  ASSERT_TRUE(tracker.ok()) << tracker.error();
  const std::vector<std::uint8_t> pixels(3 * 2 * 48, 200);
  mocap::tracking::TrackedFrame out;
  const auto view =
      mocap::tracking::packed_view(mocap::tracking::PixelFormat::bgr, pixels.data(), 2, 48);
  EXPECT_TRUE((*tracker)->track(view, out).ok());
  EXPECT_TRUE((*tracker)->track(view, out).ok());
}

// tests/fixtures/fuzz/tflite/conv_output_smaller_than_computed.tflite: a convolution whose input
// is declared with batch 15105 and its output with batch 1. XNNPACK sizes each value from the
// declared dims and writes what the operator computes: a heap overflow when the network ran.
TEST(FuzzRegressions, AConvolutionDeclaredSmallerThanItComputesIsRefused) {
  auto graph = mocap::keypoints::read_tflite(
      read_fixture("tflite/conv_output_smaller_than_computed.tflite"));
  ASSERT_TRUE(graph.ok()) << graph.error();
  auto network = mocap::keypoints::Network::create(std::move(*graph), {});
  ASSERT_FALSE(network.ok());
  EXPECT_EQ(network.error(),
            "operator 0 (CONV_2D): computes [15105,2,2,2] but its output is declared [1,2,2,2]");
}

// tests/fixtures/fuzz/tflite/tensor_written_twice.tflite: two operators write one tensor, which
// XNNPACK's runtime asserts against (an abort when the network was made).
TEST(FuzzRegressions, ATensorWrittenByTwoOperatorsIsRefused) {
  auto graph = mocap::keypoints::read_tflite(read_fixture("tflite/tensor_written_twice.tflite"));
  ASSERT_FALSE(graph.ok());
  EXPECT_EQ(graph.error(),
            "operator 1: writes tensor 2, which the input or an earlier operator wrote");
}

// tests/fixtures/fuzz/tflite/add_with_six_inputs.tflite and logistic_with_two_inputs.tflite: an
// operator listing more inputs than it has. The graph counted the extra ones as needed, XNNPACK
// (given only the real ones) left a value nobody reads without memory, and asserted setting up
// the operator writing it (an abort).
TEST(FuzzRegressions, AnOperatorWithMoreInputsThanItTakesIsRefused) {
  auto add = mocap::keypoints::read_tflite(read_fixture("tflite/add_with_six_inputs.tflite"));
  ASSERT_FALSE(add.ok());
  EXPECT_EQ(add.error(), "operator 2: ADD takes 2 inputs, not 6");
  auto logistic =
      mocap::keypoints::read_tflite(read_fixture("tflite/logistic_with_two_inputs.tflite"));
  ASSERT_FALSE(logistic.ok());
  EXPECT_EQ(logistic.error(), "operator 1: LOGISTIC takes 1 input, not 2");
}

// tests/fixtures/fuzz/tflite/reshape_to_a_computed_shape.tflite: RESHAPEs whose new shape (input
// 1) is the input or another operator's output. The engine takes a reshape's shape as numbers, so
// the operator computing it wrote a value nobody read: XNNPACK gave it no memory and asserted
// setting up that operator (an abort in the CI smoke run).
TEST(FuzzRegressions, AReshapeToAComputedShapeIsRefused) {
  auto graph =
      mocap::keypoints::read_tflite(read_fixture("tflite/reshape_to_a_computed_shape.tflite"));
  ASSERT_FALSE(graph.ok());
  EXPECT_EQ(graph.error(), "operator 0: RESHAPE's new shape (input 1) is not an int32 constant");
}

}  // namespace
