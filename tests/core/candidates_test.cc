// Candidate generation: pruning never expands infeasible sub-trees and loses no feasible pose.
#include "mocap/core/candidates.h"

#include <algorithm>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "mocap/core/link_lengths.h"
#include "synthetic_motion.h"

namespace mocap {
namespace {

FrameGeometry geometry(const Joints3& pose, BodyKind body) {
  GeometryOptions o;
  o.body = body;
  o.noise_px = 0;
  o.plane_fraction = 0.05f;
  return make_geometry(test::project(pose), lengths_of(pose, BodyKind::full), o);
}

// A pose with many links well out of the plane, so that constraints have work to do: both arms
// reach forward and down with the forearms bent up toward the camera, so that flipping a forearm
// folds it back beyond the elbow's limit.
Joints3 deep_pose() {
  Joints3 p = test::standing_pose();
  for (auto [shoulder, elbow, wrist, side] :
       {std::tuple{Joint::left_shoulder, Joint::left_elbow, Joint::left_wrist, 1.0f},
        std::tuple{Joint::right_shoulder, Joint::right_elbow, Joint::right_wrist, -1.0f}}) {
    p[index(elbow)] = p[index(shoulder)] + Eigen::Vector3f(side * 8, -50, 50);
    p[index(wrist)] = p[index(elbow)] + Eigen::Vector3f(side * 4, 30, 45);
  }
  p[index(Joint::left_ankle)] = p[index(Joint::left_knee)] + Eigen::Vector3f(0, -60, -75);
  p[index(Joint::right_ankle)] = p[index(Joint::right_knee)] + Eigen::Vector3f(0, -60, -75);
  return p;
}

TEST(CandidateGenerator, EqualsFilteringEveryMaskButVisitsFewerNodes) {
  for (BodyKind body : {BodyKind::upper, BodyKind::full}) {
    const FrameGeometry g = geometry(deep_pose(), body);
    CandidateGenerator gen(CandidateOptions{body, true, true});
    std::vector<FlipMask> out(1 << kMaxLinks);
    bool truncated = false, relaxed = false;
    const float height = 400;
    const int n = gen.generate(g, height, out, truncated, relaxed);
    out.resize(static_cast<std::size_t>(n));
    std::sort(out.begin(), out.end());  // depth-first order; the reference is in mask order
    EXPECT_FALSE(truncated);
    EXPECT_FALSE(relaxed);
    // Reference: every mask over the two-state links, filtered by feasible().
    std::vector<FlipMask> expected;
    for (int m = 0; m < (1 << link_count(body)); ++m)
      if ((m & ~g.two_state_mask) == 0 && gen.feasible(g, height, static_cast<FlipMask>(m)))
        expected.push_back(static_cast<FlipMask>(m));
    EXPECT_EQ(out, expected) << body_name(body);
    const int all = 1 << std::popcount(g.two_state_mask);
    EXPECT_LT(n, all) << "the constraints should reject some of these poses";
    // A tree over k two-state links has 2^(k+1) - 2 nodes; pruning must cut some of them off.
    EXPECT_LT(gen.visited(), 2 * all - 2) << body_name(body);
  }
}

TEST(CandidateGenerator, KeepsTheTruePoseOfAFeasibleFigure) {
  const Joints3 pose = deep_pose();
  for (BodyKind body : {BodyKind::upper, BodyKind::full}) {
    const FrameGeometry g = geometry(pose, body);
    CandidateGenerator gen(CandidateOptions{body, true, true});
    const FlipMask truth = static_cast<FlipMask>(mask_from_pose(pose, body) & g.two_state_mask);
    EXPECT_TRUE(gen.feasible(g, 400, truth));
  }
}

TEST(CandidateGenerator, RejectsAForearmThroughTheTorso) {
  // Left wrist across the chest at the torso's depth, reached from in front or from behind:
  // the pose with the forearm inside the body must be gone.
  Joints3 p = test::standing_pose();
  p[index(Joint::left_elbow)] = p[index(Joint::left_shoulder)] + Eigen::Vector3f(5, -60, 40);
  p[index(Joint::left_wrist)] = Eigen::Vector3f(320, -200, -8);  // inside the torso capsule
  const FrameGeometry g = geometry(p, BodyKind::upper);
  CandidateGenerator gen(CandidateOptions{BodyKind::upper, true, true});
  EXPECT_FALSE(gen.feasible(
      g, 400, static_cast<FlipMask>(mask_from_pose(p, BodyKind::upper) & g.two_state_mask)));
}

TEST(CandidateGenerator, WithoutConstraintsEveryMaskIsACandidate) {
  const FrameGeometry g = geometry(deep_pose(), BodyKind::full);
  CandidateGenerator gen(CandidateOptions{BodyKind::full, false, false});
  std::vector<FlipMask> out(1 << kMaxLinks);
  bool truncated = false, relaxed = false;
  EXPECT_EQ(gen.generate(g, 400, out, truncated, relaxed), 1 << std::popcount(g.two_state_mask));
}

TEST(CandidateGenerator, ReportsTruncationWhenTheOutputIsFull) {
  const FrameGeometry g = geometry(deep_pose(), BodyKind::full);
  CandidateGenerator gen(CandidateOptions{BodyKind::full, false, false});
  std::vector<FlipMask> out(3);
  bool truncated = false, relaxed = false;
  EXPECT_EQ(gen.generate(g, 400, out, truncated, relaxed), 3);
  EXPECT_TRUE(truncated);
}

}  // namespace
}  // namespace mocap
