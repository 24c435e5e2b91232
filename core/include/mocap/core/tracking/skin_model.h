// The skin-colour model: a Bayes ratio of skin to non-skin colour histograms over chrominance
// (Cb, Cr, 32 x 32 bins) in a few coarse luma bands, thresholded into a decision table. Feris et
// al. (2000), which the paper follows, model skin in chrominance; the coarse luma bands let the
// chrominance region shift with brightness (dark skin is redder in Cb/Cr than light skin under
// the same light) without making the model depend on exposure in detail. Applied through lookup
// tables (colour_lut.h), so each pixel costs one load.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "mocap/core/result.h"

namespace mocap::tracking {

struct SkinSample {
  std::uint8_t r = 0, g = 0, b = 0;
  bool skin = false;
};

// BT.601 full-range YCbCr, the camera's own YUV (JPEG/libcamera "sYCC").
struct Ycc {
  std::uint8_t y, cb, cr;
};
Ycc to_ycc(std::uint8_t r, std::uint8_t g, std::uint8_t b);

struct SkinTrainOptions {
  // Histogram smoothing (counts spread to the 8 chroma neighbours and the adjacent luma bands)
  // so that colours between training samples are judged by their neighbours.
  bool smooth = true;
  // Lighting: every sample is also counted at these global gains (colour x gain, clamped), so a
  // face in a dimmer or brighter hall than the training photos still falls on skin cells. A
  // global gain scales Y and the chroma offsets alike, which a chrominance-only model cannot
  // follow across its luma bands without seeing it.
  std::vector<float> light_gains = {0.5f, 0.65f, 0.8f, 1.0f, 1.2f};
};

class SkinModel {
 public:
  static constexpr int kLumaBands = 8;    // Y >> 5
  static constexpr int kChromaBins = 32;  // Cb >> 3, Cr >> 3
  static constexpr int kCells = kLumaBands * kChromaBins * kChromaBins;

  // Fits the model; the threshold on the ratio P(c | skin) / P(c | non-skin) is the one that
  // maximises F1 on the training samples. Errors: no skin or no non-skin samples.
  static Result<SkinModel> train(const std::vector<SkinSample>& samples,
                                 const SkinTrainOptions& options = {});
  // Reads the text format written by save(); errors name the line or field that is wrong
  // (including a checksum over the decision table, so a damaged file is caught).
  static Result<SkinModel> parse(std::string_view text);
  std::string save() const;

  bool is_skin(std::uint8_t r, std::uint8_t g, std::uint8_t b) const {
    return is_skin_ycc(to_ycc(r, g, b));
  }
  bool is_skin_ycc(Ycc c) const { return table_[cell(c)] != 0; }
  float threshold() const { return threshold_; }
  const std::string& note() const { return note_; }
  void set_note(std::string note) { note_ = std::move(note); }

 private:
  static int cell(Ycc c) {
    return ((c.y >> 5) * kChromaBins + (c.cb >> 3)) * kChromaBins + (c.cr >> 3);
  }

  std::array<std::uint8_t, kCells> table_{};
  float threshold_ = 1.0f;
  std::string note_;  // where it was trained (free text, one line)
};

// Reads labelled samples: either a CSV with a header line and r,g,b,label rows (label 1 = skin,
// 0 = not), or the UCI Skin Segmentation file (B G R label, whitespace separated, label 1 = skin,
// 2 = not; optional header). Errors name the line.
Result<std::vector<SkinSample>> parse_skin_samples(std::string_view text);

// Deterministic held-out split: every `k`-th sample (index % k == k - 1) is held out.
void split_samples(const std::vector<SkinSample>& all, int k, std::vector<SkinSample>& train,
                   std::vector<SkinSample>& held_out);

}  // namespace mocap::tracking
