// The learned pose prior: its geometry, what the shipped prior allows and forbids, training, and
// its file format's errors.
#include "mocap/core/pose_prior.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mocap/core/bvh.h"
#include "mocap/core/scene.h"
#include "mocap/core/skeleton_map.h"
#include "standing_pose.h"

namespace mocap {
namespace {

using Eigen::AngleAxisf;
using Eigen::Vector3f;

std::vector<std::uint8_t> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

const std::string kShipped = MOCAP_FIXTURES_DIR "/../../data/prior/cmu_pose_prior.bin";

// The prior shipped in the repository (always present, unlike ../shared).
const PosePrior& shipped() {
  static const PosePrior prior = [] {
    auto p = PosePrior::parse(read_bytes(kShipped));
    if (!p) ADD_FAILURE() << p.error();
    return p ? *p : PosePrior{};
  }();
  return prior;
}

// A prior trained on a CMU fixture clip, the way `mocap prior-train` does it.
void add_clip(PosePriorTrainer& trainer, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  auto clip = parse_bvh(text.str());
  ASSERT_TRUE(clip) << clip.error();
  auto map = map_skeleton(*clip, BodyKind::full);
  ASSERT_TRUE(map) << map.error();
  std::vector<Joints3> joints = model_positions(*clip, *map);
  joints.erase(joints.begin());  // the added T-pose
  SceneOptions so;
  so.body = BodyKind::full;
  so.noise_px = 0;
  auto scene = make_scene(joints, clip->frame_time, so);
  ASSERT_TRUE(scene) << scene.error();
  for (const Joints3& pose : scene->truth) trainer.add(pose);
}

float cost(const Joints3& pose, BodyKind body = BodyKind::full) {
  return shipped().cost(pose, body);
}

TEST(CubeMap, EveryBinCentreFallsInItsBinAtAnyScale) {
  for (int n : {1, 5, 12}) {
    const CubeMap cube{n};
    for (int b = 0; b < cube.bins(); ++b) {
      EXPECT_EQ(cube.bin(cube.centre(b)), b) << n;
      EXPECT_EQ(cube.bin(37.0f * cube.centre(b)), b) << n;
      EXPECT_NEAR(cube.centre(b).norm(), 1.0f, 1e-6f);
    }
  }
}

TEST(CubeMap, ZeroAndNaNDirectionsDoNotReadOutOfBounds) {
  const CubeMap cube{12};
  EXPECT_EQ(cube.bin(Vector3f::Zero()), 0);
  EXPECT_EQ(cube.bin(Vector3f(std::nanf(""), 0, 0)), 0);
}

TEST(PriorDirections, StandingPoseReadsInItsFrames) {
  const PriorDirections d = prior_directions(test::standing_person(), BodyKind::full);
  EXPECT_EQ(d.valid, (1U << kPriorTerms) - 1);
  // The trunk is upright: world up is the frame's up axis.
  EXPECT_NEAR(d.dir[kLeanTerm].y(), 1.0f, 1e-5f);
  // A hanging upper arm points down; its forearm, carried along, points down and a little forward.
  EXPECT_LT(d.dir[link::left_upper_arm].y(), -0.99f * d.dir[link::left_upper_arm].norm());
  EXPECT_GT(d.dir[link::left_forearm].z(), 0.0f);
  EXPECT_LT(d.dir[link::left_forearm].y(), 0.0f);
  // The left clavicle points to the person's left (+lateral), the right one to the right.
  EXPECT_GT(d.dir[link::left_clavicle].x(), 0.0f);
  EXPECT_LT(d.dir[link::right_clavicle].x(), 0.0f);
}

TEST(PriorDirections, TermsReadOnlyTheLinksTheyDeclare) {
  // Changing the depth of a link outside a term's declared links leaves its direction unchanged.
  const Joints3 base = test::standing_person();
  const PriorDirections d0 = prior_directions(base, BodyKind::full);
  for (int l = 0; l < kMaxLinks; ++l) {
    Joints3 moved = base;
    // Push link l's child (and its whole subtree, as a depth sign does) toward the camera.
    for (int k = l; k < kMaxLinks; ++k) {
      bool below = false;
      for (int a = k; a >= 0; a = link_to(kLinks[a].parent)) below |= a == l;
      if (below) moved[index(kLinks[k].child)].z() += 20.0f;
    }
    const PriorDirections d1 = prior_directions(moved, BodyKind::full);
    for (int t = 0; t < kPriorTerms; ++t) {
      if (prior_term_links(t) >> l & 1U) continue;
      EXPECT_TRUE((d1.dir[t] - d0.dir[t]).norm() < 1e-4f) << "term " << t << " link " << l;
    }
  }
}

TEST(ShippedPrior, AllowsStandingAndTheTPose) {
  // Every term of the standing pose and the T-pose is more likely than a uniform guess.
  for (const Joints3& pose : {test::standing_person(), test::t_pose()}) {
    const auto terms = shipped().term_costs(pose, BodyKind::full);
    for (int t = 0; t < kPriorTerms; ++t)
      EXPECT_LT(terms[t], PosePrior::kUnknownCost) << (t == kLeanTerm ? "lean" : link_name(t));
  }
}

TEST(ShippedPrior, ForbidsAnElbowBentBackward) {
  const Joints3 base = test::standing_person();
  const Joints3 forward = test::with(base, Joint::left_wrist, Joint::left_elbow, {0, 0, 58});
  const Joints3 backward = test::with(base, Joint::left_wrist, Joint::left_elbow, {0, 0, -58});
  EXPECT_GT(cost(backward) - cost(forward), 2.0f);
}

TEST(ShippedPrior, ForbidsAKneeBentForward) {
  const Joints3 base = test::standing_person();
  const Joints3 back = test::with(base, Joint::left_ankle, Joint::left_knee, {0, 0, -98});
  const Joints3 front = test::with(base, Joint::left_ankle, Joint::left_knee, {0, 0, 98});
  EXPECT_GT(cost(front) - cost(back), 3.0f);
  EXPECT_GT(cost(front) - cost(base), 5.0f);
}

TEST(ShippedPrior, ForbidsTheHeadBehindTheBack) {
  const Joints3 base = test::standing_person();
  const Joints3 behind = test::with(base, Joint::head, Joint::neck, {0, -25, -68});
  EXPECT_GT(cost(behind) - cost(base), 5.0f);
}

TEST(ShippedPrior, PrefersTheTrunkUprightToLeaningFarBack) {
  const Joints3 base = test::standing_person();
  // Rotating about +x by -60 deg tips the head toward -z: away from the camera the person faces.
  const Joints3 back =
      test::rotated(base, AngleAxisf(-60 * std::numbers::pi_v<float> / 180, Vector3f::UnitX()));
  EXPECT_GT(cost(back, BodyKind::upper) - cost(base, BodyKind::upper), 3.0f);
}

TEST(ShippedPrior, UpperBodyReadsOnlyUpperTerms) {
  const auto terms = shipped().term_costs(test::standing_person(), BodyKind::upper);
  for (int t = link_count(BodyKind::upper); t < kPriorTerms; ++t) EXPECT_EQ(terms[t], 0.0f);
}

TEST(ShippedPrior, LeftAndRightAreMirrorImages) {
  // Trained with left and right pooled, so a pose and its mirror image cost the same, up to
  // training samples exactly on a bin boundary of the lateral axis (0 and -0 share a bin, so
  // they are not mirrored there): a few hundredths of a nat in the shanks' tables.
  Joints3 pose =
      test::with(test::standing_person(), Joint::left_wrist, Joint::left_elbow, {-20, 30, 45});
  pose = test::with(pose, Joint::right_ankle, Joint::right_knee, {5, -80, -55});
  Joints3 mirror = pose;
  for (auto [l, r] : {std::pair{Joint::left_shoulder, Joint::right_shoulder},
                      std::pair{Joint::left_elbow, Joint::right_elbow},
                      std::pair{Joint::left_wrist, Joint::right_wrist},
                      std::pair{Joint::left_hip, Joint::right_hip},
                      std::pair{Joint::left_knee, Joint::right_knee},
                      std::pair{Joint::left_ankle, Joint::right_ankle}})
    std::swap(mirror[index(l)], mirror[index(r)]);
  for (Vector3f& v : mirror) v.x() = -v.x();
  EXPECT_NEAR(cost(mirror), cost(pose), 0.1f);
  EXPECT_GT(std::abs(cost(pose) - cost(test::standing_person())), 0.5f);  // the pose matters
}

TEST(PosePriorCost, FactoredTablesGiveExactlyTheDirectCost) {
  // Every mask of a frame, twice over (tables built on the first), then a pose of another frame
  // and a pose that is no frame's: all equal PosePrior::cost bit for bit.
  for (BodyKind body : {BodyKind::upper, BodyKind::full}) {
    FrameGeometry g;
    g.neck_px = {320, 140};
    g.height_px = 400;
    const Joints3 base =
        test::with(test::standing_person(), Joint::left_wrist, Joint::left_elbow, {20, 30, 45});
    for (int l = 0; l < link_count(body); ++l) {
      const Vector3f d = base[index(kLinks[l].child)] - base[index(kLinks[l].parent)];
      g.d2[l] = d.head<2>();
      g.dz[l] = g.dz_seen[l] =
          l == link::right_forearm ? 0.0f : 5.0f + std::abs(d.z()) + static_cast<float>(l);
    }
    const PosePriorCost factored(shipped(), body, 2.0f);
    for (int pass = 0; pass < 2; ++pass)
      for (unsigned m = 0; m < 1U << link_count(body); m += body == BodyKind::full ? 37 : 1) {
        const Joints3 pose = pose_from_mask(g, static_cast<FlipMask>(m), body);
        ASSERT_EQ(factored.cost(pose, g), 2.0f * shipped().cost(pose, body)) << m;
      }
    FrameGeometry other = g;
    other.dz[link::left_upper_arm] += 3.0f;
    const Joints3 moved = pose_from_mask(other, 0x5, body);
    EXPECT_EQ(factored.cost(moved, other), 2.0f * shipped().cost(moved, body));
    Joints3 odd = pose_from_mask(g, 0x3, body);
    odd[index(Joint::head)].z() += 1.0f;
    EXPECT_EQ(factored.cost(odd, g), 2.0f * shipped().cost(odd, body));
    EXPECT_EQ(factored.cost(pose_from_mask(g, 0x3, body), g),
              2.0f * shipped().cost(pose_from_mask(g, 0x3, body), body));
    // By mask, as the decoder scores candidates (after another frame was held): the same.
    ASSERT_TRUE(factored.by_mask());
    factored.prepare(other);
    factored.prepare(g);
    for (unsigned m = 0; m < 1U << link_count(body); m += body == BodyKind::full ? 37 : 1)
      ASSERT_EQ(factored.mask_cost(static_cast<FlipMask>(m)),
                2.0f * shipped().cost(pose_from_mask(g, static_cast<FlipMask>(m), body), body))
          << m;
  }
}

// A dancer whose shoulders sit behind the neck (as on several clips), or that pose with both
// clavicles' depth signs flipped: the shoulders as far in front.
Joints3 shoulders_behind(float z) {
  Joints3 p = test::with(test::standing_person(), Joint::left_shoulder, Joint::neck, {50, -4, -z});
  return test::with(p, Joint::right_shoulder, Joint::neck, {-50, -4, -z});
}

TEST(AdaptedPrior, PrefersTheFirstPosesShouldersToTheirMirrorImage) {
  const Joints3 first = shoulders_behind(15), mirror = shoulders_behind(-15);
  auto adapted = adapt_prior_to_pose(shipped(), first, BodyKind::full);
  ASSERT_TRUE(adapted) << adapted.error();
  const auto own = adapted->term_costs(first, BodyKind::full);
  const auto flipped = adapted->term_costs(mirror, BodyKind::full);
  const auto trained = shipped().term_costs(first, BodyKind::full);
  const auto trained_flipped = shipped().term_costs(mirror, BodyKind::full);
  for (int t : {link::left_clavicle, link::right_clavicle}) {
    EXPECT_LT(std::abs(trained_flipped[t] - trained[t]), 0.5f) << link_name(t);  // blind
    EXPECT_GT(flipped[t] - own[t], 2.0f) << link_name(t);
    EXPECT_LT(own[t], trained[t]) << link_name(t);  // the first pose's own direction gains
  }
}

TEST(AdaptedPrior, AllowsWhatThePopulationAllowsAndLeavesTheOtherTermsAlone) {
  // Every density is at least (1 - share) of the trained one, so no direction costs more than
  // -log(1 - share) nats extra; the terms not chosen are the trained ones bit for bit.
  PriorAdaptOptions options;
  options.share = 0.6f;
  auto adapted = adapt_prior_to_pose(shipped(), shoulders_behind(15), BodyKind::full, options);
  ASSERT_TRUE(adapted) << adapted.error();
  const int bins = shipped().cube().bins();
  const float most = -std::log(1.0f - options.share) + 1e-4f;
  for (int t = 0; t < kPriorTerms; ++t)
    for (int b = 0; b < bins; ++b) {
      const std::size_t i = static_cast<std::size_t>(t * bins + b);
      const float before = shipped().table()[i], after = adapted->table()[i];
      if (options.terms >> t & 1U)
        ASSERT_LE(after, before + most) << link_name(t) << " bin " << b;
      else
        ASSERT_EQ(after, before) << link_name(t) << " bin " << b;
    }
  // Still a prior the file format takes.
  EXPECT_TRUE(PosePrior::parse(adapted->serialize()));
}

TEST(AdaptedPrior, UpperBodyAdaptsOnlyItsOwnTerms) {
  auto adapted = adapt_prior_to_pose(shipped(), shoulders_behind(15), BodyKind::upper);
  ASSERT_TRUE(adapted) << adapted.error();
  const int bins = shipped().cube().bins();
  for (int t : {link::left_pelvis, link::right_pelvis})
    for (int b = 0; b < bins; ++b)
      ASSERT_EQ(adapted->table()[static_cast<std::size_t>(t * bins + b)],
                shipped().table()[static_cast<std::size_t>(t * bins + b)]);
}

TEST(AdaptedPrior, BadOptionsAndAnEmptyPriorAreErrors) {
  PriorAdaptOptions flat;
  flat.kappa = 0;
  auto r = adapt_prior_to_pose(shipped(), test::standing_person(), BodyKind::full, flat);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("kappa"), std::string::npos) << r.error();
  PriorAdaptOptions over;
  over.share = 1.5f;
  EXPECT_FALSE(adapt_prior_to_pose(shipped(), test::standing_person(), BodyKind::full, over));
  r = adapt_prior_to_pose(PosePrior{}, test::standing_person(), BodyKind::full);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("empty"), std::string::npos) << r.error();
}

TEST(ShippedPrior, SerializesToTheSameBytes) {
  EXPECT_EQ(shipped().serialize(), read_bytes(kShipped));
}

TEST(PosePriorTrainer, LearnsFromAFixtureClip) {
  PosePriorTrainer trainer;
  add_clip(trainer, MOCAP_FIXTURES_DIR "/cmu_05_02_excerpt.bvh");
  EXPECT_GT(trainer.samples(link::left_forearm), 100);
  auto prior = trainer.build();
  ASSERT_TRUE(prior) << prior.error();
  EXPECT_EQ(static_cast<int>(prior->table().size()), kPriorTerms * prior->cube().bins());
  // A density: the integral of exp(-cost) over the sphere is 1 (bins ~ equal cells; a coarse sum).
  const CubeMap& cube = prior->cube();
  for (int t = 0; t < kPriorTerms; ++t) {
    double integral = 0;
    for (int b = 0; b < cube.bins(); ++b) {
      // Solid angle of bin b: its face cell seen from the cube's centre, by the midpoint rule.
      const Vector3f c = cube.centre(b);
      const float m = c.cwiseAbs().maxCoeff();
      const float cell = 4.0f / static_cast<float>(cube.n * cube.n);
      integral += std::exp(-prior->table()[static_cast<std::size_t>(t * cube.bins() + b)]) * cell *
                  std::pow(m, 3.0f);
    }
    EXPECT_NEAR(integral, 1.0, 0.05) << t;
  }
}

TEST(PosePriorTrainer, RefusesToBuildWithoutSamples) {
  PosePriorTrainer trainer;
  auto prior = trainer.build();
  ASSERT_FALSE(prior);
  EXPECT_NE(prior.error().find("no samples"), std::string::npos) << prior.error();
}

TEST(PosePriorTrainer, ShippedFileIsWhatTheCmuClipsGive) {
  // The held-out discipline made checkable: the shipped file is the training on cmu_more
  // (scripts/train-prior's defaults), nothing else.
  namespace fs = std::filesystem;
  const fs::path dir = MOCAP_SHARED_DATA_DIR "/mocap/cmu_more";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) GTEST_SKIP() << "no shared data at " << dir;
  std::vector<std::string> clips;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".bvh") clips.push_back(e.path().string());
  std::sort(clips.begin(), clips.end());
  PosePriorTrainer trainer;
  for (const std::string& c : clips) add_clip(trainer, c);
  auto prior = trainer.build();
  ASSERT_TRUE(prior) << prior.error();
  // Bit-identical on x86-64, where the file was made. Elsewhere floating point rounds differently
  // (aarch64's gcc fuses multiply-adds, for one), a few directions fall into a neighbouring bin,
  // and the costs move by up to 0.009 nats (measured under qemu-aarch64); leaving out one of the 55
  // clips moves them by up to 0.42. So agreement within 0.05 nats still says "these clips, nothing
  // else".
  EXPECT_EQ(prior->cube().n, shipped().cube().n);
  const std::vector<float>& made = prior->table();
  const std::vector<float>& ship = shipped().table();
  ASSERT_EQ(made.size(), ship.size());
  float worst = 0;
  for (std::size_t i = 0; i < made.size(); ++i)
    worst = std::max(worst, std::abs(made[i] - ship[i]));
  EXPECT_LT(worst, 0.05f) << "the shipped prior is not what scripts/train-prior gives";
}

// --- File errors -------------------------------------------------------------------------------

std::vector<std::uint8_t> small_file() {
  PosePriorTrainer trainer(PriorTrainOptions{2, 10.0f, 0.1f, true});
  trainer.add(test::standing_person());
  auto prior = trainer.build();
  EXPECT_TRUE(prior);
  return prior->serialize();
}

std::string parse_error(const std::vector<std::uint8_t>& bytes) {
  auto p = PosePrior::parse(bytes);
  return p ? std::string("(parsed)") : p.error();
}

TEST(PosePriorFile, RoundTrips) {
  const std::vector<std::uint8_t> bytes = small_file();
  auto p = PosePrior::parse(bytes);
  ASSERT_TRUE(p) << p.error();
  EXPECT_EQ(p->serialize(), bytes);
  EXPECT_EQ(p->cube().n, 2);
}

TEST(PosePriorFile, TruncatedIsAnError) {
  std::vector<std::uint8_t> bytes = small_file();
  bytes.resize(bytes.size() - 9);
  EXPECT_NE(parse_error(bytes).find("truncated"), std::string::npos) << parse_error(bytes);
  bytes.resize(10);
  EXPECT_NE(parse_error(bytes).find("truncated"), std::string::npos) << parse_error(bytes);
  EXPECT_NE(parse_error({}).find("truncated"), std::string::npos);
}

TEST(PosePriorFile, CorruptIsAnError) {
  std::vector<std::uint8_t> bytes = small_file();
  bytes[40] ^= 0x10;  // inside the table
  EXPECT_NE(parse_error(bytes).find("checksum"), std::string::npos) << parse_error(bytes);
  bytes = small_file();
  bytes[0] = 'X';
  EXPECT_NE(parse_error(bytes).find("magic"), std::string::npos) << parse_error(bytes);
  bytes = small_file();
  bytes.push_back(0);
  EXPECT_NE(parse_error(bytes).find("unexpected bytes"), std::string::npos) << parse_error(bytes);
}

TEST(PosePriorFile, WrongVersionIsAnError) {
  std::vector<std::uint8_t> bytes = small_file();
  const std::uint32_t v = PosePrior::kFormatVersion + 1;
  std::memcpy(bytes.data() + 8, &v, 4);
  EXPECT_NE(parse_error(bytes).find("version 2"), std::string::npos) << parse_error(bytes);
}

TEST(PosePriorFile, WrongShapeIsAnError) {
  std::vector<std::uint8_t> bytes = small_file();
  const std::uint32_t terms = kPriorTerms - 1;
  std::memcpy(bytes.data() + 16, &terms, 4);
  EXPECT_NE(parse_error(bytes).find("wrong shape"), std::string::npos) << parse_error(bytes);
  bytes = small_file();
  const std::uint32_t bins = 0;
  std::memcpy(bytes.data() + 12, &bins, 4);
  EXPECT_NE(parse_error(bytes).find("wrong shape"), std::string::npos) << parse_error(bytes);
}

}  // namespace
}  // namespace mocap
