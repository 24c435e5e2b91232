// A frame's 2x2 cells classified through the colour tables (see cell_masks.h).
#include "mocap/core/tracking/cell_masks.h"

#include <algorithm>
#include <cstdlib>

namespace mocap::tracking {
namespace {

struct Cell {
  std::uint8_t c0, c1, c2;  // R,G,B for packed frames; Y,U,V for I420
};

// Reads cell (x, y): the mean of its 2x2 pixels (chroma as stored for I420).
struct PackedReader {
  const std::uint8_t* base;
  int stride;
  int r, b;  // byte offsets of red and blue within a pixel
  Cell operator()(int x, int y) const {
    const std::uint8_t* p = base + static_cast<std::ptrdiff_t>(2 * y) * stride + 6 * x;
    const std::uint8_t* q = p + stride;
    const auto mean = [&](int o) {
      return static_cast<std::uint8_t>((p[o] + p[o + 3] + q[o] + q[o + 3] + 2) >> 2);
    };
    return {mean(r), mean(1), mean(b)};
  }
};

struct I420Reader {
  const std::uint8_t *y, *u, *v;
  int sy, su, sv;
  Cell operator()(int x, int yy) const {
    const std::uint8_t* p = y + static_cast<std::ptrdiff_t>(2 * yy) * sy + 2 * x;
    const std::uint8_t* q = p + sy;
    return {static_cast<std::uint8_t>((p[0] + p[1] + q[0] + q[1] + 2) >> 2),
            u[static_cast<std::ptrdiff_t>(yy) * su + x],
            v[static_cast<std::ptrdiff_t>(yy) * sv + x]};
  }
};

}  // namespace

void erode3x3(const std::uint8_t* src, std::uint8_t* dst, std::uint8_t* tmp, int w, int h) {
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* s = src + y * w;
    std::uint8_t* t = tmp + y * w;
    t[0] = 0;
    t[w - 1] = 0;
    for (int x = 1; x + 1 < w; ++x) t[x] = s[x - 1] & s[x] & s[x + 1];
  }
  std::fill(dst, dst + w, 0);
  std::fill(dst + (h - 1) * w, dst + h * w, 0);
  for (int y = 1; y + 1 < h; ++y)
    for (int x = 0; x < w; ++x)
      dst[y * w + x] = tmp[(y - 1) * w + x] & tmp[y * w + x] & tmp[(y + 1) * w + x];
}

void dilate3x3(const std::uint8_t* src, std::uint8_t* dst, std::uint8_t* tmp, int w, int h) {
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* s = src + y * w;
    std::uint8_t* t = tmp + y * w;
    if (w == 1) {  // a 2-pixel-wide frame: no neighbours across
      t[0] = s[0];
      continue;
    }
    t[0] = s[0] | s[1];
    t[w - 1] = s[w - 2] | s[w - 1];
    for (int x = 1; x + 1 < w; ++x) t[x] = s[x - 1] | s[x] | s[x + 1];
  }
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* a = tmp + std::max(y - 1, 0) * w;
    const std::uint8_t* b = tmp + y * w;
    const std::uint8_t* c = tmp + std::min(y + 1, h - 1) * w;
    for (int x = 0; x < w; ++x) dst[y * w + x] = a[x] | b[x] | c[x];
  }
}

CellMasks make_cell_masks(int width, int height) {
  CellMasks m;
  m.width = width / 2;
  m.height = height / 2;
  const auto n = static_cast<std::size_t>(m.width) * static_cast<std::size_t>(m.height);
  m.skin.assign(n, 0);
  m.gold.assign(n, 0);
  m.foreground.assign(n, 0);
  return m;
}

CellClassifier::CellClassifier(int width, int height, const ColourLut& lut,
                               const BackgroundOptions& options)
    : width_(width / 2), height_(height / 2), lut_(lut), options_(options) {
  const auto n = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  background_.assign(3 * n, 0);
  raw_ = make_cell_masks(width, height);
  scratch_.assign(2 * n, 0);
}

template <typename Reader>
void CellClassifier::run(const ImageView& view, Reader read, CellMasks& out) {
  const bool packed = view.format != PixelFormat::i420;
  const bool have_bg = background_frames_ > 0;
  const int thr16 = options_.threshold * 16;
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      const Cell c = read(x, y);
      const auto i = static_cast<std::size_t>(y * width_ + x);
      std::uint16_t* bg = &background_[3 * i];
      const int c0 = c.c0 << 4, c1 = c.c1 << 4, c2 = c.c2 << 4;
      bool fg = true;
      if (have_bg) {
        const int d = std::abs(c0 - bg[0]) + std::abs(c1 - bg[1]) + std::abs(c2 - bg[2]);
        fg = d > thr16;
        const int shift = fg ? options_.foreground_shift : options_.background_shift;
        bg[0] = static_cast<std::uint16_t>(bg[0] + ((c0 - bg[0]) >> shift));
        bg[1] = static_cast<std::uint16_t>(bg[1] + ((c1 - bg[1]) >> shift));
        bg[2] = static_cast<std::uint16_t>(bg[2] + ((c2 - bg[2]) >> shift));
      } else {
        bg[0] = static_cast<std::uint16_t>(c0), bg[1] = static_cast<std::uint16_t>(c1);
        bg[2] = static_cast<std::uint16_t>(c2);
      }
      const std::uint8_t cls = packed ? lut_.rgb(c.c0, c.c1, c.c2) : lut_.yuv(c.c0, c.c1, c.c2);
      raw_.foreground[i] = fg;
      raw_.skin[i] = fg && cls == kSkin;
      raw_.gold[i] = fg && cls == kGold;
    }
  }
  if (!have_bg) background_frames_ = 1;
  const int w = width_, h = height_;
  std::uint8_t* a = scratch_.data();
  std::uint8_t* t = scratch_.data() + static_cast<std::size_t>(w * h);
  out.width = w;
  out.height = h;
  // Open (drop specks) then close (fill pinholes and hairline gaps).
  for (auto [src, dst] : {std::pair{&raw_.skin, &out.skin}, std::pair{&raw_.gold, &out.gold}}) {
    erode3x3(src->data(), a, t, w, h);
    dilate3x3(a, dst->data(), t, w, h);
    dilate3x3(dst->data(), a, t, w, h);
    erode3x3(a, dst->data(), t, w, h);
  }
  std::copy(raw_.foreground.begin(), raw_.foreground.end(), out.foreground.begin());
}

void CellClassifier::classify(const ImageView& view, CellMasks& out) {
  if (view.format == PixelFormat::i420) {
    run(view,
        I420Reader{view.planes[0], view.planes[1], view.planes[2], view.strides[0], view.strides[1],
                   view.strides[2]},
        out);
  } else {
    const bool bgr = view.format == PixelFormat::bgr;
    run(view, PackedReader{view.planes[0], view.strides[0], bgr ? 2 : 0, bgr ? 0 : 2}, out);
  }
}

void CellClassifier::learn_background(const ImageView& view) {
  const bool packed = view.format != PixelFormat::i420;
  const PackedReader pr{view.planes[0], view.strides[0], view.format == PixelFormat::bgr ? 2 : 0,
                        view.format == PixelFormat::bgr ? 0 : 2};
  const I420Reader yr{view.planes[0],  view.planes[1],  view.planes[2],
                      view.strides[0], view.strides[1], view.strides[2]};
  const int n = background_frames_ + 1;
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x) {
      const Cell c = packed ? pr(x, y) : yr(x, y);
      std::uint16_t* bg = &background_[3 * static_cast<std::size_t>(y * width_ + x)];
      const int v[3] = {c.c0 << 4, c.c1 << 4, c.c2 << 4};
      for (int k = 0; k < 3; ++k) bg[k] = static_cast<std::uint16_t>(bg[k] + (v[k] - bg[k]) / n);
    }
  background_frames_ = n;
  background_is_yuv_ = !packed;
}

float CellClassifier::background_luma() const {
  double sum = 0;
  const std::size_t cells = background_.size() / 3;
  for (std::size_t i = 0; i < cells; ++i) {
    const std::uint16_t* bg = &background_[3 * i];
    sum += background_is_yuv_ ? bg[0] : 0.299 * bg[0] + 0.587 * bg[1] + 0.114 * bg[2];
  }
  return cells ? static_cast<float>(sum / static_cast<double>(cells) / 16.0) : 0.0f;
}

}  // namespace mocap::tracking
