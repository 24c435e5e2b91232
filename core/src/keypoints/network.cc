// Mapping a Graph onto one XNNPACK subgraph, and running it.
#include "mocap/core/keypoints/network.h"

#include <pthreadpool.h>
#include <xnnpack.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <mutex>

#include "operator_shapes.h"

namespace mocap::keypoints {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

struct Range {
  float min, max;
};
Range clamp_of(Activation a) {
  switch (a) {
    case Activation::relu: return {0.0f, kInf};
    case Activation::relu_n1_to_1: return {-1.0f, 1.0f};
    case Activation::relu6: return {0.0f, 6.0f};
    case Activation::none: break;
  }
  return {-kInf, kInf};
}

Status xnn_started() {
  static xnn_status status = xnn_status_uninitialized;
  static std::once_flag once;
  std::call_once(once, [] { status = xnn_initialize(nullptr); });
  if (status != xnn_status_success)
    return Error{"XNNPACK cannot start on this CPU (status " + std::to_string(status) + ")"};
  return Ok{};
}

std::vector<std::size_t> dims_of(const GraphTensor& t) {
  return std::vector<std::size_t>(t.shape.begin(), t.shape.end());
}

}  // namespace

struct Network::Impl {
  xnn_subgraph_t subgraph = nullptr;
  xnn_runtime_t runtime = nullptr;
  pthreadpool_t pool = nullptr;
  ~Impl() {
    if (runtime) xnn_delete_runtime(runtime);
    if (subgraph) xnn_delete_subgraph(subgraph);
    if (pool) pthreadpool_destroy(pool);
  }
};

Network::Network() : impl_(std::make_unique<Impl>()) {}
Network::~Network() = default;

Result<std::unique_ptr<Network>> Network::create(Graph graph, const NetworkOptions& options) {
  if (auto s = xnn_started(); !s) return Error{s.error()};
  if (options.threads < 1) return Error{"threads must be at least 1"};
  std::unique_ptr<Network> n(new Network());
  n->graph_ = std::move(graph);
  n->threads_ = options.threads;
  if (auto s = n->build(options); !s) return Error{s.error()};
  return n;
}

Status Network::build(const NetworkOptions& options) {
  const Graph& g = graph_;
  if (g.inputs.size() != 1)
    return Error{"the model has " + std::to_string(g.inputs.size()) + " inputs, not 1"};
  const int input = g.inputs[0];

  // The wanted outputs, by tensor.
  std::vector<int> wanted;
  if (options.outputs.empty()) {
    wanted = g.outputs;
  } else {
    for (const std::string& name : options.outputs) {
      const int t = g.find(name);
      if (t < 0) return Error{"the model has no tensor named '" + name + "'"};
      wanted.push_back(t);
    }
  }
  std::vector<int> producer(g.tensors.size(), -1);
  for (std::size_t k = 0; k < g.ops.size(); ++k)
    producer[static_cast<std::size_t>(g.ops[k].outputs[0])] = static_cast<int>(k);

  // What XNNPACK must produce: wanted tensors, or the parts of a wanted concatenation.
  std::vector<int> xnn_outputs;
  const auto add_external = [&](int t) -> int {
    for (std::size_t i = 0; i < externals_.size(); ++i)
      if (externals_[i].tensor == t) return static_cast<int>(i);
    if (producer[static_cast<std::size_t>(t)] < 0)
      return -1;  // a constant or the input: nothing to compute
    externals_.push_back(
        {t, std::vector<float>(g.tensors[static_cast<std::size_t>(t)].elements())});
    xnn_outputs.push_back(t);
    return static_cast<int>(externals_.size() - 1);
  };
  for (int t : wanted) {
    Output out;
    out.shape = g.tensors[static_cast<std::size_t>(t)].shape;
    const int k = producer[static_cast<std::size_t>(t)];
    if (k < 0)
      return Error{"tensor '" + g.tensors[static_cast<std::size_t>(t)].name +
                   "' is not computed by the model"};
    const GraphOp& op = g.ops[static_cast<std::size_t>(k)];
    if (op.kind == OpKind::concatenation) {
      const int rank = static_cast<int>(out.shape.size());
      const int axis = op.options.axis < 0 ? op.options.axis + rank : op.options.axis;
      if (axis < 0 || axis >= rank) return Error{"a concatenation's axis is outside its tensor"};
      for (int d = 0; d < axis; ++d)
        out.outer *= static_cast<std::size_t>(out.shape[static_cast<std::size_t>(d)]);
      std::size_t total = 0;
      for (int part : op.inputs) {
        if (part < 0) return Error{"a concatenation has an absent input"};
        const int e = add_external(part);
        if (e < 0)
          return Error{
              "a concatenation of a tensor the network does not compute (a constant or the input) "
              "is not supported"};
        out.parts.push_back(e);
        total += g.tensors[static_cast<std::size_t>(part)].elements();
      }
      if (total != g.tensors[static_cast<std::size_t>(t)].elements())
        return Error{"a concatenation's parts do not add up to its output"};
      out.data.resize(total);
    } else {
      out.external = add_external(t);
    }
    outputs_.push_back(std::move(out));
  }

  // The operators those outputs need, found backwards.
  std::vector<bool> needed_tensor(g.tensors.size(), false), needed_op(g.ops.size(), false);
  for (int t : xnn_outputs) needed_tensor[static_cast<std::size_t>(t)] = true;
  for (std::size_t k = g.ops.size(); k-- > 0;) {
    const GraphOp& op = g.ops[k];
    if (!needed_tensor[static_cast<std::size_t>(op.outputs[0])]) continue;
    if (op.kind == OpKind::concatenation)
      return Error{"operator " + std::to_string(k) +
                   " (CONCATENATION) feeds other operators: this XNNPACK has no concatenation"};
    needed_op[k] = true;
    for (int i : op.inputs)
      if (i >= 0) needed_tensor[static_cast<std::size_t>(i)] = true;
  }

  // Values: external input 0, external outputs 1.., the rest internal.
  const auto external_count = static_cast<std::uint32_t>(1 + xnn_outputs.size());
  if (xnn_create_subgraph(external_count, 0, &impl_->subgraph) != xnn_status_success)
    return Error{"XNNPACK could not make a subgraph"};
  std::vector<std::uint32_t> value(g.tensors.size(), XNN_INVALID_VALUE_ID);
  for (std::size_t t = 0; t < g.tensors.size(); ++t) {
    const GraphTensor& gt = g.tensors[t];
    if (!needed_tensor[t] || gt.type == ElementType::int32) continue;
    std::uint32_t external = XNN_INVALID_VALUE_ID, flags = 0;
    if (static_cast<int>(t) == input) {
      external = 0;
      flags = XNN_VALUE_FLAG_EXTERNAL_INPUT;
    }
    for (std::size_t o = 0; o < xnn_outputs.size(); ++o)
      if (xnn_outputs[o] == static_cast<int>(t)) {
        external = static_cast<std::uint32_t>(1 + o);
        flags = XNN_VALUE_FLAG_EXTERNAL_OUTPUT;
      }
    const std::vector<std::size_t> dims = dims_of(gt);
    const void* data = gt.values.empty() ? nullptr : gt.values.data();
    if (!data && producer[t] < 0 && static_cast<int>(t) != input)
      return Error{"tensor '" + gt.name + "' is neither computed, constant nor the input"};
    if (xnn_define_tensor_value(impl_->subgraph, xnn_datatype_fp32, dims.size(), dims.data(), data,
                                external, flags, &value[t]) != xnn_status_success)
      return Error{"XNNPACK refused tensor '" + gt.name + "'"};
  }
  if (!needed_tensor[static_cast<std::size_t>(input)])
    return Error{"the outputs do not depend on the input"};

  const auto id = [&](int t) {
    return t < 0 ? XNN_INVALID_VALUE_ID : value[static_cast<std::size_t>(t)];
  };
  const auto shape = [&](int t) -> const std::vector<int>& {
    return g.tensors[static_cast<std::size_t>(t)].shape;
  };
  for (std::size_t k = 0; k < g.ops.size(); ++k) {
    if (!needed_op[k]) continue;
    const GraphOp& op = g.ops[k];
    const OpOptions& p = op.options;
    const std::string where = "operator " + std::to_string(k) + " (" + op_name(op.kind) + "): ";
    const Range r = clamp_of(p.activation);
    const std::uint32_t out = id(op.outputs[0]);
    const std::uint32_t same = p.same_padding ? XNN_FLAG_TENSORFLOW_SAME_PADDING : 0;
    if (auto s = detail::check_operator_shapes(g, op, where); !s) return s;
    xnn_status st = xnn_status_invalid_parameter;
    switch (op.kind) {
      case OpKind::conv_2d: {
        const int x = op.inputs[0], w = op.inputs[1], b = op.inputs.size() > 2 ? op.inputs[2] : -1;
        const auto& ws = shape(w);
        const int groups = shape(x)[3] / ws[3];
        st = xnn_define_convolution_2d(
            impl_->subgraph, 0, 0, 0, 0, static_cast<std::uint32_t>(ws[1]),
            static_cast<std::uint32_t>(ws[2]), static_cast<std::uint32_t>(p.stride_h),
            static_cast<std::uint32_t>(p.stride_w), static_cast<std::uint32_t>(p.dilation_h),
            static_cast<std::uint32_t>(p.dilation_w), static_cast<std::uint32_t>(groups),
            static_cast<std::size_t>(ws[3]), static_cast<std::size_t>(ws[0] / groups), r.min, r.max,
            id(x), id(w), id(b), out, same);
        const auto& os = shape(op.outputs[0]);
        multiply_adds_ +=
            static_cast<long long>(os[0]) * os[1] * os[2] * os[3] * ws[1] * ws[2] * ws[3];
        break;
      }
      case OpKind::depthwise_conv_2d: {
        const int x = op.inputs[0], w = op.inputs[1], b = op.inputs.size() > 2 ? op.inputs[2] : -1;
        const auto& ws = shape(w);
        st = xnn_define_depthwise_convolution_2d(
            impl_->subgraph, 0, 0, 0, 0, static_cast<std::uint32_t>(ws[1]),
            static_cast<std::uint32_t>(ws[2]), static_cast<std::uint32_t>(p.stride_h),
            static_cast<std::uint32_t>(p.stride_w), static_cast<std::uint32_t>(p.dilation_h),
            static_cast<std::uint32_t>(p.dilation_w),
            static_cast<std::uint32_t>(p.depth_multiplier), static_cast<std::size_t>(shape(x)[3]),
            r.min, r.max, id(x), id(w), id(b), out, same);
        const auto& os = shape(op.outputs[0]);
        multiply_adds_ += static_cast<long long>(os[0]) * os[1] * os[2] * os[3] * ws[1] * ws[2];
        break;
      }
      case OpKind::max_pool_2d:
      case OpKind::average_pool_2d:
        if (op.kind == OpKind::max_pool_2d)
          st = xnn_define_max_pooling_2d(
              impl_->subgraph, 0, 0, 0, 0, static_cast<std::uint32_t>(p.filter_h),
              static_cast<std::uint32_t>(p.filter_w), static_cast<std::uint32_t>(p.stride_h),
              static_cast<std::uint32_t>(p.stride_w), 1, 1, r.min, r.max, id(op.inputs[0]), out,
              same);
        else
          st = xnn_define_average_pooling_2d(
              impl_->subgraph, 0, 0, 0, 0, static_cast<std::uint32_t>(p.filter_h),
              static_cast<std::uint32_t>(p.filter_w), static_cast<std::uint32_t>(p.stride_h),
              static_cast<std::uint32_t>(p.stride_w), r.min, r.max, id(op.inputs[0]), out, same);
        break;
      case OpKind::add: {
#if MOCAP_XNNPACK_UNIFIED_OPS
        const xnn_binary_params clamp{r.min, r.max};
        st = xnn_define_binary(impl_->subgraph, xnn_binary_add, &clamp, id(op.inputs[0]),
                               id(op.inputs[1]), out, 0);
#else
        st = xnn_define_add2(impl_->subgraph, r.min, r.max, id(op.inputs[0]), id(op.inputs[1]), out,
                             0);
#endif
        break;
      }
      case OpKind::pad: {
        const GraphTensor& pads = g.tensors[static_cast<std::size_t>(op.inputs[1])];
        const std::size_t rank = shape(op.inputs[0]).size();
        std::vector<std::size_t> pre(rank), post(rank);
        for (std::size_t d = 0; d < rank; ++d) {
          pre[d] = static_cast<std::size_t>(pads.int_values[2 * d]);
          post[d] = static_cast<std::size_t>(pads.int_values[2 * d + 1]);
        }
        st = xnn_define_static_constant_pad(impl_->subgraph, pre.data(), post.data(), 0.0f,
                                            id(op.inputs[0]), out, 0);
        break;
      }
      case OpKind::reshape: {
        const std::vector<std::size_t> dims =
            dims_of(g.tensors[static_cast<std::size_t>(op.outputs[0])]);
        st = xnn_define_static_reshape(impl_->subgraph, dims.size(), dims.data(), id(op.inputs[0]),
                                       out, 0);
        break;
      }
      case OpKind::resize_bilinear: {
        const auto& os = shape(op.outputs[0]);
        const std::uint32_t flags = p.align_corners        ? XNN_FLAG_ALIGN_CORNERS
                                    : p.half_pixel_centers ? 0
                                                           : XNN_FLAG_TENSORFLOW_LEGACY_MODE;
        st = xnn_define_static_resize_bilinear_2d(impl_->subgraph, static_cast<std::size_t>(os[1]),
                                                  static_cast<std::size_t>(os[2]), id(op.inputs[0]),
                                                  out, flags);
        break;
      }
      case OpKind::logistic:
#if MOCAP_XNNPACK_UNIFIED_OPS
        st =
            xnn_define_unary(impl_->subgraph, xnn_unary_sigmoid, nullptr, id(op.inputs[0]), out, 0);
#else
        st = xnn_define_sigmoid(impl_->subgraph, id(op.inputs[0]), out, 0);
#endif
        break;
      case OpKind::depth_to_space:
        st = xnn_define_depth_to_space(impl_->subgraph, id(op.inputs[0]), out,
                                       static_cast<std::uint32_t>(p.block_size), 0);
        break;
      case OpKind::concatenation: break;  // refused above
    }
    if (st != xnn_status_success)
      return Error{where + "XNNPACK refused it (status " + std::to_string(st) + ")"};
    ++operator_count_;
  }

  if (threads_ > 1) {
    impl_->pool = pthreadpool_create(static_cast<std::size_t>(threads_));
    if (!impl_->pool) return Error{"could not start " + std::to_string(threads_) + " threads"};
  }
  const std::uint32_t flags = options.sparse_inference ? XNN_FLAG_HINT_SPARSE_INFERENCE : 0;
  if (const xnn_status st =
          xnn_create_runtime_v2(impl_->subgraph, impl_->pool, flags, &impl_->runtime);
      st != xnn_status_success)
    return Error{"XNNPACK could not make the runtime (status " + std::to_string(st) + ")"};

  input_shape_ = g.tensors[static_cast<std::size_t>(input)].shape;
  input_.assign(g.tensors[static_cast<std::size_t>(input)].elements(), 0.0f);
  std::vector<xnn_external_value> ext;
  ext.push_back({0, input_.data()});
  for (std::size_t o = 0; o < externals_.size(); ++o)
    ext.push_back({static_cast<std::uint32_t>(1 + o), externals_[o].data.data()});
  if (const xnn_status st = xnn_setup_runtime(impl_->runtime, ext.size(), ext.data());
      st != xnn_status_success)
    return Error{"XNNPACK could not set up the runtime (status " + std::to_string(st) + ")"};
  return Ok{};
}

std::span<const float> Network::output(int i) const {
  const Output& o = outputs_[static_cast<std::size_t>(i)];
  if (o.external >= 0) return externals_[static_cast<std::size_t>(o.external)].data;
  return o.data;
}

const std::vector<int>& Network::output_shape(int i) const {
  return outputs_[static_cast<std::size_t>(i)].shape;
}

void Network::concatenate(Output& out) {
  // Each part is outer x (its share); the result interleaves them block by block.
  float* dst = out.data.data();
  for (std::size_t o = 0; o < out.outer; ++o)
    for (int e : out.parts) {
      const std::vector<float>& part = externals_[static_cast<std::size_t>(e)].data;
      const std::size_t block = part.size() / out.outer;
      std::memcpy(dst, part.data() + o * block, block * sizeof(float));
      dst += block;
    }
}

Status Network::run() {
  if (const xnn_status st = xnn_invoke_runtime(impl_->runtime); st != xnn_status_success)
    return Error{"XNNPACK failed to run the network (status " + std::to_string(st) + ")"};
  for (Output& o : outputs_)
    if (o.external < 0) concatenate(o);
  return Ok{};
}

}  // namespace mocap::keypoints
