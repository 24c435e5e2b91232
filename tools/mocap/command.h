// One `mocap` subcommand: its options live on `app`; `run` is called when it was chosen.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace mocap::cli {

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

Command add_eval_command(CLI::App& app);
Command add_bench_command(CLI::App& app);
Command add_skin_train_command(CLI::App& app);
Command add_skin_eval_command(CLI::App& app);
Command add_track_eval_command(CLI::App& app);
Command add_keypoint_fit_command(CLI::App& app);
Command add_prior_train_command(CLI::App& app);
Command add_prior_score_command(CLI::App& app);
Command add_render_command(CLI::App& app);
Command add_process_command(CLI::App& app);
Command add_redecode_command(CLI::App& app);
Command add_mirror_check_command(CLI::App& app);
Command add_serve_command(CLI::App& app);
Command add_passwd_command(CLI::App& app);

}  // namespace mocap::cli
