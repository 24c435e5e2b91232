// `mocap eval`'s two configurations: by default the box's decoder (the shipped learned prior at the
// box's weight, and the anatomical priors), with --paper the paper's (no pose prior); each gives
// exactly what run_eval gives with those costs.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <sys/wait.h>

#include "mocap/core/anatomical_prior.h"
#include "mocap/core/pose_prior.h"
#include "mocap/eval/eval_run.h"
#include "mocap/eval/prior_file.h"

namespace mocap::eval {
namespace {

const std::string kClip = MOCAP_FIXTURES_DIR "/cmu_131_01_excerpt.bvh";

std::string file_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// `mocap eval ARGS --json`'s output, parsed.
nlohmann::json run_cli(const std::string& args) {
  const auto out = std::filesystem::temp_directory_path() /
                   ("eval_command_test_" + std::to_string(::getpid()) + ".json");
  const int status = std::system((std::string(MOCAP_CLI_COMMAND) + " eval --bvh " + kClip + " " +
                                  args + " --json >" + out.string())
                                     .c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << args;
  const std::string text = file_text(out.string());
  std::filesystem::remove(out);
  return nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
}

// The figures: everything but the time taken and the report of the configuration.
std::string figures(nlohmann::json j) {
  for (const char* key : {"decode_us_per_frame", "configuration", "priors"}) j.erase(key);
  return j.dump(1);
}

EvalOptions cli_defaults(BodyKind body) {
  EvalOptions o;
  o.clip_name = std::filesystem::path(kClip).filename().string();
  o.scene.body = body;
  return o;
}

TEST(EvalCommand, PaperIsTheDecoderWithoutPriors) {
  const nlohmann::json cli = run_cli("--body full --paper");
  ASSERT_TRUE(cli.is_object());
  EXPECT_EQ(cli["configuration"], "paper");
  EXPECT_TRUE(cli["priors"]["pose_prior"].is_null());
  EXPECT_EQ(cli["priors"]["anatomy"], false);
  auto expected = run_eval(file_text(kClip), cli_defaults(BodyKind::full));
  ASSERT_TRUE(expected.ok()) << expected.error();
  EXPECT_EQ(figures(cli), figures(*expected));
}

TEST(EvalCommand, DefaultIsTheBoxsDecoderWithItsPriors) {
  const nlohmann::json cli = run_cli("--body full --no-baselines");
  ASSERT_TRUE(cli.is_object());
  EXPECT_EQ(cli["configuration"], "box");
  ASSERT_TRUE(cli["priors"]["pose_prior"].is_string());
  EXPECT_EQ(std::filesystem::path(cli["priors"]["pose_prior"].get<std::string>()).filename(),
            "cmu_pose_prior.bin");
  EXPECT_EQ(cli["priors"]["prior_weight"], 64);  // firmware BoxConfig::prior_weight
  EXPECT_EQ(cli["priors"]["anatomy"], true);

  auto prior = load_pose_prior(MOCAP_SOURCE_DATA_DIR "/prior/cmu_pose_prior.bin");
  ASSERT_TRUE(prior.ok()) << prior.error();
  const PosePriorCost learned(*prior, BodyKind::full, 64.0f);
  AnatomyOptions ao;
  ao.body = BodyKind::full;
  const AnatomicalPrior anatomy(ao);
  EvalOptions o = cli_defaults(BodyKind::full);
  o.baselines = false;
  o.unary_costs = {&learned, &anatomy};
  o.learned_prior = &learned;
  auto expected = run_eval(file_text(kClip), o);
  ASSERT_TRUE(expected.ok()) << expected.error();
  EXPECT_EQ(figures(cli), figures(*expected));
  // The priors change the decoding: the two configurations are not the same run.
  o.unary_costs.clear();
  o.learned_prior = nullptr;
  auto paper = run_eval(file_text(kClip), o);
  ASSERT_TRUE(paper.ok()) << paper.error();
  EXPECT_NE(figures(cli), figures(*paper));
}

}  // namespace
}  // namespace mocap::eval
