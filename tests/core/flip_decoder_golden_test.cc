// FlipDecoder pinned bit for bit: on the bundled CMU excerpts, in the configurations the box and
// `mocap eval` run, every frame's chosen signs, the links it could change, and per link the cost
// margin (nats to the best path with that sign the other way) and the output depth, as float
// bits, against tests/fixtures/flip_decoder_golden.txt. A change that is meant to keep every
// figure (a refactoring) must pass as it is; one that is meant to move them regenerates the file
// (and says why in its commit):
//   MOCAP_WRITE_GOLDEN=$PWD/tests/fixtures/flip_decoder_golden.txt
//   build/host-debug/tests/mocap_core_tests --gtest_filter='FlipDecoderGolden.*'
// (one command: the variable set for the test binary).
// The file holds the figures of an x86-64 build (gcc, SSE2, no FMA contraction: the project
// builds with -std=c++20, not gnu++20); debug and release builds give the same bits. On other
// targets the test skips (see the test).
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mocap/core/anatomical_prior.h"
#include "mocap/core/bvh.h"
#include "mocap/core/flip_decoder.h"
#include "mocap/core/link_lengths.h"
#include "mocap/core/pose_prior.h"
#include "mocap/core/scene.h"
#include "mocap/core/skeleton_map.h"

// A namespace of its own: unity builds put this file beside the other core tests.
namespace mocap::decoder_golden {
namespace {

const char* const kGoldenFile = "flip_decoder_golden.txt";
// Frames decoded per clip (at 30 fps): enough for the ring of lag + 1 layers to wrap, few enough
// for a debug build to get through in seconds.
constexpr int kFrames = 24;
const char* const kClips[] = {"cmu_02_03_excerpt.bvh", "cmu_05_02_excerpt.bvh",
                              "cmu_131_01_excerpt.bvh"};

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string fixture_path(const std::string& name) {
  return std::string(MOCAP_FIXTURES_DIR) + "/" + name;
}

// The shipped prior (data/prior), two levels above the fixtures.
PosePrior shipped_prior() {
  const std::string bytes = read_text(fixture_path("../../data/prior/cmu_pose_prior.bin"));
  auto prior = PosePrior::parse(std::span<const std::uint8_t>(
      reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
  EXPECT_TRUE(prior) << (prior ? "" : prior.error());
  return prior ? std::move(*prior) : PosePrior{};
}

// A clip as `mocap eval` films it: the protocol's camera, 1 px noise, seed 1.
Scene scene_of(const std::string& clip_name, BodyKind body) {
  auto clip = parse_bvh(read_text(fixture_path(clip_name)));
  EXPECT_TRUE(clip) << clip_name;
  if (!clip) return {};
  auto map = map_skeleton(*clip, BodyKind::full);
  EXPECT_TRUE(map) << clip_name;
  if (!map) return {};
  SceneOptions so;
  so.body = body;
  auto scene = make_scene(model_positions(*clip, *map), clip->frame_time, so);
  EXPECT_TRUE(scene) << clip_name;
  return scene ? std::move(*scene) : Scene{};
}

// Cues made from the truth, the same on every platform (no random draws): the order of each
// forearm against the torso at its wrist, and the depth of the head and the wrists against the
// waist with a fixed error pattern of a few px.
ImageEvidence evidence_of(const Joints3& truth, const Joints2& seen, std::size_t frame) {
  ImageEvidence e;
  const auto z = [&](Joint j) { return truth[index(j)].z(); };
  for (const auto [forearm, elbow, wrist] :
       {std::array<int, 3>{link::left_forearm, index(Joint::left_elbow), index(Joint::left_wrist)},
        std::array<int, 3>{link::right_forearm, index(Joint::right_elbow),
                           index(Joint::right_wrist)}}) {
    const float forearm_z = 0.5f * (truth[elbow].z() + truth[wrist].z());
    const float torso_z = 0.5f * (z(Joint::neck) + z(Joint::waist));
    const bool torso_front = torso_z > forearm_z;
    e.add(OcclusionCue{static_cast<std::int8_t>(torso_front ? link::torso : forearm),
                       static_cast<std::int8_t>(torso_front ? forearm : link::torso), seen[wrist],
                       0.8f});
  }
  int n = 0;
  for (Joint j : {Joint::head, Joint::left_wrist, Joint::right_wrist}) {
    const float error = static_cast<float>(
        static_cast<int>((frame * 7 + static_cast<std::size_t>(n++ * 3)) % 9) - 4);
    e.add(ScaleCue{static_cast<std::int8_t>(index(j)),
                   static_cast<std::int8_t>(index(Joint::waist)), z(j) - z(Joint::waist) + error,
                   12.0f});
  }
  return e;
}

enum class Init { none, truth, lengths };
struct Setup {
  const char* name;
  BodyKind body;
  DecoderConfig config;
  Init init = Init::none;
  bool priors = false;    // the box's: the shipped prior at weight 64 and the anatomical prior
  bool evidence = false;  // evidence_of() in every frame
  int frames = kFrames;   // at most this many of the clip's first frames
  bool one_clip = false;  // the dance excerpt (cmu_05_02) only
};

DecoderConfig base(BodyKind body) {
  DecoderConfig c;
  c.body = body;
  return c;
}

std::vector<Setup> setups() {
  const float off = std::numeric_limits<float>::infinity();
  std::vector<Setup> out;
  for (BodyKind body : {BodyKind::upper, BodyKind::full}) {
    // `mocap eval`'s decoder as it ships (velocity, lag 10, re-acquisition, continuous depth).
    out.push_back({"eval", body, base(body)});
    // The box's: both priors, the lengths known from calibration.
    out.push_back({"box", body, base(body), Init::lengths, true});
  }
  // The paper's: the clamp's depths, no re-acquisition, the first pose known.
  DecoderConfig paper = base(BodyKind::full);
  paper.continuous_depth = false;
  paper.reacquire_nats = off;
  out.push_back({"paper", BodyKind::full, paper, Init::truth, false, false, kFrames, true});
  // On one clip: whole-clip decoding, image evidence, a first-order cost with and without
  // re-acquisition.
  DecoderConfig batch = base(BodyKind::upper);
  batch.batch = true;
  out.push_back({"batch", BodyKind::upper, batch, Init::none, true, false, kFrames, true});
  Setup evidence{"box_evidence", BodyKind::full, base(BodyKind::full), Init::lengths, true, true};
  evidence.one_clip = true;
  out.push_back(evidence);
  DecoderConfig first_order = base(BodyKind::full);
  first_order.cost = CostKind::depth_change;
  out.push_back(
      {"depth_change", BodyKind::full, first_order, Init::none, true, false, kFrames, true});
  first_order.reacquire_nats = off;
  out.push_back({"depth_change_paper", BodyKind::full, first_order, Init::truth, false, false,
                 kFrames, true});
  // The exhaustive reference, on the first frames of one clip (it scores every pair of nodes):
  // with re-acquisition second order on the upper body and first order on the full body; without
  // it both orders on the upper body (the full body takes seconds a frame in a debug build).
  for (CostKind cost : {CostKind::velocity, CostKind::depth_change}) {
    const BodyKind body = cost == CostKind::velocity ? BodyKind::upper : BodyKind::full;
    DecoderConfig exhaustive = base(body);
    exhaustive.decoder = DecoderKind::exhaustive;
    exhaustive.cost = cost;
    const bool second = cost == CostKind::velocity;
    out.push_back({second ? "exhaustive" : "exhaustive_first_order", body, exhaustive,
                   Init::lengths, true, false, 5, true});
    exhaustive.body = BodyKind::upper;
    exhaustive.reacquire_nats = off;
    out.push_back({second ? "exhaustive_paper" : "exhaustive_first_order_paper", BodyKind::upper,
                   exhaustive, Init::truth, false, false, 5, true});
  }
  return out;
}

// Appends " <v in hex>" (appends, not operator+: gcc 12 warns falsely on `" " + string`).
void put_hex(std::string& line, std::uint32_t v, int digits) {
  char buf[16];
  std::snprintf(buf, sizeof buf, " %0*x", digits, v);
  line += buf;
}

std::string head_of(const Setup& s, const char* clip) {
  std::string line = s.name;
  line += ' ';
  line += clip;
  line += ' ';
  line += body_name(s.body);
  return line;
}

// One line per frame: setup clip body frame, the cheapest path's cost once the frame was pushed
// (DecoderStats::path_cost, double bits), mask variable, then per link of the body the margin
// and dz as float bits.
std::string line_of(const Setup& s, const char* clip, const PoseEstimate& e,
                    const std::vector<double>& path_cost) {
  std::string line = head_of(s, clip);
  line += ' ';
  line += std::to_string(e.frame);
  char buf[24];
  std::snprintf(buf, sizeof buf, " %016llx",
                static_cast<unsigned long long>(
                    std::bit_cast<std::uint64_t>(path_cost[static_cast<std::size_t>(e.frame)])));
  line += buf;
  put_hex(line, e.mask, 4);
  put_hex(line, e.variable, 4);
  line += " m";
  for (int l = 0; l < link_count(s.body); ++l)
    put_hex(line, std::bit_cast<std::uint32_t>(e.sign_margin[l]), 8);
  line += " z";
  for (int l = 0; l < link_count(s.body); ++l)
    put_hex(line, std::bit_cast<std::uint32_t>(e.dz[l]), 8);
  return line;
}

std::string stats_line(const Setup& s, const char* clip, const DecoderStats& st) {
  std::string line = head_of(s, clip);
  line += " stats";
  for (std::int64_t v : {st.frames, st.nodes, st.transitions, st.overflow_frames,
                         st.capped_flip_frames, st.relaxed_frames}) {
    line += ' ';
    line += std::to_string(v);
  }
  return line;
}

void decode(const Setup& s, const char* clip, const PosePrior& prior,
            std::vector<std::string>& lines) {
  const Scene scene = scene_of(clip, s.body);
  if (scene.observed.empty()) return;
  const PosePriorCost learned(prior, s.body, 64.0f);  // the box's weight (firmware config)
  AnatomyOptions ao;
  ao.body = s.body;
  const AnatomicalPrior anatomy(ao);
  FlipDecoder decoder(s.config);
  if (s.priors) {
    decoder.add_unary_cost(&learned);
    decoder.add_unary_cost(&anatomy);
  }
  if (s.init == Init::truth) decoder.set_initial_pose(scene.truth.front());
  if (s.init == Init::lengths) decoder.set_known_lengths(lengths_of(scene.truth.front(), s.body));
  const std::size_t frames =
      std::min<std::size_t>(static_cast<std::size_t>(s.frames), scene.observed.size());
  PoseEstimate e;
  std::vector<double> path_cost(frames);
  std::vector<PoseEstimate> out;
  for (std::size_t i = 0; i < frames; ++i) {
    std::optional<ImageEvidence> ev;
    if (s.evidence) ev = evidence_of(scene.truth[i], scene.observed[i], i);
    if (decoder.push(scene.observed[i], ev ? &*ev : nullptr, e)) out.push_back(e);
    path_cost[i] = decoder.stats().path_cost;
  }
  while (decoder.flush(e)) out.push_back(e);
  for (const PoseEstimate& p : out) lines.push_back(line_of(s, clip, p, path_cost));
  lines.push_back(stats_line(s, clip, decoder.stats()));
}

std::vector<std::string> decode_everything() {
  const PosePrior prior = shipped_prior();
  std::vector<std::string> lines;
  for (const Setup& s : setups())
    for (const char* clip : kClips)
      if (!s.one_clip || clip == kClips[1]) decode(s, clip, prior, lines);
  return lines;
}

std::vector<std::string> read_golden(const std::string& path) {
  std::vector<std::string> lines;
  std::istringstream in(read_text(path));
  for (std::string l; std::getline(in, l);)
    if (!l.empty() && l.front() != '#') lines.push_back(l);
  return lines;
}

TEST(FlipDecoderGolden, EveryFrameIsWhatTheGoldenFileHolds) {
  const std::vector<std::string> lines = decode_everything();
  if (const char* out = std::getenv("MOCAP_WRITE_GOLDEN")) {
    std::ofstream f(out, std::ios::binary);
    f << "# FlipDecoder, bit for bit (tests/core/flip_decoder_golden_test.cc says how to remake "
         "it).\n"
         "# setup clip body frame path_cost mask variable m <margin per link> z <dz per link>: "
         "bits\n"
         "# setup clip body stats frames nodes transitions overflow capped relaxed\n";
    for (const std::string& l : lines) f << l << '\n';
    ASSERT_TRUE(f.good()) << out;
    GTEST_SKIP() << "wrote " << lines.size() << " lines to " << out;
  }
#if !defined(__x86_64__)
  // Other targets round differently in the last bits (aarch64's GCC fuses multiply-adds: 428 of
  // the 449 lines differ there, in the depths' low bits), so the file pins x86-64 builds only.
  GTEST_SKIP() << "the golden file holds an x86-64 build's bits";
#endif
  const std::vector<std::string> golden = read_golden(fixture_path(kGoldenFile));
  ASSERT_FALSE(golden.empty()) << "missing " << fixture_path(kGoldenFile);
  int differing = 0;
  for (std::size_t i = 0; i < std::max(lines.size(), golden.size()); ++i) {
    const std::string got = i < lines.size() ? lines[i] : "(none)";
    const std::string want = i < golden.size() ? golden[i] : "(none)";
    if (got == want) continue;
    if (++differing <= 3)
      ADD_FAILURE() << "data line " << i + 1 << " (comment lines not counted)"
                    << "\n  want " << want << "\n  got  " << got;
  }
  EXPECT_EQ(differing, 0) << "of " << golden.size() << " lines";
  EXPECT_EQ(lines.size(), golden.size());
}

}  // namespace
}  // namespace mocap::decoder_golden
