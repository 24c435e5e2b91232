// BlazePose's landmark network on a region of the frame (see pose_landmarks.h).
#include "mocap/core/keypoints/pose_landmarks.h"

#include <algorithm>
#include <cmath>

#include "mocap/core/keypoints/tensor_input.h"
#include "sigmoid.h"

namespace mocap::keypoints {
namespace {

constexpr int kLandmarkInput = 256;
constexpr int kPoints = 39;  // the network's points: 33 body, 2 alignment, 4 unused
constexpr int kHeatmap = 64;
constexpr float kLandmarkMargin = 1.25f;

}  // namespace

Region PoseLandmarks::next_region() const {
  return region_from_alignment(points[landmark::align_centre].image,
                               points[landmark::align_scale].image, kLandmarkMargin);
}

Result<std::unique_ptr<PoseLandmarker>> PoseLandmarker::create(Graph graph,
                                                               const LandmarkerOptions& options) {
  if (graph.inputs.size() != 1 || graph.tensors[static_cast<std::size_t>(graph.inputs[0])].shape !=
                                      std::vector<int>{1, kLandmarkInput, kLandmarkInput, 3})
    return Error{"not a pose landmark network: its input is not 1 x 256 x 256 x 3"};
  std::string points, presence, heatmap, world;
  for (int o : graph.outputs) {
    const GraphTensor& t = graph.tensors[static_cast<std::size_t>(o)];
    if (t.shape == std::vector<int>{1, 5 * kPoints}) points = t.name;
    if (t.shape == std::vector<int>{1, 1}) presence = t.name;
    if (t.shape == std::vector<int>{1, kHeatmap, kHeatmap, kPoints}) heatmap = t.name;
    if (t.shape == std::vector<int>{1, 3 * kPoints}) world = t.name;
  }
  if (points.empty() || presence.empty())
    return Error{"not a pose landmark network: it lacks the [1, 195] and [1, 1] outputs"};
  if (options.heatmap_refinement && heatmap.empty())
    return Error{"the landmark network has no [1, 64, 64, 39] heatmap output to refine with"};
  if (options.world_depth && world.empty())
    return Error{"the landmark network has no [1, 117] world-point output to take depths from"};
  NetworkOptions no;
  no.threads = options.threads;
  no.outputs = {points, presence};
  if (options.heatmap_refinement) no.outputs.push_back(heatmap);
  if (options.world_depth) no.outputs.push_back(world);
  auto n = Network::create(std::move(graph), no);
  if (!n) return Error{n.error()};
  std::unique_ptr<PoseLandmarker> l(new PoseLandmarker(std::move(*n), options));
  int next = 2;
  if (options.heatmap_refinement) l->heatmap_output_ = next++;
  if (options.world_depth) l->world_output_ = next++;
  return l;
}

PoseLandmarker::PoseLandmarker(std::unique_ptr<Network> network, const LandmarkerOptions& options)
    : network_(std::move(network)), options_(options) {}

void PoseLandmarker::refine(
    std::array<Eigen::Vector2f, kLandmarksWithAlignment>& tensor_points) const {
  // Each point moves to the confidence-weighted mean of the heatmap's 7 x 7 cells around it,
  // when the best of them is confident (at least 0.5).
  constexpr int kHalf = 3;
  const float* hm = network_->output(heatmap_output_).data();
  for (int i = 0; i < kLandmarksWithAlignment; ++i) {
    Eigen::Vector2f& p = tensor_points[static_cast<std::size_t>(i)];
    const int cx = static_cast<int>(p.x() / kLandmarkInput * kHeatmap),
              cy = static_cast<int>(p.y() / kLandmarkInput * kHeatmap);
    float sum = 0, best = 0, wx = 0, wy = 0;
    for (int y = std::max(0, cy - kHalf); y < std::min(kHeatmap, cy + kHalf + 1); ++y)
      for (int x = std::max(0, cx - kHalf); x < std::min(kHeatmap, cx + kHalf + 1); ++x) {
        const float c = detail::sigmoid(hm[(y * kHeatmap + x) * kPoints + i]);
        sum += c;
        best = std::max(best, c);
        wx += static_cast<float>(x) * c;
        wy += static_cast<float>(y) * c;
      }
    if (best >= 0.5f && sum > 0)
      p = Eigen::Vector2f(wx, wy) / sum * (static_cast<float>(kLandmarkInput) / kHeatmap);
  }
}

Status PoseLandmarker::run(const tracking::ImageView& image, const Region& region,
                           PoseLandmarks& out) {
  region_to_tensor(image, region, kLandmarkInput, {0.0f, 1.0f}, network_->input());
  if (auto s = network_->run(); !s) return s;
  const float* raw = network_->output(0).data();
  std::array<Eigen::Vector2f, kLandmarksWithAlignment> xy;
  for (int i = 0; i < kLandmarksWithAlignment; ++i)
    xy[static_cast<std::size_t>(i)] = {raw[5 * i], raw[5 * i + 1]};
  if (options_.heatmap_refinement) refine(xy);
  out.region = region;
  out.presence = network_->output(1)[0];
  const float z_scale = region.size / static_cast<float>(kLandmarkInput);
  for (int i = 0; i < kLandmarksWithAlignment; ++i) {
    Landmark& l = out.points[static_cast<std::size_t>(i)];
    l.image = tensor_to_image(region, xy[static_cast<std::size_t>(i)], kLandmarkInput);
    l.z = raw[5 * i + 2] * z_scale;
    l.visibility = detail::sigmoid(raw[5 * i + 3]);
    l.presence = detail::sigmoid(raw[5 * i + 4]);
  }
  if (options_.world_depth) world_depths(out);
  return Ok{};
}

void PoseLandmarker::world_depths(PoseLandmarks& out) const {
  // World points are metres about the hips, x right and y down as in the image; their scale in
  // image px is the least-squares fit of the image points' offsets from the hips to theirs.
  const float* w = network_->output(world_output_).data();
  const Eigen::Vector2f hips =
      0.5f * (out.points[landmark::left_hip].image + out.points[landmark::right_hip].image);
  float num = 0, den = 0;
  for (int i = 0; i < kLandmarks; ++i) {
    const Eigen::Vector2f world_xy(w[3 * i], w[3 * i + 1]);
    num += world_xy.dot(out.points[static_cast<std::size_t>(i)].image - hips);
    den += world_xy.squaredNorm();
  }
  const float px_per_m = den > 0 ? num / den : 0.0f;
  for (int i = 0; i < kLandmarksWithAlignment; ++i)
    out.points[static_cast<std::size_t>(i)].z = px_per_m * w[3 * i + 2];
}

}  // namespace mocap::keypoints
