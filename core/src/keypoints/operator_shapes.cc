// Shape inference for the operators network.cc maps onto XNNPACK, as TensorFlow Lite defines them
// (NHWC; SAME padding: ceil(in / stride); VALID: (in - dilated kernel) / stride + 1).
#include "operator_shapes.h"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace mocap::keypoints::detail {
namespace {

using Shape = std::vector<long long>;

std::string text(const Shape& s) {
  std::string out = "[";
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (i > 0) out += ',';
    out += std::to_string(s[i]);
  }
  out += ']';
  return out;
}

class Checker {
 public:
  Checker(const Graph& g, const GraphOp& op, const std::string& where)
      : g_(g), op_(op), where_(where) {}

  Status run() {
    if (op_.inputs.empty() || op_.inputs[0] < 0) return fail("its first input is absent");
    const OpOptions& p = op_.options;
    if (p.stride_h < 1 || p.stride_w < 1 || p.dilation_h < 1 || p.dilation_w < 1 ||
        p.filter_h < 1 || p.filter_w < 1 || p.depth_multiplier < 1)
      return fail("a stride, dilation, window or depth multiplier below 1");
    const Shape x = shape(0);
    switch (op_.kind) {
      case OpKind::conv_2d: return convolution(x, false);
      case OpKind::depthwise_conv_2d: return convolution(x, true);
      case OpKind::max_pool_2d:
      case OpKind::average_pool_2d: {
        if (x.size() != 4) return fail("needs a 4D input");
        Shape out = x;
        if (auto s = spatial(x, p.filter_h, p.filter_w, 1, 1, out); !s) return s;
        return expect(out);
      }
      case OpKind::add: return expect_broadcast(x);
      case OpKind::pad: return padded(x);
      case OpKind::reshape: {
        const long long n = elements(x), m = elements(declared());
        if (n != m)
          return fail("reshapes " + std::to_string(n) + " elements into " + std::to_string(m));
        return Ok{};
      }
      case OpKind::resize_bilinear: {
        const Shape out = declared();
        if (x.size() != 4 || out.size() != 4) return fail("needs 4D input and output");
        if (out[0] != x[0] || out[3] != x[3]) return fail("changes batch or channels");
        return Ok{};
      }
      case OpKind::logistic: return expect(x);
      case OpKind::depth_to_space: {
        const long long b = p.block_size;
        if (x.size() != 4 || b < 1 || x[3] % (b * b) != 0)
          return fail("needs a 4D input whose channels divide by the block size squared");
        return expect({x[0], x[1] * b, x[2] * b, x[3] / (b * b)});
      }
      case OpKind::concatenation: return Ok{};  // network.cc adds its parts up itself
    }
    return fail("unknown operator");
  }

 private:
  Status fail(const std::string& what) const { return Error{where_ + what}; }
  Shape shape_of(int t) const {
    const auto& s = g_.tensors[static_cast<std::size_t>(t)].shape;
    return Shape(s.begin(), s.end());
  }
  Shape shape(std::size_t input) const { return shape_of(op_.inputs[input]); }
  Shape declared() const { return shape_of(op_.outputs[0]); }
  static long long elements(const Shape& s) {
    long long n = 1;
    for (long long d : s) n *= d;
    return n;
  }
  Status expect(const Shape& computed) const {
    if (computed != declared())
      return fail("computes " + text(computed) + " but its output is declared " + text(declared()));
    return Ok{};
  }
  const GraphTensor* constant_input(std::size_t i) const {
    if (i >= op_.inputs.size() || op_.inputs[i] < 0) return nullptr;
    const GraphTensor& t = g_.tensors[static_cast<std::size_t>(op_.inputs[i])];
    return t.constant() ? &t : nullptr;
  }

  // out[1], out[2] from in's height and width; the rest of out is left as it is.
  Status spatial(const Shape& in, long long kh, long long kw, long long dh, long long dw,
                 Shape& out) const {
    const OpOptions& p = op_.options;
    const long long eh = (kh - 1) * dh + 1, ew = (kw - 1) * dw + 1;
    if (p.same_padding) {
      out[1] = (in[1] + p.stride_h - 1) / p.stride_h;
      out[2] = (in[2] + p.stride_w - 1) / p.stride_w;
      return Ok{};
    }
    if (in[1] < eh || in[2] < ew) return fail("its window is larger than its input");
    out[1] = (in[1] - eh) / p.stride_h + 1;
    out[2] = (in[2] - ew) / p.stride_w + 1;
    return Ok{};
  }

  Status convolution(const Shape& x, bool depthwise) const {
    const GraphTensor* filter = constant_input(1);
    if (!filter) return fail("its filter is not a constant");
    const Shape w = shape(1);
    if (x.size() != 4 || w.size() != 4) return fail("needs 4D input and filter");
    long long channels = 0;
    if (depthwise) {
      channels = x[3] * op_.options.depth_multiplier;
      if (w[0] != 1 || w[3] != channels)
        return fail("its filter is not [1, h, w, channels x multiplier]");
    } else {
      if (x[3] % w[3] != 0) return fail("input channels do not divide into the filter's");
      if (w[0] % (x[3] / w[3]) != 0) return fail("output channels do not divide into the groups");
      channels = w[0];
    }
    if (op_.inputs.size() > 2 && op_.inputs[2] >= 0) {
      const GraphTensor* bias = constant_input(2);
      if (!bias || static_cast<long long>(bias->elements()) != channels)
        return fail("its bias is not a constant of one value per output channel");
    }
    Shape out = {x[0], 0, 0, channels};
    if (auto s = spatial(x, w[1], w[2], op_.options.dilation_h, op_.options.dilation_w, out); !s)
      return s;
    return expect(out);
  }

  Status expect_broadcast(const Shape& a) const {
    if (op_.inputs.size() < 2 || op_.inputs[1] < 0) return fail("needs two inputs");
    const Shape b = shape(1);
    Shape out(std::max(a.size(), b.size()), 1);
    for (std::size_t i = 0; i < out.size(); ++i) {
      const long long da = i < a.size() ? a[a.size() - 1 - i] : 1;
      const long long db = i < b.size() ? b[b.size() - 1 - i] : 1;
      if (da != db && da != 1 && db != 1)
        return fail("its inputs " + text(a) + " and " + text(b) + " do not broadcast");
      out[out.size() - 1 - i] = std::max(da, db);
    }
    return expect(out);
  }

  Status padded(const Shape& x) const {
    const GraphTensor* pads = constant_input(1);
    if (!pads || pads->int_values.size() != 2 * x.size())
      return fail("its paddings are not a constant [rank, 2]");
    Shape out = x;
    for (std::size_t d = 0; d < x.size(); ++d) {
      const long long before = pads->int_values[2 * d], after = pads->int_values[2 * d + 1];
      if (before < 0 || after < 0) return fail("negative padding");
      out[d] += before + after;
    }
    return expect(out);
  }

  const Graph& g_;
  const GraphOp& op_;
  const std::string& where_;
};

}  // namespace

Status check_operator_shapes(const Graph& graph, const GraphOp& op, const std::string& where) {
  return Checker(graph, op, where).run();
}

}  // namespace mocap::keypoints::detail
