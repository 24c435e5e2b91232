// BlazePose's person detector: its anchors and boxes (see pose_detector.h).
#include "mocap/core/keypoints/pose_detector.h"

#include <algorithm>
#include <cmath>

#include "mocap/core/keypoints/tensor_input.h"
#include "sigmoid.h"

namespace mocap::keypoints {
namespace {

constexpr int kDetectorInput = 224;
constexpr int kAnchors = 2254;
constexpr int kCoords = 12;  // box (x, y, w, h) and 4 points (x, y)
constexpr float kDetectorMargin = 1.25f;

// BlazePose's SSD anchors: feature maps of strides 8, 16 and 32 (the three stride-32 layers
// merged), two anchors per cell per layer, each of fixed unit size, centred in its cell.
std::vector<Eigen::Vector2f> make_anchors() {
  constexpr int strides[] = {8, 16, 32, 32, 32};
  constexpr int layers = 5;
  std::vector<Eigen::Vector2f> a;
  for (int l = 0; l < layers;) {
    int same = 0;
    while (l + same < layers && strides[l + same] == strides[l]) ++same;
    const int cells = (kDetectorInput + strides[l] - 1) / strides[l];
    for (int y = 0; y < cells; ++y)
      for (int x = 0; x < cells; ++x)
        for (int k = 0; k < 2 * same; ++k)
          a.emplace_back((static_cast<float>(x) + 0.5f) / static_cast<float>(cells),
                         (static_cast<float>(y) + 0.5f) / static_cast<float>(cells));
    l += same;
  }
  return a;
}

float iou(const PersonDetection& a, const PersonDetection& b) {
  const Eigen::Vector2f lo = a.box_min.cwiseMax(b.box_min), hi = a.box_max.cwiseMin(b.box_max);
  const Eigen::Vector2f d = (hi - lo).cwiseMax(0.0f);
  const float inter = d.x() * d.y();
  const auto area = [](const PersonDetection& p) { return (p.box_max - p.box_min).prod(); };
  const float uni = area(a) + area(b) - inter;
  return uni > 0 ? inter / uni : 0.0f;
}

}  // namespace

Region PersonDetection::region() const {
  return region_from_alignment(points[0], points[1], kDetectorMargin);
}

Result<std::unique_ptr<PoseDetector>> PoseDetector::create(Graph graph,
                                                           const DetectorOptions& options) {
  if (graph.inputs.size() != 1 || graph.tensors[static_cast<std::size_t>(graph.inputs[0])].shape !=
                                      std::vector<int>{1, kDetectorInput, kDetectorInput, 3})
    return Error{"not the pose detector: its input is not 1 x 224 x 224 x 3"};
  std::string boxes, scores;
  for (int o : graph.outputs) {
    const GraphTensor& t = graph.tensors[static_cast<std::size_t>(o)];
    if (t.shape == std::vector<int>{1, kAnchors, kCoords}) boxes = t.name;
    if (t.shape == std::vector<int>{1, kAnchors, 1}) scores = t.name;
  }
  if (boxes.empty() || scores.empty())
    return Error{"not the pose detector: it lacks the [1, 2254, 12] and [1, 2254, 1] outputs"};
  NetworkOptions no;
  no.threads = options.threads;
  no.outputs = {boxes, scores};
  auto n = Network::create(std::move(graph), no);
  if (!n) return Error{n.error()};
  return std::unique_ptr<PoseDetector>(new PoseDetector(std::move(*n), options));
}

PoseDetector::PoseDetector(std::unique_ptr<Network> network, const DetectorOptions& options)
    : network_(std::move(network)),
      options_(options),
      anchors_(make_anchors()),
      candidates_(kAnchors),
      decoded_(kAnchors),
      taken_(kAnchors, false) {}

PersonDetection PoseDetector::decode(int anchor, float score, const Region& letterbox) const {
  const float* raw = network_->output(0).data() + static_cast<std::ptrdiff_t>(anchor) * kCoords;
  const Eigen::Vector2f a = anchors_[static_cast<std::size_t>(anchor)];
  const auto point = [&](float x, float y) {
    const Eigen::Vector2f unit = Eigen::Vector2f(x, y) / static_cast<float>(kDetectorInput) + a;
    return tensor_to_image(letterbox, unit * static_cast<float>(kDetectorInput), kDetectorInput);
  };
  PersonDetection d;
  d.score = score;
  const Eigen::Vector2f centre = point(raw[0], raw[1]);
  const Eigen::Vector2f half = 0.5f * Eigen::Vector2f(raw[2], raw[3]).cwiseAbs() /
                               static_cast<float>(kDetectorInput) * letterbox.size;
  d.box_min = centre - half;
  d.box_max = centre + half;
  for (int k = 0; k < 4; ++k)
    d.points[static_cast<std::size_t>(k)] = point(raw[4 + 2 * k], raw[5 + 2 * k]);
  return d;
}

Status PoseDetector::detect(const tracking::ImageView& image, Detections& out) {
  out.count = out.dropped = 0;
  const Region letterbox = letterbox_region(image.width, image.height);
  region_to_tensor(image, letterbox, kDetectorInput, {-1.0f, 1.0f}, network_->input());
  if (auto s = network_->run(); !s) return s;
  const float* score = network_->output(1).data();
  int n = 0;
  for (int i = 0; i < kAnchors; ++i) {
    const float s = detail::sigmoid(score[i]);
    if (s >= options_.min_score) candidates_[static_cast<std::size_t>(n++)] = {s, i};
  }
  std::sort(candidates_.begin(), candidates_.begin() + n,
            [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  for (int i = 0; i < n; ++i) {
    decoded_[static_cast<std::size_t>(i)] =
        decode(candidates_[static_cast<std::size_t>(i)].anchor,
               candidates_[static_cast<std::size_t>(i)].score, letterbox);
    taken_[static_cast<std::size_t>(i)] = false;
  }
  // Weighted suppression: each best remaining box absorbs those that overlap it, its place and
  // points becoming their score-weighted mean (as BlazePose's graph does).
  for (int i = 0; i < n; ++i) {
    if (taken_[static_cast<std::size_t>(i)]) continue;
    const PersonDetection& top = decoded_[static_cast<std::size_t>(i)];
    PersonDetection merged = top;
    Eigen::Vector2f lo{0, 0}, hi{0, 0};
    std::array<Eigen::Vector2f, 4> pts{};
    pts.fill(Eigen::Vector2f::Zero());
    float total = 0;
    for (int j = i; j < n; ++j) {
      if (taken_[static_cast<std::size_t>(j)]) continue;
      const PersonDetection& c = decoded_[static_cast<std::size_t>(j)];
      if (j != i && iou(top, c) <= options_.overlap) continue;
      taken_[static_cast<std::size_t>(j)] = true;
      total += c.score;
      lo += c.score * c.box_min;
      hi += c.score * c.box_max;
      for (std::size_t k = 0; k < 4; ++k) pts[k] += c.score * c.points[k];
    }
    merged.box_min = lo / total;
    merged.box_max = hi / total;
    for (std::size_t k = 0; k < 4; ++k) merged.points[k] = pts[k] / total;
    if (out.count < kMaxDetections)
      out.items[static_cast<std::size_t>(out.count++)] = merged;
    else
      ++out.dropped;
  }
  return Ok{};
}

}  // namespace mocap::keypoints
