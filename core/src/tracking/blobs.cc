// Connected components of a cell mask as runs (see blobs.h).
#include "mocap/core/tracking/blobs.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace mocap::tracking {

void Moments::add_run(int y, int x0, int x1) {
  const double k = x1 - x0 + 1;
  const auto s2 = [](double m) { return m * (m + 1) * (2 * m + 1) / 6; };  // sum of i^2, 0..m
  const double sum_x = k * (x0 + x1) / 2.0;
  n += k;
  sx += sum_x;
  sy += k * y;
  sxx += s2(x1) - s2(x0 - 1);
  sxy += sum_x * y;
  syy += k * double(y) * y;
}

float Ellipse::half_length() const { return std::sqrt(3.0f * major); }

Ellipse ellipse_of(const Moments& m) {
  Ellipse e;
  const double mx = m.sx / m.n, my = m.sy / m.n;
  // Cell (i, j) covers pixels 2i..2i+1: its centre is at 2i + 0.5; a cell's own spread adds 1/3.
  const double cxx = m.sxx / m.n - mx * mx, cxy = m.sxy / m.n - mx * my,
               cyy = m.syy / m.n - my * my;
  e.centre = {static_cast<float>(2 * mx + 0.5), static_cast<float>(2 * my + 0.5)};
  e.cov << static_cast<float>(4 * cxx + 1.0 / 3), static_cast<float>(4 * cxy),
      static_cast<float>(4 * cxy), static_cast<float>(4 * cyy + 1.0 / 3);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2f> eig(e.cov);
  e.major = std::max(eig.eigenvalues()(1), 1e-3f);
  e.minor = std::max(eig.eigenvalues()(0), 1e-3f);
  e.axis = eig.eigenvectors().col(1).normalized();
  e.area_px = static_cast<float>(4 * m.n);
  return e;
}

BlobLabeller::BlobLabeller(int max_runs, int max_blobs)
    : runs_(static_cast<std::size_t>(max_runs)),
      parent_(static_cast<std::size_t>(max_runs)),
      root_blob_(static_cast<std::size_t>(max_runs)),
      scratch_(static_cast<std::size_t>(max_runs)),
      blobs_(static_cast<std::size_t>(max_blobs)),
      order_(static_cast<std::size_t>(max_runs)) {}

int BlobLabeller::find(int a) {
  while (parent_[static_cast<std::size_t>(a)] != a) {
    const auto i = static_cast<std::size_t>(a);
    parent_[i] = parent_[static_cast<std::size_t>(parent_[i])];  // path halving
    a = parent_[i];
  }
  return a;
}

void BlobLabeller::label(const std::uint8_t* mask, int w, int h, int min_cells) {
  const int capacity = static_cast<int>(runs_.size());
  run_count_ = 0;
  overflowed_ = false;
  int prev_begin = 0, prev_end = 0;  // runs of the previous row
  for (int y = 0; y < h && !overflowed_; ++y) {
    const std::uint8_t* row = mask + static_cast<std::ptrdiff_t>(y) * w;
    const int row_begin = run_count_;
    int p = prev_begin;
    for (int x = 0; x < w;) {
      if (!row[x]) {
        ++x;
        continue;
      }
      const int x0 = x;
      while (x < w && row[x]) ++x;
      const int x1 = x - 1;
      if (run_count_ == capacity) {
        overflowed_ = true;
        break;
      }
      const int r = run_count_++;
      runs_[static_cast<std::size_t>(r)] = {static_cast<std::int16_t>(y),
                                            static_cast<std::int16_t>(x0),
                                            static_cast<std::int16_t>(x1), r};
      parent_[static_cast<std::size_t>(r)] = r;
      // 8-connected: previous-row runs overlapping x0-1 .. x1+1.
      while (p < prev_end && runs_[static_cast<std::size_t>(p)].x1 < x0 - 1) ++p;
      for (int q = p; q < prev_end && runs_[static_cast<std::size_t>(q)].x0 <= x1 + 1; ++q) {
        const int a = find(r), b = find(q);
        if (a != b) parent_[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
      }
      if (p > prev_begin) --p;  // the last overlapping run may touch the next run too
    }
    prev_begin = row_begin;
    prev_end = run_count_;
  }
  // Accumulate per root.
  int roots = 0;
  for (int r = 0; r < run_count_; ++r) root_blob_[static_cast<std::size_t>(r)] = -1;
  for (int r = 0; r < run_count_; ++r) {
    Run& run = runs_[static_cast<std::size_t>(r)];
    const int root = find(r);
    std::int32_t& slot = root_blob_[static_cast<std::size_t>(root)];
    if (slot < 0) {
      slot = roots++;
      Blob& b = scratch_[static_cast<std::size_t>(slot)];
      b = Blob{};
      b.min_x = run.x0, b.max_x = run.x1, b.min_y = b.max_y = run.y;
    }
    Blob& b = scratch_[static_cast<std::size_t>(slot)];
    b.moments.add_run(run.y, run.x0, run.x1);
    b.min_x = std::min<int>(b.min_x, run.x0);
    b.max_x = std::max<int>(b.max_x, run.x1);
    b.min_y = std::min<int>(b.min_y, run.y);
    b.max_y = std::max<int>(b.max_y, run.y);
    run.label = slot;
  }
  // Keep the large ones, largest first.
  int kept = 0;
  for (int i = 0; i < roots; ++i)
    if (scratch_[static_cast<std::size_t>(i)].moments.n >= min_cells)
      order_[static_cast<std::size_t>(kept++)] = i;
  std::sort(order_.begin(), order_.begin() + kept, [&](int a, int b) {
    return scratch_[static_cast<std::size_t>(a)].moments.n >
           scratch_[static_cast<std::size_t>(b)].moments.n;
  });
  const int max_blobs = static_cast<int>(blobs_.size());
  if (kept > max_blobs) overflowed_ = true;
  blob_count_ = std::min(kept, max_blobs);
  // Provisional slot -> final index (reusing root_blob_ as the table).
  for (int i = 0; i < roots; ++i) root_blob_[static_cast<std::size_t>(i)] = -1;
  for (int k = 0; k < blob_count_; ++k) {
    const int slot = order_[static_cast<std::size_t>(k)];
    blobs_[static_cast<std::size_t>(k)] = scratch_[static_cast<std::size_t>(slot)];
    root_blob_[static_cast<std::size_t>(slot)] = k;
  }
  for (int r = 0; r < run_count_; ++r) {
    Run& run = runs_[static_cast<std::size_t>(r)];
    run.label = root_blob_[static_cast<std::size_t>(run.label)];
  }
}

}  // namespace mocap::tracking
