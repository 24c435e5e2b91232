// Builds small TFLite model files for tests and fuzz seeds: buffers, tensors (dense or sparse),
// operators with their options, one subgraph, laid out slot by slot as the TFLite schema numbers
// its fields (what core keypoints/tflite_graph.cc reads). Header-only; uses FlatBuffers' builder.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <flatbuffers/flatbuffers.h>

namespace mocap::test {

struct TfliteField {
  int slot;
  std::int32_t value;
  int bytes;  // 1 or 4
};
struct TfliteOptions {
  std::uint8_t type = 0;  // BuiltinOptions union index (1: Conv2D, 10: Concatenation, 11: Add)
  std::vector<TfliteField> fields;
};
// A CSR sparsity of a rank-2 tensor: dense rows, compressed columns (uint8 indices).
struct TfliteCsr {
  std::vector<std::uint8_t> segments, indices;
};

class TinyTflite {
 public:
  using Field = TfliteField;
  using Options = TfliteOptions;
  using Csr = TfliteCsr;
  // TFLite numbers (schema.fbs).
  enum : int {
    kAdd = 0,
    kConcatenation = 2,
    kConv2d = 3,
    kDepthToSpace = 5,
    kDequantize = 6,
    kMul = 18,
    kReshape = 22,
    kPad = 34,
    kDensify = 124
  };
  enum : std::int8_t { kFloat32 = 0, kFloat16 = 1, kInt32 = 2 };
  TinyTflite() { buffers_.emplace_back(); }  // buffer 0: the empty one

  int buffer(std::vector<std::uint8_t> bytes) {
    buffers_.push_back(std::move(bytes));
    return static_cast<int>(buffers_.size() - 1);
  }
  int floats(const std::vector<float>& v) {
    std::vector<std::uint8_t> b(v.size() * 4);
    std::memcpy(b.data(), v.data(), b.size());
    return buffer(std::move(b));
  }
  int halves(const std::vector<float>& v) {
    std::vector<std::uint8_t> b(v.size() * 2);
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::uint16_t h = Eigen::half(v[i]).x;
      std::memcpy(b.data() + 2 * i, &h, 2);
    }
    return buffer(std::move(b));
  }
  int ints(const std::vector<std::int32_t>& v) {
    std::vector<std::uint8_t> b(v.size() * 4);
    std::memcpy(b.data(), v.data(), b.size());
    return buffer(std::move(b));
  }
  int tensor(std::vector<int> shape, std::int8_t type, int buffer_index, std::string name,
             const Csr* csr = nullptr) {
    tensors_.push_back({std::move(shape), type, buffer_index, std::move(name), csr ? *csr : Csr{},
                        csr != nullptr});
    return static_cast<int>(tensors_.size() - 1);
  }
  void op(int code, std::vector<int> inputs, std::vector<int> outputs, Options options = {}) {
    int index = -1;
    for (std::size_t i = 0; i < codes_.size(); ++i)
      if (codes_[i] == code) index = static_cast<int>(i);
    if (index < 0) {
      codes_.push_back(code);
      index = static_cast<int>(codes_.size() - 1);
    }
    ops_.push_back({index, std::move(inputs), std::move(outputs), std::move(options)});
  }
  static Options conv_options(bool same, int stride, int activation = 0) {
    return {1, {{0, same ? 0 : 1, 1}, {1, stride, 4}, {2, stride, 4}, {3, activation, 1}}};
  }
  static Options add_options(int activation = 0) { return {11, {{0, activation, 1}}}; }
  static Options concat_options(int axis) { return {10, {{0, axis, 4}, {1, 0, 1}}}; }

  std::vector<std::uint8_t> finish(const std::vector<int>& inputs,
                                   const std::vector<int>& outputs) {
    flatbuffers::FlatBufferBuilder b;
    using flatbuffers::Offset;
    using flatbuffers::uoffset_t;
    std::vector<Offset<void>> buffers;
    for (const auto& bytes : buffers_) {
      const auto data =
          bytes.empty() ? Offset<flatbuffers::Vector<std::uint8_t>>() : b.CreateVector(bytes);
      const uoffset_t start = b.StartTable();
      if (!bytes.empty()) b.AddOffset(slot(0), data);
      buffers.push_back(Offset<void>(b.EndTable(start)));
    }
    std::vector<Offset<void>> tensors;
    for (const Tensor& t : tensors_) {
      const auto shape = b.CreateVector(t.shape);
      const auto name = b.CreateString(t.name);
      Offset<void> sparsity;
      if (t.sparse) {
        const auto index_vector = [&](const std::vector<std::uint8_t>& v) {
          const auto values = b.CreateVector(v);
          const uoffset_t s = b.StartTable();
          b.AddOffset(slot(0), values);
          return Offset<void>(b.EndTable(s));
        };
        const auto segments = index_vector(t.csr.segments), indices = index_vector(t.csr.indices);
        uoffset_t s = b.StartTable();
        b.AddElement<std::int8_t>(slot(0), 0, -1);
        b.AddElement<std::int32_t>(slot(1), t.shape[0], -1);
        const Offset<void> dense(b.EndTable(s));
        s = b.StartTable();
        b.AddElement<std::int8_t>(slot(0), 1, -1);
        b.AddElement<std::uint8_t>(slot(2), 3, 0);  // Uint8Vector
        b.AddOffset(slot(3), segments);
        b.AddElement<std::uint8_t>(slot(4), 3, 0);
        b.AddOffset(slot(5), indices);
        const Offset<void> compressed(b.EndTable(s));
        const auto order = b.CreateVector(std::vector<std::int32_t>{0, 1});
        const auto dims = b.CreateVector(std::vector<Offset<void>>{dense, compressed});
        s = b.StartTable();
        b.AddOffset(slot(0), order);
        b.AddOffset(slot(2), dims);
        sparsity = Offset<void>(b.EndTable(s));
      }
      const uoffset_t start = b.StartTable();
      b.AddOffset(slot(0), shape);
      b.AddElement<std::int8_t>(slot(1), t.type, -1);
      b.AddElement<std::uint32_t>(slot(2), static_cast<std::uint32_t>(t.buffer), 0xFFFFFFFF);
      b.AddOffset(slot(3), name);
      if (t.sparse) b.AddOffset(slot(6), sparsity);
      tensors.push_back(Offset<void>(b.EndTable(start)));
    }
    std::vector<Offset<void>> ops;
    for (const Op& o : ops_) {
      const auto in = b.CreateVector(o.inputs), out = b.CreateVector(o.outputs);
      Offset<void> options;
      if (o.options.type != 0) {
        const uoffset_t s = b.StartTable();
        for (const Field& f : o.options.fields) {
          if (f.bytes == 1)
            b.AddElement<std::int8_t>(slot(f.slot), static_cast<std::int8_t>(f.value), -128);
          else
            b.AddElement<std::int32_t>(slot(f.slot), f.value, INT32_MIN);
        }
        options = Offset<void>(b.EndTable(s));
      }
      const uoffset_t start = b.StartTable();
      b.AddElement<std::uint32_t>(slot(0), static_cast<std::uint32_t>(o.code), 0xFFFFFFFF);
      b.AddOffset(slot(1), in);
      b.AddOffset(slot(2), out);
      if (o.options.type != 0) {
        b.AddElement<std::uint8_t>(slot(3), o.options.type, 0);
        b.AddOffset(slot(4), options);
      }
      ops.push_back(Offset<void>(b.EndTable(start)));
    }
    const auto tv = b.CreateVector(tensors), ov = b.CreateVector(ops);
    const auto iv = b.CreateVector(inputs), outv = b.CreateVector(outputs);
    uoffset_t start = b.StartTable();
    b.AddOffset(slot(0), tv);
    b.AddOffset(slot(1), iv);
    b.AddOffset(slot(2), outv);
    b.AddOffset(slot(3), ov);
    const Offset<void> subgraph(b.EndTable(start));
    std::vector<Offset<void>> codes;
    for (int c : codes_) {
      const uoffset_t s = b.StartTable();
      b.AddElement<std::int8_t>(slot(0), static_cast<std::int8_t>(c < 127 ? c : 127), -1);
      b.AddElement<std::int32_t>(slot(3), c, -1);
      codes.push_back(Offset<void>(b.EndTable(s)));
    }
    const auto cv = b.CreateVector(codes);
    const auto sv = b.CreateVector(std::vector<Offset<void>>{subgraph});
    const auto bv = b.CreateVector(buffers);
    start = b.StartTable();
    b.AddElement<std::uint32_t>(slot(0), 3, 0);
    b.AddOffset(slot(1), cv);
    b.AddOffset(slot(2), sv);
    b.AddOffset(slot(4), bv);
    b.Finish(Offset<void>(b.EndTable(start)), "TFL3");
    return std::vector<std::uint8_t>(b.GetBufferPointer(), b.GetBufferPointer() + b.GetSize());
  }

 private:
  static flatbuffers::voffset_t slot(int i) {
    return static_cast<flatbuffers::voffset_t>(4 + 2 * i);
  }
  struct Tensor {
    std::vector<int> shape;
    std::int8_t type;
    int buffer;
    std::string name;
    Csr csr;
    bool sparse;
  };
  struct Op {
    int code;
    std::vector<int> inputs, outputs;
    Options options;
  };
  std::vector<std::vector<std::uint8_t>> buffers_;
  std::vector<Tensor> tensors_;
  std::vector<Op> ops_;
  std::vector<int> codes_;
};

}  // namespace mocap::test
