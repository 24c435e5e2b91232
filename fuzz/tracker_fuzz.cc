// libFuzzer target: the tracker fed arbitrary frames: any format, size, strides and bytes, as a
// broken camera, driver or video file could hand them over (the box's camera frames, mocap
// track-eval's video frames). Input layout, byte by byte:
//   0     pixel format: % 4 = 0 bgr, 1 rgb, 2 i420, 3 a value no format has (3 + byte / 4)
//   1     flags: 1 full body (else upper), 2 learn the background from the frame first,
//         4 odd tracker width, 8 frame size from bytes 4-5 (else the tracker's), 16 plane 0
//         missing, 32 U or V plane missing, 64 track the frame three times
//   2, 3  tracker size: width 2 x (byte % 161), height 2 x (byte % 121), so up to 320 x 240
//   4, 5  frame width and height (0-255) when flag 8 is set
//   6, 7  row stride slack of plane 0 and of the U/V planes: signed, added to the smallest valid
//         stride (negative: too small, which must be refused)
//   8...  pixel bytes, repeated to fill the planes (zeros if none)
// Every plane is its own buffer of stride x rows bytes, exactly what the view says it holds, so a
// read outside what the view describes is an ASan error. Tracker::create, learn_background and
// track must refuse a bad frame or size with an error saying what is wrong (and accept exactly
// the frames check_view accepts), never crash; a tracked frame's joints are finite numbers with
// confidences in [0, 1].
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <vector>

#include "mocap/core/tracking/image_view.h"
#include "mocap/core/tracking/skin_model.h"
#include "mocap/core/tracking/tracker.h"

namespace {

namespace tr = mocap::tracking;

const tr::SkinModel& skin() {
  static const tr::SkinModel model = [] {
    std::ifstream in(MOCAP_FUZZ_SKIN_MODEL, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    auto parsed = tr::SkinModel::parse(text.str());
    if (!parsed.ok()) std::abort();  // the shipped model must parse
    return *parsed;
  }();
  return model;
}

// A plane of `rows` rows of `stride` bytes (at least `min_stride`, so a too-small stride in the
// view does not make the buffer smaller than its rows), filled from the fuzzer's pixel bytes.
std::vector<std::uint8_t> plane(int stride, int min_stride, int rows, const std::uint8_t* pixels,
                                std::size_t n, std::size_t& offset) {
  const auto bytes = static_cast<std::size_t>(std::max(stride, min_stride)) *
                     static_cast<std::size_t>(std::max(rows, 0));
  std::vector<std::uint8_t> p(bytes, 0);
  for (std::size_t i = 0; n > 0 && i < bytes; ++i) p[i] = pixels[(offset + i) % n];
  offset += bytes;
  return p;
}

bool joints_sane(const tr::TrackedFrame& f) {
  for (std::size_t j = 0; j < f.joints.confidence.size(); ++j) {
    const float c = f.joints.confidence[j];
    if (!(c >= 0.0f && c <= 1.0f) || !f.joints.joints[j].allFinite()) return false;
  }
  return true;
}

// A refusal must say what is wrong with the frame.
void check_status(const mocap::Status& s, bool view_ok) {
  if (s.ok() != view_ok) std::abort();
  if (!s.ok() && s.error().rfind("frame: ", 0) != 0) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 8) return 0;
  const std::uint8_t flags = data[1];
  tr::TrackerConfig config;
  config.body = (flags & 1U) ? mocap::BodyKind::full : mocap::BodyKind::upper;
  config.width = 2 * (data[2] % 161) - ((flags & 4U) ? 1 : 0);
  config.height = 2 * (data[3] % 121);
  // Fewer runs than the default 20000: cheaper to set up per input, and a noisy frame reaches the
  // labeller's limit (cells dropped, and said so).
  config.max_runs = 2000;
  auto tracker = tr::Tracker::create(config, skin());
  if (!tracker.ok()) {
    if (tracker.error().empty()) std::abort();
    return 0;
  }

  tr::ImageView view;
  const int f = data[0] % 4;
  view.format =
      f < 3 ? static_cast<tr::PixelFormat>(f) : static_cast<tr::PixelFormat>(3 + data[0] / 4);
  view.width = (flags & 8U) ? data[4] : config.width;
  view.height = (flags & 8U) ? data[5] : config.height;
  const int slack0 = static_cast<std::int8_t>(data[6]);
  const int slack1 = static_cast<std::int8_t>(data[7]);
  const std::uint8_t* pixels = data + 8;
  const std::size_t n = size - 8;
  std::size_t offset = 0;
  std::vector<std::uint8_t> planes[3];
  if (view.format == tr::PixelFormat::i420) {
    const int cw = view.width / 2, ch = view.height / 2;
    view.strides[0] = view.width + slack0;
    view.strides[1] = view.strides[2] = cw + slack1;
    planes[0] = plane(view.strides[0], view.width, view.height, pixels, n, offset);
    planes[1] = plane(view.strides[1], cw, ch, pixels, n, offset);
    planes[2] = plane(view.strides[2], cw, ch, pixels, n, offset);
  } else {
    view.strides[0] = 3 * view.width + slack0;
    planes[0] = plane(view.strides[0], 3 * view.width, view.height, pixels, n, offset);
  }
  for (int p = 0; p < 3; ++p)
    if (!planes[p].empty()) view.planes[p] = planes[p].data();
  if (flags & 16U) view.planes[0] = nullptr;
  if (flags & 32U) view.planes[1 + (data[0] & 1U)] = nullptr;

  const bool view_ok = tr::check_view(view, config.width, config.height).ok();
  if (flags & 2U) check_status((*tracker)->learn_background(view), view_ok);
  tr::TrackedFrame out;
  for (int k = 0; k < ((flags & 64U) ? 3 : 1); ++k) {
    check_status((*tracker)->track(view, out), view_ok);
    if (view_ok && !joints_sane(out)) std::abort();
  }
  return 0;
}
