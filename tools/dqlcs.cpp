// The dqlcs command: run and check TOML scenarios of the thesis's robot-learning experiments.
// Each command lives in a file of its own under tools/cli/ (its options, help and handler) and is
// registered by one line of tools/cli/commands.def; main adds them from that table, parses the
// command line and runs the one chosen.
// Exit status: 0 ok, 2 bad usage or bad scenario, 1 anything else.
#include "cli/command.hpp"

#include "dqlcs/app/output/provenance.hpp"
#include "dqlcs/app/version.hpp"
#include "dqlcs/dsl/suggest.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <array>
#include <exception>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace {

/// The commands, in the order `dqlcs --help` lists them (cli/commands.def).
constexpr std::array kCommands = {
#define DQLCS_COMMAND(name, file) &dqlcs::cli::add_##name,
#include "cli/commands.def"
#undef DQLCS_COMMAND
};

/// A parse that did not come to a command: help, the version, or a usage error explained.
int parse_failure(const CLI::App& app, const CLI::ParseError& e, int argc, char** argv) {
  using dqlcs::cli::kBadInput;
  if (dynamic_cast<const CLI::CallForHelp*>(&e) != nullptr || dynamic_cast<const CLI::CallForAllHelp*>(&e) != nullptr ||
      dynamic_cast<const CLI::CallForVersion*>(&e) != nullptr)
    return app.exit(e);
  if (dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr) {
    // Arguments no option takes: name the nearest option (or subcommand) of each unknown one.
    dqlcs::cli::print_unknown_arguments(app, argc, argv);
    return kBadInput;
  }
  if (app.get_subcommands().empty() && argc > 1) {
    std::vector<std::string> commands;
    for (const CLI::App* c : app.get_subcommands([](const CLI::App*) { return true; }))
      commands.push_back(c->get_name());
    const bool option = argv[1][0] == '-';
    std::cerr << fmt::format("dqlcs: error: unknown {} '{}'{}\nThe commands are {}; 'dqlcs COMMAND --help' says "
                             "what each takes.\n",
                             option ? "option" : "command", argv[1],
                             option ? "" : dqlcs::dsl::did_you_mean(argv[1], commands), fmt::join(commands, ", "));
    return kBadInput;
  }
  if (argc == 1) { // no command at all: what there is to do
    std::cerr << app.help();
    return kBadInput;
  }
  app.exit(e);
  return kBadInput;
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"dqlcs: a deterministic discrete-event simulator of Curly, the thesis's B12 robot, learning with a\n"
               "(distributed) Q-learning classifier system. Scenarios are TOML files: see docs/scenario-reference.md.",
               "dqlcs"}; // usage lines name the program, not the path it was started by
  app.set_version_flag("--version,-V", dqlcs::app::kToolVersion);
  app.formatter(std::make_shared<dqlcs::cli::PlainFormatter>()); // before the subcommands, which take it over
  app.require_subcommand(1);
  app.footer("Exit status: 0 ok, 2 bad usage or bad scenario, 1 anything else.");

  const dqlcs::cli::Invocation invocation{dqlcs::app::command_line(argc, argv)};
  std::vector<dqlcs::cli::Command> commands;
  for (const auto add : kCommands) commands.push_back(add(app, invocation));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return parse_failure(app, e, argc, argv);
  }
  try {
    for (const auto& c : commands)
      if (c.app->parsed()) return c.run();
  } catch (const std::exception& e) {
    std::cerr << "dqlcs: error: " << e.what() << '\n';
    return dqlcs::cli::kFailure;
  }
  return dqlcs::cli::kBadInput;
}
