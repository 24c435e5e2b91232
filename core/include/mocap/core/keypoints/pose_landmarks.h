// BlazePose's landmark network on one region of a frame (region.h): 33 body points and 2
// alignment points, each with its depth relative to the hips, visibility and presence, and the
// pose's presence score. Only the landmark and presence heads are computed (the segmentation,
// heatmap and world-point heads are left out of the engine's graph unless the heatmap refinement
// is asked for). Fixed memory: run() allocates nothing.
#pragma once

#include <array>
#include <memory>

#include <Eigen/Core>

#include "mocap/core/keypoints/network.h"
#include "mocap/core/keypoints/region.h"
#include "mocap/core/keypoints/tflite_graph.h"
#include "mocap/core/result.h"
#include "mocap/core/tracking/image_view.h"

namespace mocap::keypoints {

// BlazePose's landmark numbering (its left is the person's left).
namespace landmark {
inline constexpr int nose = 0, left_eye = 2, right_eye = 5, left_ear = 7, right_ear = 8,
                     mouth_left = 9, mouth_right = 10, left_shoulder = 11, right_shoulder = 12,
                     left_elbow = 13, right_elbow = 14, left_wrist = 15, right_wrist = 16,
                     left_hip = 23, right_hip = 24, left_knee = 25, right_knee = 26,
                     left_ankle = 27, right_ankle = 28, left_heel = 29, right_heel = 30,
                     left_foot_index = 31, right_foot_index = 32;
// The alignment points that place the next frame's region: the hips' midpoint and a point
// above it along the body whose distance sets the region's size.
inline constexpr int align_centre = 33, align_scale = 34;
}  // namespace landmark
inline constexpr int kLandmarks = 33;
inline constexpr int kLandmarksWithAlignment = 35;

struct Landmark {
  Eigen::Vector2f image{0, 0};  // px
  // Depth relative to the hips' midpoint, in the same px as `image`; smaller is nearer the camera.
  // From the network's 3D (world) points when LandmarkerOptions::world_depth, else its 2D head's.
  float z = 0;
  float visibility = 0;  // in [0, 1]: seen, not hidden
  float presence = 0;    // in [0, 1]: inside the frame
};

struct PoseLandmarks {
  std::array<Landmark, kLandmarksWithAlignment> points{};
  float presence = 0;  // in [0, 1]: a person is in the region
  Region region;       // the region they were found in
  // The region for the next frame, from the alignment points (BlazePose's margin, 1.25).
  Region next_region() const;
};

struct LandmarkerOptions {
  int threads = 1;
  // Refine each point with the network's heatmap head (BlazePose's 7 x 7 window): costs that
  // head's computation.
  bool heatmap_refinement = false;
  // Depths from the network's world points (metres, scaled to image px by how the points' x and
  // y compare with their image positions) instead of its 2D points' own depth.
  bool world_depth = false;
};

class PoseLandmarker {
 public:
  // Errors: the graph is not a BlazePose landmark network (input 256 x 256 x 3; outputs [1, 195]
  // and [1, 1], [1, 64, 64, 39] for the refinement, [1, 117] for world depths), or the engine
  // refuses it.
  static Result<std::unique_ptr<PoseLandmarker>> create(Graph graph,
                                                        const LandmarkerOptions& options);

  Status run(const tracking::ImageView& image, const Region& region, PoseLandmarks& out);
  const Network& network() const { return *network_; }

 private:
  PoseLandmarker(std::unique_ptr<Network> network, const LandmarkerOptions& options);
  void refine(std::array<Eigen::Vector2f, kLandmarksWithAlignment>& tensor_points) const;
  void world_depths(PoseLandmarks& out) const;

  std::unique_ptr<Network> network_;
  LandmarkerOptions options_;
  int heatmap_output_ = -1, world_output_ = -1;  // their Network outputs, -1 if not computed
};

}  // namespace mocap::keypoints
