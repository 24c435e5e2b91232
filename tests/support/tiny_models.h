// Small TFLite models for tests and the tflite fuzz target's seeds (fuzz/seeds/tflite/), built
// with tiny_tflite.h.
#pragma once

#include "tiny_tflite.h"

namespace mocap::test {

// A 1x2x2x3 input through a 1x1 convolution (2 outputs, bias 0.5 and -0.5, SAME) whose fp16
// filter [2, 3] is stored sparse (CSR: `csr`, its stored values `stored`), behind DENSIFY and
// DEQUANTIZE as in the shipped detector.
inline std::vector<std::uint8_t> sparse_conv_model(TinyTflite::Csr csr,
                                                   const std::vector<float>& stored) {
  TinyTflite m;
  const int in = m.tensor({1, 2, 2, 3}, TinyTflite::kFloat32, 0, "input");
  const int w16 = m.tensor({2, 3}, TinyTflite::kFloat16, m.halves(stored), "w16", &csr);
  const int wd = m.tensor({2, 3}, TinyTflite::kFloat16, 0, "w_dense16");
  const int w = m.tensor({2, 1, 1, 3}, TinyTflite::kFloat32, 0, "w");
  const int b = m.tensor({2}, TinyTflite::kFloat32, m.floats({0.5f, -0.5f}), "bias");
  const int out = m.tensor({1, 2, 2, 2}, TinyTflite::kFloat32, 0, "output");
  m.op(TinyTflite::kDensify, {w16}, {wd});
  m.op(TinyTflite::kDequantize, {wd}, {w});
  m.op(TinyTflite::kConv2d, {in, w, b}, {out}, TinyTflite::conv_options(true, 1));
  return m.finish({in}, {out});
}
// Rows [1.5 0 -2] and [0 0.25 0].
inline std::vector<std::uint8_t> sparse_conv_model() {
  return sparse_conv_model({{0, 2, 3}, {0, 2, 1}}, {1.5f, -2.0f, 0.25f});
}

// out = relu(bias + w in): a 1x1 convolution with fp32 weights, as computed by hand in tests.
inline std::vector<std::uint8_t> dense_conv_model() {
  TinyTflite m;
  const int in = m.tensor({1, 2, 2, 3}, TinyTflite::kFloat32, 0, "input");
  const int w = m.tensor({2, 1, 1, 3}, TinyTflite::kFloat32, m.floats({1, 0, -2, 0, 0.5f, 0}), "w");
  const int b = m.tensor({2}, TinyTflite::kFloat32, m.floats({0.5f, -0.5f}), "bias");
  const int out = m.tensor({1, 2, 2, 2}, TinyTflite::kFloat32, 0, "output");
  m.op(TinyTflite::kConv2d, {in, w, b}, {out}, TinyTflite::conv_options(true, 1, /*relu=*/1));
  return m.finish({in}, {out});
}

// Two heads of a [1, 3, 1] input (in + in, in + 1) concatenated along axis 1, as the detector's.
inline std::vector<std::uint8_t> two_heads_model() {
  TinyTflite m;
  const int in = m.tensor({1, 3, 1}, TinyTflite::kFloat32, 0, "input");
  const int a = m.tensor({1, 3, 1}, TinyTflite::kFloat32, 0, "a");
  const int c = m.tensor({1, 3, 1}, TinyTflite::kFloat32, 0, "c");
  const int one = m.tensor({1}, TinyTflite::kFloat32, m.floats({1.0f}), "one");
  const int out = m.tensor({1, 6, 1}, TinyTflite::kFloat32, 0, "joined");
  m.op(TinyTflite::kAdd, {in, in}, {a}, TinyTflite::add_options());
  m.op(TinyTflite::kAdd, {in, one}, {c}, TinyTflite::add_options());
  m.op(TinyTflite::kConcatenation, {a, c}, {out}, TinyTflite::concat_options(1));
  return m.finish({in}, {out});
}

}  // namespace mocap::test
