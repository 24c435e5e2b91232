// Connected components of a cell mask (8-connected), found as runs of set cells joined by a
// union-find, with each blob's area, bounding box and second moments: the ellipse fit of paper
// §3.3. cv::connectedComponentsWithStats allocates on every call (18-42 heap allocations,
// measured), so the frame loop uses this fixed-capacity labeller instead.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace mocap::tracking {

// Sums over a set of cells (cell coordinates): enough for area, centroid and covariance.
struct Moments {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  void add(const Moments& o) {
    n += o.n, sx += o.sx, sy += o.sy, sxx += o.sxx, sxy += o.sxy, syy += o.syy;
  }
  void add_run(int y, int x0, int x1);  // cells x0..x1 inclusive of row y
  void add_cell(int x, int y) {
    n += 1, sx += x, sy += y, sxx += double(x) * x, sxy += double(x) * y, syy += double(y) * y;
  }
};

// An ellipse in image pixels: centre and covariance of the cells it covers. Its major axis is
// `axis` (unit), with spread sqrt(major) along it.
struct Ellipse {
  Eigen::Vector2f centre{0, 0};
  Eigen::Matrix2f cov = Eigen::Matrix2f::Identity();
  Eigen::Vector2f axis{1, 0};
  float major = 1, minor = 1;  // eigenvalues of cov, px^2, major >= minor
  float area_px = 0;           // pixels covered (cells x 4)
  // Half the length of a uniform bar with this spread along its axis: sqrt(3 * major).
  float half_length() const;
};
// The ellipse of cells in the mask's cell grid (a cell is 2x2 pixels). Needs n > 0.
Ellipse ellipse_of(const Moments& m);

struct Run {
  std::int16_t y, x0, x1;
  std::int32_t label;  // provisional label; after labelling, the blob index or -1 (too small)
};

struct Blob {
  Moments moments;
  int min_x = 0, min_y = 0, max_x = 0, max_y = 0;  // cells, inclusive
};

class BlobLabeller {
 public:
  // Capacity: the most runs and blobs a frame may have; beyond them cells are ignored and
  // overflowed() says so.
  BlobLabeller(int max_runs, int max_blobs);

  // Labels `mask` (w x h, 0/1) and keeps blobs of at least `min_cells` cells, largest first.
  void label(const std::uint8_t* mask, int w, int h, int min_cells);
  int blob_count() const { return blob_count_; }
  const Blob& blob(int i) const { return blobs_[static_cast<std::size_t>(i)]; }
  // Every run with its blob index (-1: dropped), to revisit a blob's cells.
  const Run* runs() const { return runs_.data(); }
  int run_count() const { return run_count_; }
  bool overflowed() const { return overflowed_; }

 private:
  int find(int a);
  std::vector<Run> runs_;
  std::vector<std::int32_t> parent_;
  std::vector<std::int32_t> root_blob_;
  std::vector<Blob> scratch_;
  std::vector<Blob> blobs_;
  std::vector<std::int32_t> order_;
  int run_count_ = 0, blob_count_ = 0;
  bool overflowed_ = false;
};

}  // namespace mocap::tracking
