// Reading a .tflite FlatBuffer: the tables and fields of the TFLite schema that the pose networks
// use, read through FlatBuffers' table and verifier API (field slots as in TensorFlow's
// tensorflow/lite/schema/schema.fbs), then folded into a Graph of dense fp32 constants.
#include "mocap/core/keypoints/tflite_graph.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <utility>

#include <Eigen/Core>
#include <flatbuffers/flatbuffers.h>

namespace mocap::keypoints {
namespace {

using flatbuffers::Offset;
using flatbuffers::String;
using flatbuffers::Table;
using flatbuffers::Vector;
using flatbuffers::Verifier;
using flatbuffers::voffset_t;

// A field's vtable offset from its slot in the schema (the order of declaration).
constexpr voffset_t slot(int i) { return static_cast<voffset_t>(4 + 2 * i); }

// Bounds on what a model may ask for, so a hostile file cannot make us allocate without limit.
constexpr std::size_t kMaxTensorElements = std::size_t{1} << 24;  // 64 MB of fp32
constexpr int kMaxRank = 6;

// Schema numbers (TFLite BuiltinOperator, BuiltinOptions, TensorType, ...).
namespace builtin {
constexpr int add = 0, average_pool_2d = 1, concatenation = 2, conv_2d = 3, depthwise_conv_2d = 4,
              depth_to_space = 5, dequantize = 6, logistic = 14, max_pool_2d = 17, reshape = 22,
              resize_bilinear = 23, pad = 34, densify = 124;
}
namespace options_type {
constexpr std::uint8_t conv_2d = 1, depthwise_conv_2d = 2, pool_2d = 5, concatenation = 10,
                       add = 11, resize_bilinear = 15, depth_to_space = 94;
}
namespace tensor_type {
constexpr std::int8_t float32 = 0, float16 = 1, int32 = 2;
}

// The tables we read. Each `verify` checks the fields we use; accessors assume a verified table.
struct OptionsTable : Table {
  // Each kind's scalar fields in slot order, by size in bytes (only the kinds we read).
  static std::span<const std::uint8_t> field_sizes(std::uint8_t type) {
    static constexpr std::uint8_t conv[] = {1, 4, 4, 1, 4, 4}, depthwise[] = {1, 4, 4, 4, 1, 4, 4},
                                  pool[] = {1, 4, 4, 4, 4, 1}, concat[] = {4, 1}, add[] = {1, 1},
                                  resize[] = {4, 4, 1, 1}, depth_to_space[] = {4};
    switch (type) {
      case options_type::conv_2d: return conv;
      case options_type::depthwise_conv_2d: return depthwise;
      case options_type::pool_2d: return pool;
      case options_type::concatenation: return concat;
      case options_type::add: return add;
      case options_type::resize_bilinear: return resize;
      case options_type::depth_to_space: return depth_to_space;
      default: return {};
    }
  }
  bool Verify(Verifier& v, std::uint8_t type) const {
    if (!VerifyTableStart(v)) return false;
    const auto sizes = field_sizes(type);
    for (std::size_t i = 0; i < sizes.size(); ++i) {
      const auto f = slot(static_cast<int>(i));
      if (!(sizes[i] == 1 ? VerifyField<std::uint8_t>(v, f, 1)
                          : VerifyField<std::int32_t>(v, f, 4)))
        return false;
    }
    return v.EndTable();
  }
  template <typename T>
  T get(int i, T fallback) const {
    return GetField<T>(slot(i), fallback);
  }
};

struct IndexVectorTable : Table {  // Int32Vector (type 1), Uint16Vector (2), Uint8Vector (3)
  template <typename T>
  const Vector<T>* values() const {
    return GetPointer<const Vector<T>*>(slot(0));
  }
  bool Verify(Verifier& v, std::uint8_t type) const {
    if (!VerifyTableStart(v) || !VerifyOffset(v, slot(0))) return false;
    const bool ok = type == 1   ? v.VerifyVector(values<std::int32_t>())
                    : type == 2 ? v.VerifyVector(values<std::uint16_t>())
                                : v.VerifyVector(values<std::uint8_t>());
    return ok && v.EndTable();
  }
  std::size_t size(std::uint8_t type) const {
    const auto* raw = values<std::uint8_t>();  // the length prefix counts elements of any type
    (void)type;
    return raw ? raw->size() : 0;
  }
  // Entry i (i < size); a negative int32 reads as "past any dimension".
  std::size_t at(std::uint8_t type, std::size_t i) const {
    const auto k = static_cast<flatbuffers::uoffset_t>(i);
    switch (type) {
      case 1: {
        const std::int32_t x = values<std::int32_t>()->Get(k);
        return x < 0 ? std::numeric_limits<std::size_t>::max() : static_cast<std::size_t>(x);
      }
      case 2: return values<std::uint16_t>()->Get(k);
      default: return values<std::uint8_t>()->Get(k);
    }
  }
};

struct DimensionMetadataTable : Table {
  std::int8_t format() const { return GetField<std::int8_t>(slot(0), 0); }
  int dense_size() const { return GetField<std::int32_t>(slot(1), 0); }
  std::uint8_t segments_type() const { return GetField<std::uint8_t>(slot(2), 0); }
  const IndexVectorTable* segments() const { return GetPointer<const IndexVectorTable*>(slot(3)); }
  std::uint8_t indices_type() const { return GetField<std::uint8_t>(slot(4), 0); }
  const IndexVectorTable* indices() const { return GetPointer<const IndexVectorTable*>(slot(5)); }
  bool Verify(Verifier& v) const {
    return VerifyTableStart(v) && VerifyField<std::int8_t>(v, slot(0), 1) &&
           VerifyField<std::int32_t>(v, slot(1), 4) && VerifyField<std::uint8_t>(v, slot(2), 1) &&
           VerifyOffset(v, slot(3)) && (!segments() || segments()->Verify(v, segments_type())) &&
           VerifyField<std::uint8_t>(v, slot(4), 1) && VerifyOffset(v, slot(5)) &&
           (!indices() || indices()->Verify(v, indices_type())) && v.EndTable();
  }
};

struct SparsityTable : Table {
  const Vector<std::int32_t>* traversal_order() const {
    return GetPointer<const Vector<std::int32_t>*>(slot(0));
  }
  const Vector<std::int32_t>* block_map() const {
    return GetPointer<const Vector<std::int32_t>*>(slot(1));
  }
  const Vector<Offset<DimensionMetadataTable>>* dims() const {
    return GetPointer<const Vector<Offset<DimensionMetadataTable>>*>(slot(2));
  }
  bool Verify(Verifier& v) const {
    if (!VerifyTableStart(v) || !VerifyOffset(v, slot(0)) || !v.VerifyVector(traversal_order()) ||
        !VerifyOffset(v, slot(1)) || !v.VerifyVector(block_map()) || !VerifyOffset(v, slot(2)) ||
        !v.VerifyVector(dims()))
      return false;
    if (dims())
      for (const auto* d : *dims())
        if (!d || !d->Verify(v)) return false;
    return v.EndTable();
  }
};

struct TensorTable : Table {
  const Vector<std::int32_t>* shape() const {
    return GetPointer<const Vector<std::int32_t>*>(slot(0));
  }
  std::int8_t type() const { return GetField<std::int8_t>(slot(1), 0); }
  std::uint32_t buffer() const { return GetField<std::uint32_t>(slot(2), 0); }
  const String* name() const { return GetPointer<const String*>(slot(3)); }
  const SparsityTable* sparsity() const { return GetPointer<const SparsityTable*>(slot(6)); }
  bool Verify(Verifier& v) const {
    return VerifyTableStart(v) && VerifyOffset(v, slot(0)) && v.VerifyVector(shape()) &&
           VerifyField<std::int8_t>(v, slot(1), 1) && VerifyField<std::uint32_t>(v, slot(2), 4) &&
           VerifyOffset(v, slot(3)) && v.VerifyString(name()) && VerifyOffset(v, slot(6)) &&
           (!sparsity() || sparsity()->Verify(v)) && v.EndTable();
  }
};

struct OperatorTable : Table {
  std::uint32_t opcode_index() const { return GetField<std::uint32_t>(slot(0), 0); }
  const Vector<std::int32_t>* inputs() const {
    return GetPointer<const Vector<std::int32_t>*>(slot(1));
  }
  const Vector<std::int32_t>* outputs() const {
    return GetPointer<const Vector<std::int32_t>*>(slot(2));
  }
  std::uint8_t options_type() const { return GetField<std::uint8_t>(slot(3), 0); }
  const OptionsTable* options() const { return GetPointer<const OptionsTable*>(slot(4)); }
  bool Verify(Verifier& v) const {
    return VerifyTableStart(v) && VerifyField<std::uint32_t>(v, slot(0), 4) &&
           VerifyOffset(v, slot(1)) && v.VerifyVector(inputs()) && VerifyOffset(v, slot(2)) &&
           v.VerifyVector(outputs()) && VerifyField<std::uint8_t>(v, slot(3), 1) &&
           VerifyOffset(v, slot(4)) && (!options() || options()->Verify(v, options_type())) &&
           v.EndTable();
  }
};

struct OperatorCodeTable : Table {
  // Old files keep the code in an int8 field; newer ones add an int32 field (the larger wins).
  int code() const {
    return std::max<int>(GetField<std::int8_t>(slot(0), 0), GetField<std::int32_t>(slot(3), 0));
  }
  bool Verify(Verifier& v) const {
    return VerifyTableStart(v) && VerifyField<std::int8_t>(v, slot(0), 1) &&
           VerifyField<std::int32_t>(v, slot(3), 4) && v.EndTable();
  }
};

struct SubGraphTable : Table {
  const Vector<Offset<TensorTable>>* tensors() const {
    return GetPointer<const Vector<Offset<TensorTable>>*>(slot(0));
  }
  const Vector<std::int32_t>* inputs() const {
    return GetPointer<const Vector<std::int32_t>*>(slot(1));
  }
  const Vector<std::int32_t>* outputs() const {
    return GetPointer<const Vector<std::int32_t>*>(slot(2));
  }
  const Vector<Offset<OperatorTable>>* operators() const {
    return GetPointer<const Vector<Offset<OperatorTable>>*>(slot(3));
  }
  bool Verify(Verifier& v) const {
    if (!VerifyTableStart(v) || !VerifyOffset(v, slot(0)) || !v.VerifyVector(tensors()) ||
        !VerifyOffset(v, slot(1)) || !v.VerifyVector(inputs()) || !VerifyOffset(v, slot(2)) ||
        !v.VerifyVector(outputs()) || !VerifyOffset(v, slot(3)) || !v.VerifyVector(operators()))
      return false;
    if (tensors())
      for (const auto* t : *tensors())
        if (!t || !t->Verify(v)) return false;
    if (operators())
      for (const auto* o : *operators())
        if (!o || !o->Verify(v)) return false;
    return v.EndTable();
  }
};

struct BufferTable : Table {
  const Vector<std::uint8_t>* data() const {
    return GetPointer<const Vector<std::uint8_t>*>(slot(0));
  }
  // Large models keep the data after the FlatBuffer: offset from the file's start, and size.
  std::uint64_t offset() const { return GetField<std::uint64_t>(slot(1), 0); }
  std::uint64_t size() const { return GetField<std::uint64_t>(slot(2), 0); }
  bool Verify(Verifier& v) const {
    return VerifyTableStart(v) && VerifyOffset(v, slot(0)) && v.VerifyVector(data()) &&
           VerifyField<std::uint64_t>(v, slot(1), 8) && VerifyField<std::uint64_t>(v, slot(2), 8) &&
           v.EndTable();
  }
};

struct ModelTable : Table {
  const Vector<Offset<OperatorCodeTable>>* operator_codes() const {
    return GetPointer<const Vector<Offset<OperatorCodeTable>>*>(slot(1));
  }
  const Vector<Offset<SubGraphTable>>* subgraphs() const {
    return GetPointer<const Vector<Offset<SubGraphTable>>*>(slot(2));
  }
  const Vector<Offset<BufferTable>>* buffers() const {
    return GetPointer<const Vector<Offset<BufferTable>>*>(slot(4));
  }
  bool Verify(Verifier& v) const {
    if (!VerifyTableStart(v) || !VerifyOffset(v, slot(1)) || !v.VerifyVector(operator_codes()) ||
        !VerifyOffset(v, slot(2)) || !v.VerifyVector(subgraphs()) || !VerifyOffset(v, slot(4)) ||
        !v.VerifyVector(buffers()))
      return false;
    for (const auto* vec : {operator_codes()})
      if (vec)
        for (const auto* c : *vec)
          if (!c || !c->Verify(v)) return false;
    if (subgraphs())
      for (const auto* s : *subgraphs())
        if (!s || !s->Verify(v)) return false;
    if (buffers())
      for (const auto* b : *buffers())
        if (!b || !b->Verify(v)) return false;
    return v.EndTable();
  }
};

std::string tensor_context(int i) { return "tensor " + std::to_string(i) + ": "; }

// A constant's raw bytes, from the FlatBuffer or from after it. Empty for an activation.
Result<std::span<const std::uint8_t>> buffer_bytes(const ModelTable& model,
                                                   std::span<const std::uint8_t> file,
                                                   std::uint32_t index, int tensor) {
  const auto* buffers = model.buffers();
  if (!buffers || index >= buffers->size())
    return Error{tensor_context(tensor) + "buffer " + std::to_string(index) + " does not exist"};
  const BufferTable* b = buffers->Get(index);
  if (b->offset() > 1) {  // 0 and 1 both mean "no external data" in the writers' convention
    if (b->offset() > file.size() || b->size() > file.size() - b->offset())
      return Error{tensor_context(tensor) + "its data lie beyond the end of the file"};
    return file.subspan(static_cast<std::size_t>(b->offset()), static_cast<std::size_t>(b->size()));
  }
  if (!b->data()) return std::span<const std::uint8_t>{};
  return std::span<const std::uint8_t>(b->data()->data(), b->data()->size());
}

float element_as_float(std::span<const std::uint8_t> bytes, std::size_t i, std::int8_t type) {
  if (type == tensor_type::float16) {
    std::uint16_t h;
    std::memcpy(&h, bytes.data() + 2 * i, 2);
    return Eigen::half_impl::half_to_float(Eigen::half_impl::raw_uint16_to_half(h));
  }
  float f;
  std::memcpy(&f, bytes.data() + 4 * i, 4);
  return f;
}

// Sparse constants (TFLite's TACO-style encoding, without blocks): each dimension in traversal
// order is dense or compressed (CSR segments and indices); the stored values are in that order.
class Densifier {
 public:
  Densifier(const SparsityTable& s, const std::vector<int>& shape,
            std::span<const std::uint8_t> data, std::int8_t type, std::vector<float>& out)
      : s_(s), shape_(shape), data_(data), type_(type), out_(out) {}

  Status run() {
    const auto* order = s_.traversal_order();
    const auto* dims = s_.dims();
    const std::size_t rank = shape_.size();
    if (s_.block_map() && s_.block_map()->size() > 0)
      return Error{"block-sparse weights are not supported"};
    if (!order || !dims || order->size() != rank || dims->size() != rank)
      return Error{"its sparsity has " + std::to_string(order ? order->size() : 0) +
                   " traversal dimensions for a tensor of rank " + std::to_string(rank)};
    std::vector<bool> used(rank, false);
    for (std::size_t l = 0; l < rank; ++l) {
      const int d = order->Get(static_cast<flatbuffers::uoffset_t>(l));
      if (d < 0 || static_cast<std::size_t>(d) >= rank || used[static_cast<std::size_t>(d)])
        return Error{"its traversal order is not a permutation of its dimensions"};
      used[static_cast<std::size_t>(d)] = true;
      const auto* m = dims->Get(static_cast<flatbuffers::uoffset_t>(l));
      if (m->format() == 0 && m->dense_size() != shape_[static_cast<std::size_t>(d)])
        return Error{"a dense sparsity dimension's size differs from the shape"};
      if (m->format() == 1 &&
          (!m->segments() || !m->indices() || m->segments_type() < 1 || m->segments_type() > 3 ||
           m->indices_type() < 1 || m->indices_type() > 3))
        return Error{"a compressed sparsity dimension lacks its segments or indices"};
      if (m->format() != 0 && m->format() != 1) return Error{"unknown sparsity dimension format"};
    }
    strides_.assign(rank, 1);
    for (std::size_t d = rank; d-- > 1;)
      strides_[d - 1] = strides_[d] * static_cast<std::size_t>(shape_[d]);
    const std::size_t width = type_ == tensor_type::float16 ? 2 : 4;
    stored_ = data_.size() / width;
    return walk(0, 0, 0);
  }

 private:
  Status walk(std::size_t level, std::size_t position, std::size_t flat) {
    const auto* order = s_.traversal_order();
    if (level == shape_.size()) {
      if (position >= stored_) return Error{"its sparse data are shorter than its indices say"};
      out_[flat] = element_as_float(data_, position, type_);
      return Ok{};
    }
    const auto d = static_cast<std::size_t>(order->Get(static_cast<flatbuffers::uoffset_t>(level)));
    const auto* m = s_.dims()->Get(static_cast<flatbuffers::uoffset_t>(level));
    const auto size = static_cast<std::size_t>(shape_[d]);
    if (m->format() == 0) {
      for (std::size_t i = 0; i < size; ++i)
        if (auto st = walk(level + 1, position * size + i, flat + i * strides_[d]); !st) return st;
      return Ok{};
    }
    const std::size_t segments = m->segments()->size(m->segments_type());
    const std::size_t indices = m->indices()->size(m->indices_type());
    if (position + 1 >= segments) return Error{"its sparse segments are too few"};
    const std::size_t begin = m->segments()->at(m->segments_type(), position);
    const std::size_t end = m->segments()->at(m->segments_type(), position + 1);
    if (begin > end || end > indices) return Error{"its sparse segments are out of order or range"};
    for (std::size_t k = begin; k < end; ++k) {
      const std::size_t i = m->indices()->at(m->indices_type(), k);
      if (i >= size) return Error{"a sparse index is outside the tensor"};
      if (auto st = walk(level + 1, k, flat + i * strides_[d]); !st) return st;
    }
    return Ok{};
  }

  const SparsityTable& s_;
  const std::vector<int>& shape_;
  std::span<const std::uint8_t> data_;
  std::int8_t type_;
  std::vector<float>& out_;
  std::vector<std::size_t> strides_;
  std::size_t stored_ = 0;
};

Result<GraphTensor> read_tensor(const ModelTable& model, std::span<const std::uint8_t> file,
                                const TensorTable& t, int index) {
  GraphTensor out;
  if (t.name()) out.name = t.name()->str();
  if (t.shape()) {
    if (t.shape()->size() > kMaxRank) return Error{tensor_context(index) + "rank over 6"};
    for (std::int32_t d : *t.shape()) {
      if (d <= 0) return Error{tensor_context(index) + "a dimension is not positive"};
      out.shape.push_back(d);
    }
  }
  std::size_t n = 1;
  for (int d : out.shape) {
    if (static_cast<std::size_t>(d) > kMaxTensorElements / n)
      return Error{tensor_context(index) + "too large"};
    n *= static_cast<std::size_t>(d);
  }
  const std::int8_t type = t.type();
  if (type != tensor_type::float32 && type != tensor_type::float16 && type != tensor_type::int32)
    return Error{tensor_context(index) + "type " + std::to_string(type) +
                 " is not supported (float32, float16 and int32 are)"};
  auto bytes = buffer_bytes(model, file, t.buffer(), index);
  if (!bytes) return Error{bytes.error()};
  out.type = type == tensor_type::int32     ? ElementType::int32
             : type == tensor_type::float16 ? ElementType::float16
                                            : ElementType::float32;
  if (bytes->empty()) return out;  // an activation (operators check their types)
  const std::size_t width = type == tensor_type::float16 ? 2 : 4;
  if (t.sparsity()) {
    if (type == tensor_type::int32) return Error{tensor_context(index) + "sparse int32 data"};
    out.values.assign(n, 0.0f);
    Densifier d(*t.sparsity(), out.shape, *bytes, type, out.values);
    if (auto s = d.run(); !s) return Error{tensor_context(index) + s.error()};
    return out;
  }
  if (bytes->size() != n * width)
    return Error{tensor_context(index) + std::to_string(bytes->size()) + " bytes of data for " +
                 std::to_string(n) + " elements"};
  if (type == tensor_type::int32) {
    out.int_values.resize(n);
    std::memcpy(out.int_values.data(), bytes->data(), n * 4);
  } else {
    out.values.resize(n);
    for (std::size_t i = 0; i < n; ++i) out.values[i] = element_as_float(*bytes, i, type);
  }
  return out;
}

Result<Activation> activation(std::int8_t code, const std::string& where) {
  switch (code) {
    case 0: return Activation::none;
    case 1: return Activation::relu;
    case 2: return Activation::relu_n1_to_1;
    case 3: return Activation::relu6;
    default: return Error{where + "fused activation " + std::to_string(code) + " is not supported"};
  }
}

// The builtin options a kind needs, checked against the union's declared type.
Status read_options(GraphOp& op, const OperatorTable& t, const std::string& where) {
  const OptionsTable* o = t.options();
  const auto need = [&](std::uint8_t type) -> Status {
    if (t.options_type() != type || !o)
      return Error{where + "its options are missing or of another kind"};
    return Ok{};
  };
  OpOptions& p = op.options;
  const auto act = [&](int slot_index) -> Status {
    auto a = activation(o->get<std::int8_t>(slot_index, 0), where);
    if (!a) return Error{a.error()};
    p.activation = *a;
    return Ok{};
  };
  switch (op.kind) {
    case OpKind::conv_2d:
      if (auto s = need(options_type::conv_2d); !s) return s;
      p.same_padding = o->get<std::int8_t>(0, 0) == 0;
      p.stride_w = o->get<std::int32_t>(1, 1);
      p.stride_h = o->get<std::int32_t>(2, 1);
      p.dilation_w = o->get<std::int32_t>(4, 1);
      p.dilation_h = o->get<std::int32_t>(5, 1);
      return act(3);
    case OpKind::depthwise_conv_2d:
      if (auto s = need(options_type::depthwise_conv_2d); !s) return s;
      p.same_padding = o->get<std::int8_t>(0, 0) == 0;
      p.stride_w = o->get<std::int32_t>(1, 1);
      p.stride_h = o->get<std::int32_t>(2, 1);
      p.depth_multiplier = o->get<std::int32_t>(3, 1);
      p.dilation_w = o->get<std::int32_t>(5, 1);
      p.dilation_h = o->get<std::int32_t>(6, 1);
      return act(4);
    case OpKind::max_pool_2d:
    case OpKind::average_pool_2d:
      if (auto s = need(options_type::pool_2d); !s) return s;
      p.same_padding = o->get<std::int8_t>(0, 0) == 0;
      p.stride_w = o->get<std::int32_t>(1, 1);
      p.stride_h = o->get<std::int32_t>(2, 1);
      p.filter_w = o->get<std::int32_t>(3, 1);
      p.filter_h = o->get<std::int32_t>(4, 1);
      return act(5);
    case OpKind::add:
      if (!o) return Ok{};
      if (auto s = need(options_type::add); !s) return s;
      return act(0);
    case OpKind::concatenation:
      if (auto s = need(options_type::concatenation); !s) return s;
      p.axis = o->get<std::int32_t>(0, 0);
      return act(1);
    case OpKind::resize_bilinear:
      if (!o) return Ok{};
      if (auto s = need(options_type::resize_bilinear); !s) return s;
      p.align_corners = o->get<std::uint8_t>(2, 0) != 0;
      p.half_pixel_centers = o->get<std::uint8_t>(3, 0) != 0;
      return Ok{};
    case OpKind::depth_to_space:
      if (auto s = need(options_type::depth_to_space); !s) return s;
      p.block_size = o->get<std::int32_t>(0, 0);
      return Ok{};
    default: return Ok{};
  }
}

// How many inputs each operator has in TFLite's schema (optional ones included). The engine is
// given exactly these: an input it would not read must not be one (XNNPACK would never fill it).
std::pair<std::size_t, std::size_t> input_count(OpKind kind) {
  switch (kind) {
    case OpKind::conv_2d:
    case OpKind::depthwise_conv_2d: return {2, 3};  // input, filter, bias
    case OpKind::add:
    case OpKind::pad: return {2, 2};
    case OpKind::reshape: return {1, 2};          // input, new shape
    case OpKind::resize_bilinear: return {2, 2};  // input, size
    case OpKind::concatenation: return {1, 1000};
    case OpKind::max_pool_2d:
    case OpKind::average_pool_2d:
    case OpKind::logistic:
    case OpKind::depth_to_space: return {1, 1};
  }
  return {0, 0};
}

// The operators whose input 1 is a parameter, not data: what it is.
const char* parameter_name(OpKind kind) {
  switch (kind) {
    case OpKind::reshape: return "new shape";
    case OpKind::resize_bilinear: return "size";
    case OpKind::pad: return "paddings";
    default: return nullptr;
  }
}

const char* builtin_name(int code) {
  switch (code) {
    case 9: return "FULLY_CONNECTED";
    case 18: return "MUL";
    case 25: return "SOFTMAX";
    case 32: return "CUSTOM";
    case 54: return "PRELU";
    default: return nullptr;
  }
}

Status check_index_list(const Vector<std::int32_t>* v, std::size_t tensors,
                        const std::string& where, bool allow_absent) {
  if (!v) return Ok{};
  for (std::int32_t i : *v)
    if ((i < 0 && !(allow_absent && i == -1)) || (i >= 0 && static_cast<std::size_t>(i) >= tensors))
      return Error{where + "names tensor " + std::to_string(i) + ", which does not exist"};
  return Ok{};
}

std::vector<int> to_ints(const Vector<std::int32_t>* v) {
  std::vector<int> out;
  if (v) out.assign(v->begin(), v->end());
  return out;
}

}  // namespace

const char* op_name(OpKind kind) {
  switch (kind) {
    case OpKind::add: return "ADD";
    case OpKind::conv_2d: return "CONV_2D";
    case OpKind::depthwise_conv_2d: return "DEPTHWISE_CONV_2D";
    case OpKind::max_pool_2d: return "MAX_POOL_2D";
    case OpKind::average_pool_2d: return "AVERAGE_POOL_2D";
    case OpKind::pad: return "PAD";
    case OpKind::reshape: return "RESHAPE";
    case OpKind::resize_bilinear: return "RESIZE_BILINEAR";
    case OpKind::logistic: return "LOGISTIC";
    case OpKind::concatenation: return "CONCATENATION";
    case OpKind::depth_to_space: return "DEPTH_TO_SPACE";
  }
  return "?";
}

std::size_t GraphTensor::elements() const {
  std::size_t n = 1;
  for (int d : shape) n *= static_cast<std::size_t>(d);
  return n;
}

int Graph::find(const std::string& name) const {
  for (std::size_t i = 0; i < tensors.size(); ++i)
    if (tensors[i].name == name) return static_cast<int>(i);
  return -1;
}

Result<Graph> read_tflite(std::span<const std::uint8_t> bytes) {
  if (bytes.size() < 8 || !flatbuffers::BufferHasIdentifier(bytes.data(), "TFL3"))
    return Error{"not a TFLite model (no TFL3 identifier)"};
  Verifier verifier(bytes.data(), bytes.size());
  const auto* model = flatbuffers::GetRoot<ModelTable>(bytes.data());
  if (!verifier.VerifyBuffer<ModelTable>("TFL3"))
    return Error{"corrupt TFLite model (its FlatBuffer does not verify)"};
  if (!model->subgraphs() || model->subgraphs()->size() == 0)
    return Error{"the model has no subgraph"};
  const SubGraphTable* sg = model->subgraphs()->Get(0);
  const auto* tensors = sg->tensors();
  const auto* operators = sg->operators();
  const auto* codes = model->operator_codes();
  if (!tensors || !operators || !codes) return Error{"the model's subgraph is empty"};

  Graph g;
  g.tensors.reserve(tensors->size());
  for (flatbuffers::uoffset_t i = 0; i < tensors->size(); ++i) {
    auto t = read_tensor(*model, bytes, *tensors->Get(i), static_cast<int>(i));
    if (!t) return Error{t.error()};
    g.tensors.push_back(std::move(*t));
  }
  if (auto s = check_index_list(sg->inputs(), g.tensors.size(), "the subgraph's inputs ", false);
      !s)
    return Error{s.error()};
  if (auto s = check_index_list(sg->outputs(), g.tensors.size(), "the subgraph's outputs ", false);
      !s)
    return Error{s.error()};
  g.inputs = to_ints(sg->inputs());
  g.outputs = to_ints(sg->outputs());

  // Operators run in file order, each output written once: a tensor is ready when it is a
  // constant, the input, or written by an earlier operator (XNNPACK assumes as much).
  std::vector<bool> written(g.tensors.size(), false);
  for (int i : g.inputs) written[static_cast<std::size_t>(i)] = true;
  for (flatbuffers::uoffset_t k = 0; k < operators->size(); ++k) {
    const OperatorTable* t = operators->Get(k);
    const std::string where = "operator " + std::to_string(k) + ": ";
    if (t->opcode_index() >= codes->size())
      return Error{where + "its operator code does not exist"};
    const int code = codes->Get(t->opcode_index())->code();
    if (auto s = check_index_list(t->inputs(), g.tensors.size(), where, true); !s)
      return Error{s.error()};
    if (auto s = check_index_list(t->outputs(), g.tensors.size(), where, false); !s)
      return Error{s.error()};
    std::vector<int> in = to_ints(t->inputs()), out = to_ints(t->outputs());
    if (out.size() != 1 || in.empty()) return Error{where + "expected one output and some inputs"};
    GraphTensor& result = g.tensors[static_cast<std::size_t>(out[0])];
    if (written[static_cast<std::size_t>(out[0])])
      return Error{where + "writes tensor " + std::to_string(out[0]) +
                   ", which the input or an earlier operator wrote"};
    // Constant conversions are folded here: the output becomes the dense fp32 constant.
    if (code == builtin::dequantize || code == builtin::densify) {
      if (in[0] < 0 || g.tensors[static_cast<std::size_t>(in[0])].values.empty())
        return Error{where + (code == builtin::dequantize ? "DEQUANTIZE" : "DENSIFY") +
                     " of a non-constant or non-float tensor is not supported"};
      const GraphTensor& source = g.tensors[static_cast<std::size_t>(in[0])];
      if (source.elements() != result.elements())
        return Error{where + "its input and output sizes differ"};
      result.values = source.values;
      result.type = ElementType::float32;
      written[static_cast<std::size_t>(out[0])] = true;
      continue;
    }
    GraphOp op;
    switch (code) {
      case builtin::add: op.kind = OpKind::add; break;
      case builtin::average_pool_2d: op.kind = OpKind::average_pool_2d; break;
      case builtin::concatenation: op.kind = OpKind::concatenation; break;
      case builtin::conv_2d: op.kind = OpKind::conv_2d; break;
      case builtin::depthwise_conv_2d: op.kind = OpKind::depthwise_conv_2d; break;
      case builtin::depth_to_space: op.kind = OpKind::depth_to_space; break;
      case builtin::logistic: op.kind = OpKind::logistic; break;
      case builtin::max_pool_2d: op.kind = OpKind::max_pool_2d; break;
      case builtin::reshape: op.kind = OpKind::reshape; break;
      case builtin::resize_bilinear: op.kind = OpKind::resize_bilinear; break;
      case builtin::pad: op.kind = OpKind::pad; break;
      default: {
        const char* name = builtin_name(code);
        return Error{where + "operator code " + std::to_string(code) +
                     (name ? std::string(" (") + name + ")" : std::string()) + " is not supported"};
      }
    }
    if (const auto [least, most] = input_count(op.kind); in.size() < least || in.size() > most)
      return Error{where + op_name(op.kind) + " takes " + std::to_string(least) +
                   (most > least ? (most > 64 ? " or more" : " or " + std::to_string(most))
                                 : std::string()) +
                   (most == 1 ? " input" : " inputs") + ", not " + std::to_string(in.size())};
    if (result.constant()) return Error{where + "writes into a constant tensor"};
    // A new shape, a size, paddings: the engine is given numbers from the file, not a tensor, so
    // a computed one would be a value nobody reads (XNNPACK gives it no memory and asserts).
    if (const char* parameter = parameter_name(op.kind); parameter && in.size() > 1 && in[1] >= 0) {
      const GraphTensor& p = g.tensors[static_cast<std::size_t>(in[1])];
      if (p.type != ElementType::int32 || !p.constant())
        return Error{where + op_name(op.kind) + "'s " + parameter +
                     " (input 1) is not an int32 constant"};
    }
    // Everything but shapes and paddings must be fp32 by now (fp16 only ever feeds a DEQUANTIZE).
    for (std::size_t i = 0; i < in.size(); ++i) {
      if (in[i] < 0) continue;
      const GraphTensor& t_in = g.tensors[static_cast<std::size_t>(in[i])];
      const bool parameter = i > 0 && t_in.type == ElementType::int32 && t_in.constant();
      if (t_in.type != ElementType::float32 && !parameter)
        return Error{where + "input " + std::to_string(i) + " is not float32"};
    }
    if (result.type != ElementType::float32) return Error{where + "its output is not float32"};
    for (int i : in)
      if (i >= 0 && !written[static_cast<std::size_t>(i)] &&
          !g.tensors[static_cast<std::size_t>(i)].constant())
        return Error{where + "reads tensor " + std::to_string(i) +
                     " before any operator writes it"};
    op.inputs = std::move(in);
    op.outputs = std::move(out);
    if (auto s = read_options(op, *t, where); !s) return Error{s.error()};
    written[static_cast<std::size_t>(op.outputs[0])] = true;
    g.ops.push_back(std::move(op));
  }
  // The fp16 and sparse originals are no longer needed once folded.
  std::vector<bool> used(g.tensors.size(), false);
  for (const GraphOp& op : g.ops)
    for (int i : op.inputs)
      if (i >= 0) used[static_cast<std::size_t>(i)] = true;
  for (std::size_t i = 0; i < g.tensors.size(); ++i)
    if (!used[i]) {
      std::vector<float>().swap(g.tensors[i].values);
      std::vector<std::int32_t>().swap(g.tensors[i].int_values);
    }
  return g;
}

}  // namespace mocap::keypoints
