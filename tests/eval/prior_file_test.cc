// The prior file on disk (missing, unreadable, round trip), and the decoder with the priors on
// allocating nothing per frame.
#include "mocap/eval/prior_file.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "mocap/core/anatomical_prior.h"
#include "mocap/eval/alloc_counter.h"
#include "synthetic_motion.h"

namespace mocap {
namespace {

const std::string kShipped = MOCAP_FIXTURES_DIR "/../../data/prior/cmu_pose_prior.bin";

TEST(PriorFile, MissingFileIsAnErrorNamingIt) {
  const std::string path = testing::TempDir() + "/no-such-prior.bin";
  auto p = eval::load_pose_prior(path);
  ASSERT_FALSE(p);
  EXPECT_NE(p.error().find(path), std::string::npos) << p.error();
  EXPECT_NE(p.error().find("cannot open"), std::string::npos) << p.error();
}

TEST(PriorFile, BadContentsNameTheFileAndTheProblem) {
  const std::string path = testing::TempDir() + "/bad-prior.bin";
  {
    std::ofstream out(path, std::ios::binary);
    out << "MOCPRIOR";
  }
  auto p = eval::load_pose_prior(path);
  ASSERT_FALSE(p);
  EXPECT_NE(p.error().find(path), std::string::npos) << p.error();
  EXPECT_NE(p.error().find("truncated"), std::string::npos) << p.error();
}

TEST(PriorFile, SaveThenLoadRoundTrips) {
  auto shipped = eval::load_pose_prior(kShipped);
  ASSERT_TRUE(shipped) << shipped.error();
  const std::string path = testing::TempDir() + "/prior-copy.bin";
  ASSERT_TRUE(eval::save_pose_prior(*shipped, path));
  auto copy = eval::load_pose_prior(path);
  ASSERT_TRUE(copy) << copy.error();
  EXPECT_EQ(copy->table(), shipped->table());
}

TEST(PriorFile, DecoderWithThePriorsAllocatesNothingPerFrame) {
  auto prior = eval::load_pose_prior(kShipped);
  ASSERT_TRUE(prior) << prior.error();
  const auto truth = test::forearm_swing(60, 20, 3);
  for (BodyKind body : {BodyKind::upper, BodyKind::full}) {
    DecoderConfig config;
    config.body = body;
    FlipDecoder decoder(config);
    const PosePriorCost learned(*prior, body);
    AnatomyOptions options;
    options.body = body;
    const AnatomicalPrior anatomy(options);
    decoder.add_unary_cost(&learned);
    decoder.add_unary_cost(&anatomy);
    PoseEstimate e;
    const std::int64_t before = eval::allocation_count();
    for (const Joints3& pose : truth) decoder.push(test::project(pose), e);
    while (decoder.flush(e)) {
    }
    EXPECT_EQ(eval::allocation_count() - before, 0) << body_name(body);
  }
}

}  // namespace
}  // namespace mocap
