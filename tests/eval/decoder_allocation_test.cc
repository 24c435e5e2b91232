// The frame loop allocates nothing after start-up: counted with a replaced operator new.
#include <gtest/gtest.h>

#include "mocap/core/flip_decoder.h"
#include "mocap/eval/alloc_counter.h"
#include "synthetic_motion.h"

namespace mocap {
namespace {

TEST(DecoderAllocation, PushAndFlushAllocateNothingAfterConstruction) {
  const auto truth = test::forearm_swing(60, 20, 3);
  for (BodyKind body : {BodyKind::upper, BodyKind::full}) {
    for (CostKind cost :
         {CostKind::depth_change, CostKind::velocity, CostKind::angular, CostKind::hmm}) {
      DecoderConfig config;
      config.body = body;
      config.cost = cost;
      config.lag = 10;
      FlipDecoder decoder(config);
      PoseEstimate e;
      const std::int64_t before = eval::allocation_count();
      int finalized = 0;
      for (const Joints3& pose : truth) finalized += decoder.push(test::project(pose), e);
      while (decoder.flush(e)) ++finalized;
      EXPECT_EQ(eval::allocation_count() - before, 0) << body_name(body) << " " << cost_name(cost);
      EXPECT_EQ(finalized, 60);
    }
  }
}

// Occlusion and scale cues.
TEST(DecoderAllocation, EvidenceAndContinuousDepthAllocateNothing) {
  const auto truth = test::forearm_swing(60, 20, 3);
  ImageEvidence cues;
  cues.add({static_cast<std::int8_t>(link::torso), static_cast<std::int8_t>(link::left_forearm),
            Eigen::Vector2f(385, 270), 0.9f});
  cues.add({static_cast<std::int8_t>(link::left_forearm), static_cast<std::int8_t>(link::head),
            Eigen::Vector2f(330, 80), 0.7f});
  cues.add(ScaleCue{static_cast<std::int8_t>(index(Joint::left_wrist)),
                    static_cast<std::int8_t>(index(Joint::waist)), 30.0f, 20.0f});
  cues.add(ScaleCue{static_cast<std::int8_t>(index(Joint::left_ankle)),
                    static_cast<std::int8_t>(index(Joint::waist)), 0.0f, 20.0f});
  for (BodyKind body : {BodyKind::upper, BodyKind::full}) {
    for (bool batch_window : {false, true}) {
      DecoderConfig config;
      config.body = body;
      config.lag = batch_window ? 40 : 10;
      ASSERT_TRUE(config.continuous_depth);
      FlipDecoder decoder(config);
      PoseEstimate e;
      const std::int64_t before = eval::allocation_count();
      int finalized = 0;
      for (const Joints3& pose : truth) finalized += decoder.push(test::project(pose), &cues, e);
      while (decoder.flush(e)) ++finalized;
      EXPECT_EQ(eval::allocation_count() - before, 0) << body_name(body);
      EXPECT_EQ(finalized, 60);
    }
  }
}

TEST(DecoderAllocation, SmallLayersStayWithinTheirCapacity) {
  // Layers too small for the candidates: the decoder caps, it does not grow.
  const auto truth = test::forearm_swing(40, 20, 3);
  DecoderConfig config;
  config.body = BodyKind::full;
  config.max_layer_nodes = 16;
  FlipDecoder decoder(config);
  PoseEstimate e;
  const std::int64_t before = eval::allocation_count();
  for (const Joints3& pose : truth) decoder.push(test::project(pose), e);
  while (decoder.flush(e)) {
  }
  EXPECT_EQ(eval::allocation_count() - before, 0);
}

TEST(DecoderAllocation, CounterSeesAnAllocation) {
  const std::int64_t before = eval::allocation_count();
  int* volatile p = new int(3);  // volatile: the new cannot be elided
  EXPECT_GT(eval::allocation_count(), before);
  delete p;
}

}  // namespace
}  // namespace mocap
