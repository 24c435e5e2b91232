// Reading .tflite files: the shipped networks, weights converted and densified, and bad files.
#include "mocap/core/keypoints/tflite_graph.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "keypoint_models.h"
#include "tiny_models.h"

namespace mocap::keypoints {
namespace {

using test::TinyTflite;

int count(const Graph& g, OpKind kind) {
  return static_cast<int>(
      std::count_if(g.ops.begin(), g.ops.end(), [&](const GraphOp& o) { return o.kind == kind; }));
}

TEST(TfliteGraph, ReadsTheShippedLandmarkNetworkWithItsFiveHeads) {
  const Graph g = test::shipped_graph("pose_landmark_lite.tflite");
  ASSERT_EQ(g.inputs.size(), 1u);
  EXPECT_EQ(g.tensors[static_cast<std::size_t>(g.inputs[0])].shape,
            (std::vector<int>{1, 256, 256, 3}));
  ASSERT_EQ(g.outputs.size(), 5u);
  EXPECT_EQ(g.tensors[static_cast<std::size_t>(g.outputs[0])].shape, (std::vector<int>{1, 195}));
  EXPECT_EQ(g.tensors[static_cast<std::size_t>(g.outputs[1])].shape, (std::vector<int>{1, 1}));
  // Its 176 DEQUANTIZE operators are folded into fp32 constants: 129 operators are left.
  EXPECT_EQ(g.ops.size(), 129u);
  EXPECT_EQ(count(g, OpKind::conv_2d), 54);
  EXPECT_EQ(count(g, OpKind::depthwise_conv_2d), 34);
  for (const GraphOp& op : g.ops)
    if (op.kind == OpKind::conv_2d) {
      const GraphTensor& w = g.tensors[static_cast<std::size_t>(op.inputs[1])];
      ASSERT_EQ(w.values.size(), w.elements()) << w.name;
      EXPECT_TRUE(
          std::all_of(w.values.begin(), w.values.end(), [](float v) { return std::isfinite(v); }));
    }
}

TEST(TfliteGraph, ReadsTheShippedDetectorAndDensifiesItsSparseWeights) {
  const Graph g = test::shipped_graph("pose_detection.tflite");
  EXPECT_EQ(g.tensors[static_cast<std::size_t>(g.inputs[0])].shape,
            (std::vector<int>{1, 224, 224, 3}));
  EXPECT_EQ(g.ops.size(), 109u);  // 144 DEQUANTIZE and 38 DENSIFY folded
  EXPECT_EQ(count(g, OpKind::concatenation), 2);
  EXPECT_EQ(count(g, OpKind::depth_to_space), 3);
  // A pruned 1x1 filter: dense now, with the zeros the pruning left.
  int sparse_filters = 0;
  for (const GraphOp& op : g.ops) {
    if (op.kind != OpKind::conv_2d) continue;
    const GraphTensor& w = g.tensors[static_cast<std::size_t>(op.inputs[1])];
    ASSERT_EQ(w.values.size(), w.elements());
    const auto zeros = std::count(w.values.begin(), w.values.end(), 0.0f);
    sparse_filters += zeros * 4 > static_cast<long>(w.values.size());
  }
  EXPECT_GE(sparse_filters, 20);
}

TEST(TfliteGraph, DensifiesACompressedRowConstantAndConvertsItsHalves) {
  // Rows [1.5 0 -2] and [0 0.25 0]: row 0 keeps columns 0 and 2, row 1 column 1.
  const auto bytes = test::sparse_conv_model();
  auto g = read_tflite(bytes);
  ASSERT_TRUE(g.ok()) << g.error();
  ASSERT_EQ(g->ops.size(), 1u);
  const GraphTensor& w = g->tensors[static_cast<std::size_t>(g->ops[0].inputs[1])];
  EXPECT_EQ(w.values, (std::vector<float>{1.5f, 0.0f, -2.0f, 0.0f, 0.25f, 0.0f}));
  EXPECT_EQ(w.shape, (std::vector<int>{2, 1, 1, 3}));
}

TEST(TfliteGraph, RefusesSparseIndicesOutsideTheTensor) {
  const auto bytes = test::sparse_conv_model({{0, 2, 3}, {0, 7, 1}}, {1.5f, -2.0f, 0.25f});
  auto g = read_tflite(bytes);
  ASSERT_FALSE(g.ok());
  EXPECT_NE(g.error().find("tensor 1: a sparse index is outside the tensor"), std::string::npos)
      << g.error();
}

TEST(TfliteGraph, RefusesSparseDataShorterThanItsIndices) {
  const auto bytes = test::sparse_conv_model({{0, 2, 3}, {0, 2, 1}}, {1.5f, -2.0f});
  auto g = read_tflite(bytes);
  ASSERT_FALSE(g.ok());
  EXPECT_NE(g.error().find("shorter than its indices"), std::string::npos) << g.error();
}

TEST(TfliteGraph, NamesAnOperatorItDoesNotSupport) {
  TinyTflite m;
  const int a = m.tensor({1, 4}, TinyTflite::kFloat32, 0, "a");
  const int b = m.tensor({1, 4}, TinyTflite::kFloat32, 0, "b");
  m.op(TinyTflite::kMul, {a, a}, {b});
  auto g = read_tflite(m.finish({a}, {b}));
  ASSERT_FALSE(g.ok());
  EXPECT_EQ(g.error(), "operator 0: operator code 18 (MUL) is not supported");
}

TEST(TfliteGraph, NamesATensorIndexThatDoesNotExist) {
  TinyTflite m;
  const int a = m.tensor({1, 4}, TinyTflite::kFloat32, 0, "a");
  m.op(TinyTflite::kAdd, {a, 7}, {a}, TinyTflite::add_options());
  auto g = read_tflite(m.finish({a}, {a}));
  ASSERT_FALSE(g.ok());
  EXPECT_EQ(g.error(), "operator 0: names tensor 7, which does not exist");
}

// XNNPACK runs operators in order and asserts that each value has one producer: the reader
// checks both, so no file reaches it otherwise.
TEST(TfliteGraph, RefusesATensorWrittenByTwoOperators) {
  TinyTflite m;
  const int a = m.tensor({1, 4}, TinyTflite::kFloat32, 0, "a");
  const int b = m.tensor({1, 4}, TinyTflite::kFloat32, 0, "b");
  m.op(TinyTflite::kAdd, {a, a}, {b}, TinyTflite::add_options());
  m.op(TinyTflite::kAdd, {b, b}, {b}, TinyTflite::add_options());
  auto g = read_tflite(m.finish({a}, {b}));
  ASSERT_FALSE(g.ok());
  EXPECT_EQ(g.error(), "operator 1: writes tensor 1, which the input or an earlier operator wrote");
}

TEST(TfliteGraph, RefusesAnOperatorReadingATensorBeforeItIsWritten) {
  TinyTflite m;
  const int a = m.tensor({1, 4}, TinyTflite::kFloat32, 0, "a");
  const int b = m.tensor({1, 4}, TinyTflite::kFloat32, 0, "b");
  const int c = m.tensor({1, 4}, TinyTflite::kFloat32, 0, "c");
  m.op(TinyTflite::kAdd, {a, c}, {b}, TinyTflite::add_options());
  m.op(TinyTflite::kAdd, {a, a}, {c}, TinyTflite::add_options());
  auto g = read_tflite(m.finish({a}, {b}));
  ASSERT_FALSE(g.ok());
  EXPECT_EQ(g.error(), "operator 0: reads tensor 2 before any operator writes it");
}

TEST(TfliteGraph, RefusesWhatIsNotAModel) {
  EXPECT_EQ(read_tflite({}).error(), "not a TFLite model (no TFL3 identifier)");
  const std::string text = "this is not a model at all";
  auto g = read_tflite(std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
  EXPECT_EQ(g.error(), "not a TFLite model (no TFL3 identifier)");
}

TEST(TfliteGraph, RefusesEveryTruncationOfTheShippedNetwork) {
  const auto bytes = test::file_bytes(test::model_path("pose_landmark_lite.tflite"));
  ASSERT_GT(bytes.size(), 1000000u);
  for (std::size_t size :
       {std::size_t{8}, std::size_t{100}, std::size_t{4096}, bytes.size() / 2, bytes.size() - 1}) {
    auto g = read_tflite(std::span(bytes.data(), size));
    EXPECT_FALSE(g.ok()) << size << " bytes read as a model";
  }
}

TEST(TfliteGraph, CorruptedBytesGiveAnErrorOrAConsistentGraphNeverACrash) {
  const auto good = test::sparse_conv_model();
  std::mt19937 rng(19);
  int errors = 0;
  for (int trial = 0; trial < 500; ++trial) {
    auto bytes = good;
    for (int k = 0; k < 3; ++k) bytes[rng() % bytes.size()] = static_cast<std::uint8_t>(rng());
    auto g = read_tflite(bytes);
    if (!g.ok()) {
      ++errors;
      EXPECT_FALSE(g.error().empty());
      continue;
    }
    for (const GraphOp& op : g->ops)
      for (int t : op.inputs) EXPECT_LT(t, static_cast<int>(g->tensors.size()));
  }
  EXPECT_GT(errors, 100);  // most corruptions are caught, by the verifier or our checks
}

// The tflite fuzz target's seeds are these models, byte for byte (MOCAP_WRITE_FUZZ_SEEDS=DIR
// writes them there).
TEST(TfliteGraph, TheFuzzSeedsAreTheTinyModels) {
  const std::pair<const char*, std::vector<std::uint8_t>> seeds[] = {
      {"sparse_conv.tflite", test::sparse_conv_model()},
      {"dense_conv.tflite", test::dense_conv_model()},
      {"two_heads.tflite", test::two_heads_model()},
  };
  const char* out = std::getenv("MOCAP_WRITE_FUZZ_SEEDS");
  for (const auto& [name, bytes] : seeds) {
    EXPECT_TRUE(read_tflite(bytes).ok()) << name;
    const std::string path = std::string(MOCAP_SOURCE_DIR) + "/fuzz/seeds/tflite/" + name;
    if (out) {
      std::ofstream(std::string(out) + "/" + name, std::ios::binary)
          .write(reinterpret_cast<const char*>(bytes.data()),
                 static_cast<std::streamsize>(bytes.size()));
      continue;
    }
    EXPECT_EQ(test::file_bytes(path), bytes)
        << path << " is not what tests/support/tiny_models.h builds";
  }
}

}  // namespace
}  // namespace mocap::keypoints
