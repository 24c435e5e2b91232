// The first stage: each 2x2 block of pixels (a "cell", the chroma resolution of YUV420) becomes
// a colour class (skin, gold, other), gated by a running background model of the static camera,
// then cleaned up morphologically. Every buffer is sized at construction.
#pragma once

#include <cstdint>
#include <vector>

#include "mocap/core/tracking/colour_lut.h"
#include "mocap/core/tracking/image_view.h"

namespace mocap::tracking {

struct BackgroundOptions {
  // A cell is foreground when the sum of its three channels' absolute differences from the
  // background mean exceeds this (8-bit levels; sensor noise and drift stay well below it).
  int threshold = 36;
  // Running-mean update rates, as shifts (rate 2^-shift): background cells follow drift fast,
  // foreground cells are absorbed only very slowly (a dancer standing still stays foreground).
  int background_shift = 4;
  int foreground_shift = 9;
};

// A binary mask per class at cell resolution (width/2 x height/2), values 0 or 1.
struct CellMasks {
  int width = 0, height = 0;
  std::vector<std::uint8_t> skin, gold, foreground;
  std::uint8_t at(const std::vector<std::uint8_t>& m, int x, int y) const {
    return m[static_cast<std::size_t>(y * width + x)];
  }
};

// Masks for a frame of the given size (width/2 x height/2 cells), all 0.
CellMasks make_cell_masks(int width, int height);

class CellClassifier {
 public:
  // `width`, `height`: the frame size (even).
  CellClassifier(int width, int height, const ColourLut& lut, const BackgroundOptions& options);
  CellClassifier(const CellClassifier&) = delete;
  CellClassifier& operator=(const CellClassifier&) = delete;

  // Sets the background from an empty frame (averaged with earlier calls).
  void learn_background(const ImageView& view);
  bool has_background() const { return background_frames_ > 0; }
  // Mean luma of the learned background (BT.601), 0..255.
  float background_luma() const;
  // Classifies a checked frame (check_view) into masks, cleaned (open then close, 3x3), and
  // updates the background. Allocates nothing.
  void classify(const ImageView& view, CellMasks& out);
  // The same masks before clean-up (for tests and pictures).
  const CellMasks& raw() const { return raw_; }

 private:
  template <typename Reader>
  void run(const ImageView& view, Reader read, CellMasks& out);

  int width_, height_;
  const ColourLut& lut_;
  BackgroundOptions options_;
  std::vector<std::uint16_t> background_;  // per cell, 3 channels, 8.4 fixed point
  int background_frames_ = 0;
  bool background_is_yuv_ = false;
  CellMasks raw_;
  std::vector<std::uint8_t> scratch_;
};

// 3x3 binary erosion / dilation (outside the mask counts as 0). OpenCV's morphologyEx allocates
// its filter engine on every call (18 heap allocations per call, measured), which the frame loop
// must not do; these are the same operation on 0/1 bytes.
void erode3x3(const std::uint8_t* src, std::uint8_t* dst, std::uint8_t* tmp, int w, int h);
void dilate3x3(const std::uint8_t* src, std::uint8_t* dst, std::uint8_t* tmp, int w, int h);

}  // namespace mocap::tracking
