// A TensorFlow Lite model file (.tflite, a FlatBuffer) read into a plain graph of float tensors
// and operators, ready to be mapped onto an inference engine (network.h). Only what the shipped
// pose networks use is read; anything else is refused by name. Constant weights stored as fp16
// behind DEQUANTIZE, or sparse behind DENSIFY, are converted to dense fp32 here, so the graph has
// neither operator. The bytes are untrusted: every offset and size is checked (the FlatBuffers
// verifier, then our own checks of shapes and indices); a bad file is an Error, never a crash.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "mocap/core/result.h"

namespace mocap::keypoints {

enum class OpKind : std::uint8_t {
  add,
  conv_2d,
  depthwise_conv_2d,
  max_pool_2d,
  average_pool_2d,
  pad,
  reshape,
  resize_bilinear,
  logistic,
  concatenation,
  depth_to_space,
};
const char* op_name(OpKind kind);

enum class Activation : std::uint8_t { none, relu, relu_n1_to_1, relu6 };

struct OpOptions {
  bool same_padding = false;  // TensorFlow SAME, else VALID
  int stride_w = 1, stride_h = 1;
  int dilation_w = 1, dilation_h = 1;
  int filter_w = 1, filter_h = 1;  // pooling window
  int depth_multiplier = 1;
  int block_size = 1;                                      // depth_to_space
  int axis = 0;                                            // concatenation (non-negative)
  bool align_corners = false, half_pixel_centers = false;  // resize_bilinear
  Activation activation = Activation::none;
};

// How the file stores a tensor's elements. Float16 constants are read as float32 values.
enum class ElementType : std::uint8_t { float32, float16, int32 };

struct GraphTensor {
  std::string name;
  std::vector<int> shape;
  ElementType type = ElementType::float32;
  // Constants only: float data (weights, biases, converted from fp16 where stored so), or int32
  // data (paddings, shapes); both empty for activations.
  std::vector<float> values;
  std::vector<std::int32_t> int_values;
  bool constant() const { return !values.empty() || !int_values.empty(); }
  std::size_t elements() const;
};

struct GraphOp {
  OpKind kind;
  std::vector<int> inputs, outputs;  // tensor indices; -1 for an absent optional input
  OpOptions options;
};

struct Graph {
  std::vector<GraphTensor> tensors;
  std::vector<GraphOp> ops;  // in execution order
  std::vector<int> inputs, outputs;
  // The tensor named `name`, or -1.
  int find(const std::string& name) const;
};

// Parses and checks a .tflite file's bytes (the first subgraph). Errors say what is wrong
// ("not a TFLite model", "operator 12 (CUSTOM) is not supported", "tensor 5: ...").
Result<Graph> read_tflite(std::span<const std::uint8_t> bytes);

}  // namespace mocap::keypoints
