// `mocap`: the host tool. One binary, one subcommand per job (each in its own *_command.cc).
#include <vector>

#include <CLI/CLI.hpp>

#include "command.h"

// What throws out of here is a bug, not an input error (those are Results): std::terminate's
// message and a non-zero exit are the right end for it.
// NOLINTNEXTLINE(bugprone-exception-escape)
int main(int argc, char** argv) {
  CLI::App app{"mocap: host tools of the mocapbox motion-capture box"};
  app.require_subcommand(1);
  const std::vector<mocap::cli::Command> commands = {
      mocap::cli::add_eval_command(app),         mocap::cli::add_bench_command(app),
      mocap::cli::add_skin_train_command(app),   mocap::cli::add_skin_eval_command(app),
      mocap::cli::add_track_eval_command(app),   mocap::cli::add_prior_train_command(app),
      mocap::cli::add_prior_score_command(app),  mocap::cli::add_render_command(app),
      mocap::cli::add_process_command(app),      mocap::cli::add_redecode_command(app),
      mocap::cli::add_keypoint_fit_command(app), mocap::cli::add_mirror_check_command(app),
      mocap::cli::add_serve_command(app),        mocap::cli::add_passwd_command(app),
  };
  CLI11_PARSE(app, argc, argv);
  for (const auto& command : commands)
    if (command.app->parsed()) return command.run();
  return 0;
}
