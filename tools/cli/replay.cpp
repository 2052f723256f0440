// `dqlcs replay`: one trial of a finished run as an offline HTML page: the robot moving through
// the room, what its sensors heard and the learner chose at each cycle, and the cycle's phases.
#include "dqlcs/app/running/replay.hpp"
#include "cli/command.hpp"
#include "dqlcs/app/output/output_dir.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdint>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

namespace dqlcs::cli {
namespace {

struct ReplayArgs {
  std::string run_dir;
  std::uint32_t trial = 1;
  std::string page; ///< empty: RUN_DIR/replay-trial-N.html
};

int replay(const ReplayArgs& a) {
  std::string error;
  const auto html = app::replay_run(a.run_dir, a.trial, error);
  if (!html) {
    std::cerr << "dqlcs replay: error: " << error << '\n';
    return kBadInput;
  }
  const std::string page = a.page.empty()
      ? (std::filesystem::path(a.run_dir) / fmt::format("replay-trial-{}.html", a.trial)).string()
      : a.page;
  if (const auto problem = app::output_file_problem(page)) {
    std::cerr << "dqlcs replay: error: " << *problem << '\n';
    return kBadInput;
  }
  app::write_output_file(page, *html);
  std::cout << "wrote " << page << '\n';
  return kOk;
}

} // namespace

Command add_replay(CLI::App& parent, const Invocation& /*invocation*/) {
  auto a = std::make_shared<ReplayArgs>();
  auto* cmd = parent.add_subcommand(
      "replay",
      "Replay one trial of a run as an offline HTML page: the robot moving, what it sensed and chose at "
      "each cycle, the cycle's phases; play, pause, step, scrub");
  cmd->add_option("run", a->run_dir, "A folder `dqlcs run --out` wrote (its summary.json names the scenario)")
      ->type_name("RUN_DIR")
      ->required();
  cmd->add_option("--trial", a->trial, "The trial to replay, 1-based (default 1)")->type_name("N");
  cmd->add_option("--page,-o", a->page, "Write the page to FILE (default: RUN_DIR/replay-trial-N.html)")
      ->type_name("FILE")
      ->check(writable_file());
  cmd->footer("Run it from the folder the run was started in: the run names its scenario file as it was given. The "
              "trial is run again (a run is deterministic), and refused when the scenario has changed.");
  return {cmd, [a] { return replay(*a); }};
}

} // namespace dqlcs::cli
