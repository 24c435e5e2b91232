// `mocap eval` and `mocap bench` end to end on the bundled CMU excerpt (and on the shared clips
// when they are beside the checkout).
#include "mocap/eval/eval_run.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "mocap/core/anatomical_prior.h"
#include "mocap/core/pose_prior.h"
#include "mocap/eval/bench_run.h"
#include "mocap/eval/prior_file.h"

namespace mocap::eval {
namespace {

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::string& excerpt() {
  static const std::string text = read(MOCAP_FIXTURES_DIR "/cmu_05_02_excerpt.bvh");
  return text;
}

TEST(EvalRun, ReportsEveryMetricAndBaseline) {
  EvalOptions o;
  o.init = InitMode::truth;
  o.scene.body = BodyKind::full;
  auto r = run_eval(excerpt(), o);
  ASSERT_TRUE(r.ok()) << r.error();
  const auto& j = *r;
  for (const char* key : {"frames", "flip_accuracy", "mpjpe_mm", "pa_mpjpe_mm", "mpjve_mm",
                          "decode_us_per_frame", "links", "truth_violations"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["frames"], 90);  // 360 frames at 120 fps resampled to 30 fps
  for (const char* b : {"batch", "per_frame", "toward_camera", "keep_first", "true_signs"})
    EXPECT_TRUE(j["baselines"].contains(b)) << b;
  EXPECT_EQ(j["links"].size(), 14u);
  const double flip = j["flip_accuracy"];
  EXPECT_GE(flip, 0.0);
  EXPECT_LE(flip, 1.0);
}

TEST(EvalRun, TrueSignsWithoutNoiseReproduceTheClip) {
  // Known lengths, no noise: the true signs give the true pose, except where the clip's own
  // links change length (the MotionBuilder neck-head and neck-waist links stretch by up to 16%
  // against the first frame's lengths).
  EvalOptions o;
  o.init = InitMode::truth;
  o.scene.noise_px = 0;
  o.decoder.noise_px = 0;
  auto r = run_eval(excerpt(), o);
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_LT((*r)["baselines"]["true_signs"]["mpjpe_mm"].get<double>(), 15.0);
  EXPECT_GT((*r)["baselines"]["true_signs"]["flip_accuracy"].get<double>(), 0.99);
}

TEST(EvalRun, KeepFirstNeedsAKnownFirstPose) {
  EvalOptions o;
  o.init = InitMode::none;
  auto r = run_eval(excerpt(), o);
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_FALSE((*r)["baselines"].contains("keep_first"));
}

TEST(EvalRun, SecondPassDecodesAgainWithTheFirstPassFinalLengths) {
  EvalOptions o;
  o.scene.body = BodyKind::full;
  o.baselines = false;
  auto plain = run_eval(excerpt(), o);
  ASSERT_TRUE(plain.ok()) << plain.error();
  o.second_pass = true;
  auto twice = run_eval(excerpt(), o);
  ASSERT_TRUE(twice.ok()) << twice.error();
  EXPECT_FALSE((*plain)["second_pass"].get<bool>());
  EXPECT_TRUE((*twice)["second_pass"].get<bool>());
  // The first pass is the plain run.
  EXPECT_DOUBLE_EQ((*twice)["first_pass"]["flip_accuracy"].get<double>(),
                   (*plain)["flip_accuracy"].get<double>());
  EXPECT_DOUBLE_EQ((*twice)["first_pass"]["mpjpe_mm"].get<double>(),
                   (*plain)["mpjpe_mm"].get<double>());
  // The second knows the first's final lengths from its first frame, and keeps them.
  for (const auto& link : (*plain)["link_lengths_px"].items())
    EXPECT_EQ((*twice)["link_lengths_px"][link.key()]["estimated"], link.value()["estimated"])
        << link.key();
  EXPECT_NE((*twice)["mpjpe_mm"].get<double>(), (*plain)["mpjpe_mm"].get<double>());  // not a no-op

  o.init = InitMode::truth;  // only a start with nothing known has a first pass
  auto truth = run_eval(excerpt(), o);
  ASSERT_TRUE(truth.ok()) << truth.error();
  EXPECT_FALSE((*truth)["second_pass"].get<bool>());
  EXPECT_FALSE(truth->contains("first_pass"));
}

TEST(EvalRun, LengthsInitGivesTheCalibrationsLengthsAndNoSign) {
  // The box's calibrated start: lengths as the calibration pose measures them (median of 30
  // noisy 2D lengths, left and right equal), no first signs, so no keep_first baseline.
  EvalOptions o;
  o.init = InitMode::lengths;
  o.scene.body = BodyKind::full;
  EXPECT_EQ(init_from_name("lengths"), InitMode::lengths);
  EXPECT_FALSE(init_from_name("calibrated").has_value());

  // Without noise the measurement is exact: the decoder keeps the true lengths, pairs averaged
  // (online lengths would differ).
  o.scene.noise_px = 0;
  o.decoder.noise_px = 0;
  auto exact = run_eval(excerpt(), o);
  ASSERT_TRUE(exact.ok()) << exact.error();
  const auto& e = (*exact)["link_lengths_px"];
  for (const int l : {link::head, link::torso})
    EXPECT_FLOAT_EQ(e.at(link_name(l))["estimated"].get<float>(),
                    e.at(link_name(l))["true"].get<float>())
        << link_name(l);
  const float left = e.at(link_name(link::left_forearm))["true"].get<float>();
  const float right = e.at(link_name(link::right_forearm))["true"].get<float>();
  EXPECT_FLOAT_EQ(e.at(link_name(link::left_forearm))["estimated"].get<float>(),
                  0.5f * (left + right));

  o.scene.noise_px = 1;
  o.decoder.noise_px = 1;
  auto r = run_eval(excerpt(), o);
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ((*r)["init"], "lengths");
  EXPECT_FALSE((*r)["baselines"].contains("keep_first"));
  const auto& lengths = (*r)["link_lengths_px"];
  for (const auto& link : lengths.items()) {
    const double estimated = link.value()["estimated"], truth = link.value()["true"];
    EXPECT_NEAR(estimated, truth, 0.03 * truth + 0.5) << link.key();  // 1 px noise, pairs' mean
  }
  EXPECT_EQ(lengths.at(link_name(link::left_forearm))["estimated"],
            lengths.at(link_name(link::right_forearm))["estimated"]);

  // --length-error moves them by about its share.
  o.length_error = 0.1;
  auto off = run_eval(excerpt(), o);
  ASSERT_TRUE(off.ok()) << off.error();
  double worst = 0;
  for (const auto& link : (*off)["link_lengths_px"].items()) {
    const double estimated = link.value()["estimated"], truth = link.value()["true"];
    worst = std::max(worst, std::abs(estimated / truth - 1));
  }
  EXPECT_GT(worst, 0.05);
}

TEST(EvalRun, AKnownFirstPoseAdaptsTheLearnedPrior) {
  auto prior = load_pose_prior(MOCAP_FIXTURES_DIR "/../../data/prior/cmu_pose_prior.bin");
  ASSERT_TRUE(prior.ok()) << prior.error();
  const PosePriorCost learned(*prior, BodyKind::full, 64.0f);
  EvalOptions o;
  o.scene.body = BodyKind::full;
  o.baselines = false;
  o.unary_costs = {&learned};
  o.learned_prior = &learned;
  o.init = InitMode::truth;
  auto r = run_eval(excerpt(), o);
  ASSERT_TRUE(r.ok()) << r.error();
  ASSERT_TRUE(r->contains("prior_adapted"));
  EXPECT_EQ((*r)["prior_adapted"]["terms"].size(), 5u);  // head, clavicles, pelvis links
  EXPECT_EQ((*r)["prior_adapted"]["kappa"], 120.0);
  const double adapted_mpjpe = (*r)["mpjpe_mm"];
  // Not asked, or no first pose known: the prior as trained.
  o.adapt_prior = false;
  r = run_eval(excerpt(), o);
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_FALSE(r->contains("prior_adapted"));
  EXPECT_NE((*r)["mpjpe_mm"].get<double>(), adapted_mpjpe);  // the decoder saw the adapted one
  o.adapt_prior = true;
  o.init = InitMode::lengths;
  r = run_eval(excerpt(), o);
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_FALSE(r->contains("prior_adapted"));
  o.init = InitMode::truth;
  o.prior_adapt.share = 2.0f;
  r = run_eval(excerpt(), o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("share"), std::string::npos) << r.error();
}

TEST(EvalRun, ExhaustiveDecoderFindsTheFastPath) {
  EvalOptions o;
  o.baselines = false;
  auto fast = run_eval(excerpt(), o);
  o.decoder.decoder = DecoderKind::exhaustive;
  auto exhaustive = run_eval(excerpt(), o);
  ASSERT_TRUE(fast.ok() && exhaustive.ok());
  EXPECT_EQ((*fast)["flip_accuracy"], (*exhaustive)["flip_accuracy"]);
  EXPECT_EQ((*fast)["mpjpe_mm"], (*exhaustive)["mpjpe_mm"]);
}

TEST(EvalRun, BadInputGivesAClearError) {
  EvalOptions o;
  auto r = run_eval("HIERARCHY\nROOT Hips\n{\n", o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("BVH"), std::string::npos) << r.error();
  o.map = {{"left_elbow", "NoSuchJoint"}};
  auto m = run_eval(excerpt(), o);
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.error().find("NoSuchJoint"), std::string::npos) << m.error();
}

TEST(EvalRun, ScaleEvidenceIsReportedAndReachesTheDecoder) {
  EvalOptions o;
  o.scene.body = BodyKind::full;
  o.baselines = false;
  auto plain = run_eval(excerpt(), o);
  o.scale_evidence = true;
  o.scale_sim.camera_distance_m = 2;
  auto scaled = run_eval(excerpt(), o);
  ASSERT_TRUE(plain.ok() && scaled.ok());
  EXPECT_FALSE(plain->contains("evidence"));
  const auto& e = (*scaled)["evidence"]["scale"];
  EXPECT_EQ(e["cues_per_frame"].get<double>(), 5.0);  // head, hands, feet
  EXPECT_EQ(e["camera_distance_m"].get<double>(), 2.0);
  EXPECT_EQ(e["weight"].get<double>(), DecoderConfig{}.scale_evidence_weight);
  EXPECT_NE((*plain)["mpjpe_mm"].get<double>(), (*scaled)["mpjpe_mm"].get<double>());
}

TEST(EvalRun, KnownScaleUndoesMostOfWhatAPinholeCameraCosts) {
  EvalOptions o;
  o.scene.body = BodyKind::full;
  o.init = InitMode::truth;
  o.baselines = false;
  auto ortho = run_eval(excerpt(), o);
  o.scene.perspective_distance_px = 2000 / kMmPerPx;  // 2 m
  auto pinhole = run_eval(excerpt(), o);
  o.body_scale.mode = BodyScaleMode::truth;
  auto known = run_eval(excerpt(), o);
  ASSERT_TRUE(ortho.ok() && pinhole.ok() && known.ok());
  EXPECT_FALSE(ortho->contains("camera_distance_m"));
  EXPECT_GT((*pinhole)["camera_distance_m"].get<double>(), 2.0);  // from the nearest approach
  EXPECT_EQ((*known)["body_scale"]["mode"], "truth");
  const double flip = (*ortho)["flip_accuracy"];
  EXPECT_LT(std::abs((*known)["flip_accuracy"].get<double>() - flip),
            0.5 * std::abs((*pinhole)["flip_accuracy"].get<double>() - flip));
  // Without a pinhole camera there is no scale to undo: a clear error, not a silent no-op.
  o.scene.perspective_distance_px = 0;
  auto nothing_to_undo = run_eval(excerpt(), o);
  ASSERT_FALSE(nothing_to_undo.ok());
  EXPECT_NE(nothing_to_undo.error().find("--perspective"), std::string::npos);
}

TEST(EvalRun, FloorScaleFollowsTheBodyFromItsFeet) {
  EvalOptions o;
  o.scene.body = BodyKind::full;
  o.init = InitMode::lengths;
  o.baselines = false;
  o.scene.perspective_distance_px = 2000 / kMmPerPx;  // 2 m
  auto pinhole = run_eval(excerpt(), o);
  o.body_scale.mode = BodyScaleMode::floor;
  auto floor = run_eval(excerpt(), o);
  ASSERT_TRUE(pinhole.ok() && floor.ok());
  const auto& report = (*floor)["body_scale"];
  EXPECT_EQ(report["mode"], "floor");
  EXPECT_EQ(report["half_window"].get<int>(), BodyScaleConfig{}.half_window);
  EXPECT_GT(report["reference_row_px"].get<double>(), kImageHeight / 2.0);
  EXPECT_LT(report["mean_error"].get<double>(), 0.05);
  EXPECT_LT((*floor)["mpjpe_mm"].get<double>(), (*pinhole)["mpjpe_mm"].get<double>());
  // The feet are needed, and a pinhole camera to undo.
  o.scene.body = BodyKind::upper;
  auto upper = run_eval(excerpt(), o);
  ASSERT_FALSE(upper.ok());
  EXPECT_NE(upper.error().find("full body"), std::string::npos);
  o.scene.body = BodyKind::full;
  o.scene.perspective_distance_px = 0;
  EXPECT_FALSE(run_eval(excerpt(), o).ok());
}

TEST(EvalRun, FaceScaleFollowsTheUpperBody) {
  // The whole CMU 05_02 (the excerpt's 2 s are too short for a 1 s window to show).
  static const std::string clip = read(MOCAP_FIXTURES_DIR "/cmu_05_02.bvh");
  EvalOptions o;
  o.scene.body = BodyKind::upper;
  o.init = InitMode::lengths;
  o.baselines = false;
  o.scene.perspective_distance_px = 2000 / kMmPerPx;  // 2 m
  auto pinhole = run_eval(clip, o);
  o.body_scale.mode = BodyScaleMode::face;
  auto face = run_eval(clip, o);
  ASSERT_TRUE(pinhole.ok() && face.ok());
  const auto& report = (*face)["body_scale"];
  EXPECT_EQ(report["mode"], "face");
  EXPECT_EQ(report["reference_size"].get<double>(), 1.0);  // the calibration's, at z = 0
  EXPECT_EQ(report["face_error"].get<double>(), 0.02);
  EXPECT_LT(report["mean_error"].get<double>(), 0.05);
  EXPECT_LT((*face)["mpjpe_mm"].get<double>(), (*pinhole)["mpjpe_mm"].get<double>());
}

TEST(BenchRun, ComparesDecodersOnTheSameFramesAndCountsAllocations) {
  BenchOptions o;
  o.repeats = 1;
  o.exhaustive_frames = 8;
  auto r = run_bench(excerpt(), o);
  ASSERT_TRUE(r.ok()) << r.error();
  const auto& j = *r;
  for (const char* key : {"decode_us_per_frame_upper", "decode_us_per_frame_full",
                          "exhaustive_us_per_frame_full", "allocations_per_frame"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j["same_path_upper"].get<bool>());
  EXPECT_TRUE(j["same_path_full"].get<bool>());
  EXPECT_EQ(j["allocations_per_frame"].get<double>(), 0.0);
}

TEST(BenchRun, FastAndExhaustiveFindTheSamePathWithEverythingOn) {
  // Continuous depth, simulated occlusion and scale cues, re-acquisition (the defaults), the
  // shipped learned prior at eval's weight and the anatomical priors, both bodies.
  auto prior = load_pose_prior(MOCAP_FIXTURES_DIR "/../../data/prior/cmu_pose_prior.bin");
  ASSERT_TRUE(prior.ok()) << prior.error();
  const PosePriorCost learned_upper(*prior, BodyKind::upper, 32.0f);
  const PosePriorCost learned_full(*prior, BodyKind::full, 32.0f);
  AnatomyOptions upper_options, full_options;
  upper_options.body = BodyKind::upper;
  full_options.body = BodyKind::full;
  const AnatomicalPrior anatomy_upper(upper_options), anatomy_full(full_options);
  BenchOptions o;
  o.repeats = 1;
  o.exhaustive_frames = 12;
  ASSERT_TRUE(std::isfinite(o.reacquire_nats));
  ASSERT_TRUE(o.evidence && o.continuous_depth);
  o.scale_evidence = true;  // and the scale cues, tabulated per mask
  o.unary_upper = {&learned_upper, &anatomy_upper};
  o.unary_full = {&learned_full, &anatomy_full};
  auto r = run_bench(excerpt(), o);
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_TRUE((*r)["same_path_upper"].get<bool>());
  EXPECT_TRUE((*r)["same_path_full"].get<bool>());
}

TEST(EvalRun, SharedClipsStayWithinTheirKnownBounds) {
  const std::filesystem::path dir = MOCAP_SHARED_DATA_DIR "/mocap/bandai_namco";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "no shared data at " << dir;
  for (const char* clip :
       {"dataset-1_bye_normal_001.bvh", "dataset-2_wave-both-hands_normal_001.bvh"}) {
    EvalOptions o;
    o.init = InitMode::truth;
    auto r = run_eval(read((dir / clip).string()), o);
    ASSERT_TRUE(r.ok()) << clip << ": " << r.error();
    // Every sign right, 1 px noise: the clamp's floor of about 24-30 mm (docs/ACCURACY.md).
    EXPECT_LT((*r)["baselines"]["true_signs"]["mpjpe_mm"].get<double>(), 40.0) << clip;
    EXPECT_GT((*r)["flip_accuracy"].get<double>(), 0.3) << clip;
  }
}

}  // namespace
}  // namespace mocap::eval
