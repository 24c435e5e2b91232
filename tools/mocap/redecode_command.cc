// `mocap redecode TAKE...`: a closed take without a calibration pose decoded a second time, its
// link lengths known from frame 0 (firmware/take_redecode.h). Prints what it did per take.
#include <memory>
#include <string>
#include <vector>

#include "cli_support.h"
#include "command.h"
#include "mocap/firmware/take_redecode.h"

namespace mocap::cli {

namespace {
struct RedecodeArgs {
  std::vector<std::string> takes;
  firmware::RedecodeOptions options;
};

int run_redecode(const RedecodeArgs& a) {
  int failed = 0;
  for (const std::string& dir : a.takes) {
    auto r = firmware::redecode_take(dir, a.options);
    if (!r) {
      fail(r.error());
      ++failed;
      continue;
    }
    nlohmann::json lengths;
    for (int l = 0; l < link_count(r->body); ++l)
      lengths[link_name(l)] = r->lengths.px[static_cast<std::size_t>(l)];
    print({{"take", dir}, {"frames_3d", r->frames}, {"link_lengths_px", lengths}}, true);
  }
  return failed ? 1 : 0;
}
}  // namespace

Command add_redecode_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "redecode",
      "Decode takes recorded without a calibration pose again, their link lengths known from the "
      "first frame (rewrites joints3d.csv, take.bvh and take.json)");
  auto a = std::make_shared<RedecodeArgs>();
  cmd->add_option("takes", a->takes, "take folders")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--prior", a->options.prior,
                  "learned pose prior file (default: the one the take's config names)")
      ->check(CLI::ExistingFile);
  return {cmd, [a] { return run_redecode(*a); }};
}

}  // namespace mocap::cli
