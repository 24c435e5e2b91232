// The skin-colour model: training, the ratio table, its file (see skin_model.h).
#include "mocap/core/tracking/skin_model.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace mocap::tracking {
namespace {

constexpr std::string_view kMagic = "mocap-skin-model 1";

std::uint8_t clamp_u8(float v) {
  return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
}

std::uint32_t fnv1a(const std::uint8_t* data, std::size_t n) {
  std::uint32_t h = 2166136261u;
  for (std::size_t i = 0; i < n; ++i) h = (h ^ data[i]) * 16777619u;
  return h;
}

// Splits off the next line (without '\n' or '\r').
std::string_view next_line(std::string_view& text) {
  const std::size_t end = text.find('\n');
  std::string_view line = text.substr(0, end);
  text = end == std::string_view::npos ? std::string_view{} : text.substr(end + 1);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return line;
}

// Reads up to 4 integers separated by commas or whitespace; returns how many.
int read_ints(std::string_view line, int (&out)[4], bool& junk) {
  int n = 0;
  junk = false;
  const char* p = line.data();
  const char* end = p + line.size();
  while (p < end) {
    while (p < end && (*p == ' ' || *p == '\t' || *p == ',')) ++p;
    if (p == end) break;
    if (n == 4) {
      junk = true;
      return n;
    }
    auto [q, ec] = std::from_chars(p, end, out[n]);
    if (ec != std::errc{}) {
      junk = true;
      return n;
    }
    ++n;
    p = q;
  }
  return n;
}

}  // namespace

Ycc to_ycc(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  const float R = r, G = g, B = b;
  return {clamp_u8(0.299f * R + 0.587f * G + 0.114f * B),
          clamp_u8(128.0f - 0.168736f * R - 0.331264f * G + 0.5f * B),
          clamp_u8(128.0f + 0.5f * R - 0.418688f * G - 0.081312f * B)};
}

Result<SkinModel> SkinModel::train(const std::vector<SkinSample>& samples,
                                   const SkinTrainOptions& options) {
  std::vector<double> skin(kCells, 0.0), other(kCells, 0.0);
  double n_skin = 0, n_other = 0;
  std::vector<int> cell_of(samples.size());
  const std::vector<float> unit_gain = {1.0f};
  const std::vector<float>& gains = options.light_gains.empty() ? unit_gain : options.light_gains;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const SkinSample& s = samples[i];
    cell_of[i] = cell(to_ycc(s.r, s.g, s.b));
    for (float g : gains) {
      const auto scale = [g](std::uint8_t v) { return clamp_u8(g * static_cast<float>(v)); };
      const int c = cell(to_ycc(scale(s.r), scale(s.g), scale(s.b)));
      (s.skin ? skin : other)[static_cast<std::size_t>(c)] += 1.0;
      (s.skin ? n_skin : n_other) += 1.0;
    }
  }
  if (n_skin == 0) return Error{"skin model: no skin samples to train on"};
  if (n_other == 0) return Error{"skin model: no non-skin samples to train on"};
  if (options.smooth) {
    // Separable [1 2 1] in Cb, Cr and luma band.
    const auto blur = [](std::vector<double>& h) {
      std::vector<double> t(h.size());
      const int strides[3] = {1, kChromaBins, kChromaBins * kChromaBins};
      const int sizes[3] = {kChromaBins, kChromaBins, kLumaBands};
      for (int axis = 0; axis < 3; ++axis) {
        for (int i = 0; i < kCells; ++i) {
          const int pos = i / strides[axis] % sizes[axis];
          double v = 2 * h[static_cast<std::size_t>(i)], w = 2;
          if (pos > 0) v += h[static_cast<std::size_t>(i - strides[axis])], w += 1;
          if (pos + 1 < sizes[axis]) v += h[static_cast<std::size_t>(i + strides[axis])], w += 1;
          t[static_cast<std::size_t>(i)] = v / w;
        }
        h.swap(t);
      }
    };
    blur(skin);
    blur(other);
  }
  // Likelihood ratio per cell, with a small floor so unseen colours are decided by the prior.
  std::vector<float> ratio(kCells);
  const double eps = 1e-7;
  for (int i = 0; i < kCells; ++i) {
    const auto k = static_cast<std::size_t>(i);
    ratio[k] = static_cast<float>((skin[k] / n_skin + eps * 1e-3) / (other[k] / n_other + eps));
  }
  // Threshold: best F1 on the training samples over a log grid.
  float best_t = 1, best_f1 = -1;
  for (float lt = -4.0f; lt <= 6.0f; lt += 0.05f) {
    const float t = std::exp(lt);
    double tp = 0, fp = 0, fn = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const bool yes = ratio[static_cast<std::size_t>(cell_of[i])] > t;
      if (yes && samples[i].skin)
        ++tp;
      else if (yes)
        ++fp;
      else if (samples[i].skin)
        ++fn;
    }
    const float f1 = static_cast<float>(2 * tp / std::max(1.0, 2 * tp + fp + fn));
    if (f1 > best_f1) best_f1 = f1, best_t = t;
  }
  SkinModel m;
  m.threshold_ = best_t;
  for (int i = 0; i < kCells; ++i)
    m.table_[static_cast<std::size_t>(i)] = ratio[static_cast<std::size_t>(i)] > best_t ? 1 : 0;
  return m;
}

std::string SkinModel::save() const {
  std::string out(kMagic);
  char buf[64];
  out += "\nluma_bands " + std::to_string(kLumaBands) + "\nchroma_bins " +
         std::to_string(kChromaBins) + "\n";
  std::snprintf(buf, sizeof buf, "threshold %.6g\n", static_cast<double>(threshold_));
  out += buf;
  out += "note " + note_ + "\n";
  // One line per (luma band, Cb bin): the Cr bins as '0'/'1'.
  for (int row = 0; row < kLumaBands * kChromaBins; ++row) {
    for (int cr = 0; cr < kChromaBins; ++cr)
      out += table_[static_cast<std::size_t>(row * kChromaBins + cr)] ? '1' : '0';
    out += '\n';
  }
  std::snprintf(buf, sizeof buf, "checksum %08x\nend\n", fnv1a(table_.data(), table_.size()));
  out += buf;
  return out;
}

Result<SkinModel> SkinModel::parse(std::string_view text) {
  SkinModel m;
  int line_no = 0;
  const auto bad = [&](const std::string& what) {
    return Error{"skin model, line " + std::to_string(line_no) + ": " + what};
  };
  const auto field = [&](std::string_view key, std::string_view& value) -> bool {
    const std::string_view line = next_line(text);
    ++line_no;
    if (line.substr(0, key.size()) != key || line.size() <= key.size() || line[key.size()] != ' ')
      return false;
    value = line.substr(key.size() + 1);
    return true;
  };
  ++line_no;
  if (next_line(text) != kMagic)
    return bad("not a mocap skin model (expected \"" + std::string(kMagic) + "\")");
  std::string_view v;
  if (!field("luma_bands", v) || v != std::to_string(kLumaBands))
    return bad("expected luma_bands " + std::to_string(kLumaBands));
  if (!field("chroma_bins", v) || v != std::to_string(kChromaBins))
    return bad("expected chroma_bins " + std::to_string(kChromaBins));
  if (!field("threshold", v)) return bad("expected threshold");
  {
    const std::string s(v);
    char* end = nullptr;
    m.threshold_ = std::strtof(s.c_str(), &end);
    if (end == s.c_str() || *end != '\0' || !(m.threshold_ > 0)) return bad("bad threshold");
  }
  {
    const std::string_view line = next_line(text);
    ++line_no;
    if (line.substr(0, 4) != "note") return bad("expected note");
    m.note_ = std::string(line.size() > 5 ? line.substr(5) : std::string_view{});
  }
  for (int row = 0; row < kLumaBands * kChromaBins; ++row) {
    const std::string_view line = next_line(text);
    ++line_no;
    if (static_cast<int>(line.size()) != kChromaBins)
      return bad("table row has " + std::to_string(line.size()) + " cells, expected " +
                 std::to_string(kChromaBins));
    for (int cr = 0; cr < kChromaBins; ++cr) {
      const char c = line[static_cast<std::size_t>(cr)];
      if (c != '0' && c != '1') return bad("table cell is not 0 or 1");
      m.table_[static_cast<std::size_t>(row * kChromaBins + cr)] = c == '1' ? 1 : 0;
    }
  }
  if (!field("checksum", v)) return bad("expected checksum");
  char buf[16];
  std::snprintf(buf, sizeof buf, "%08x", fnv1a(m.table_.data(), m.table_.size()));
  if (v != buf) return bad("checksum mismatch: the table is damaged");
  ++line_no;
  if (next_line(text) != "end") return bad("expected end");
  return m;
}

Result<std::vector<SkinSample>> parse_skin_samples(std::string_view text) {
  std::vector<SkinSample> out;
  // CSV (r,g,b,label 1/0) when the first line has a comma; else UCI (B G R label 1/2).
  const bool csv = text.substr(0, text.find('\n')).find(',') != std::string_view::npos;
  int line_no = 0;
  while (!text.empty()) {
    const std::string_view line = next_line(text);
    ++line_no;
    if (line.find_first_not_of(" \t") == std::string_view::npos) continue;
    int v[4];
    bool junk = false;
    const int n = read_ints(line, v, junk);
    if (line_no == 1 && (junk || n < 4)) continue;  // header line
    const std::string where = "samples, line " + std::to_string(line_no) + ": ";
    if (junk || n != 4) return Error{where + "expected 4 integers"};
    for (int k = 0; k < 3; ++k)
      if (v[k] < 0 || v[k] > 255) return Error{where + "colour value outside 0..255"};
    SkinSample s;
    if (csv) {
      s.r = static_cast<std::uint8_t>(v[0]), s.g = static_cast<std::uint8_t>(v[1]);
      s.b = static_cast<std::uint8_t>(v[2]);
      if (v[3] != 0 && v[3] != 1) return Error{where + "label must be 1 (skin) or 0 (not)"};
      s.skin = v[3] == 1;
    } else {
      s.b = static_cast<std::uint8_t>(v[0]), s.g = static_cast<std::uint8_t>(v[1]);
      s.r = static_cast<std::uint8_t>(v[2]);
      if (v[3] != 1 && v[3] != 2) return Error{where + "UCI label must be 1 (skin) or 2 (not)"};
      s.skin = v[3] == 1;
    }
    out.push_back(s);
  }
  if (out.empty()) return Error{"samples: no rows"};
  return out;
}

void split_samples(const std::vector<SkinSample>& all, int k, std::vector<SkinSample>& train,
                   std::vector<SkinSample>& held_out) {
  train.clear();
  held_out.clear();
  for (std::size_t i = 0; i < all.size(); ++i)
    (static_cast<int>(i % static_cast<std::size_t>(k)) == k - 1 ? held_out : train)
        .push_back(all[i]);
}

}  // namespace mocap::tracking
