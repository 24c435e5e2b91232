// BlazePose's person detector: the whole frame letterboxed into 224 x 224, the network's 2254
// anchors decoded (box and four alignment points each), then weighted non-maximum suppression.
// The detector's three heads are concatenated by Network (network.h). Fixed memory: detect()
// allocates nothing.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "mocap/core/keypoints/network.h"
#include "mocap/core/keypoints/region.h"
#include "mocap/core/keypoints/tflite_graph.h"
#include "mocap/core/result.h"
#include "mocap/core/tracking/image_view.h"

namespace mocap::keypoints {

struct PersonDetection {
  float score = 0;                // in [0, 1]
  Eigen::Vector2f box_min{0, 0};  // the face's box, image px
  Eigen::Vector2f box_max{0, 0};
  // The alignment points, image px: the hips' midpoint, a point that sets the full body's size
  // and rotation, the shoulders' midpoint, and the upper body's size point.
  std::array<Eigen::Vector2f, 4> points{};
  // The landmark network's region for this person (BlazePose's margin, 1.25).
  Region region() const;
};

inline constexpr int kMaxDetections = 8;
struct Detections {
  std::array<PersonDetection, kMaxDetections> items{};
  int count = 0;  // best first; people beyond kMaxDetections are dropped (counted in `dropped`)
  int dropped = 0;
};

struct DetectorOptions {
  int threads = 1;
  float min_score = 0.5f;  // a person at or above this score counts
  float overlap = 0.3f;    // boxes overlapping more (IoU) are the same person
};

class PoseDetector {
 public:
  // Errors: the graph is not the detector (its input is not 224 x 224 x 3 or its outputs not
  // 2254 boxes of 12 numbers and 2254 scores), or the engine refuses it.
  static Result<std::unique_ptr<PoseDetector>> create(Graph graph, const DetectorOptions& options);

  Status detect(const tracking::ImageView& image, Detections& out);
  const Network& network() const { return *network_; }

 private:
  struct Candidate {
    float score;
    int anchor;
  };
  PoseDetector(std::unique_ptr<Network> network, const DetectorOptions& options);
  PersonDetection decode(int anchor, float score, const Region& letterbox) const;

  std::unique_ptr<Network> network_;
  DetectorOptions options_;
  std::vector<Eigen::Vector2f> anchors_;  // centres, in the input's [0, 1] square
  std::vector<Candidate> candidates_;     // scratch, one per anchor
  std::vector<PersonDetection> decoded_;  // scratch, one per anchor
  std::vector<bool> taken_;
};

}  // namespace mocap::keypoints
