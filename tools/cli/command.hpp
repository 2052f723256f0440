#pragma once
// The dqlcs command line: one file a command (run.cpp, check.cpp, ...), each owning its options,
// its help text and its handler; tools/dqlcs.cpp walks the table of them. Exit status: 0 ok,
// 2 bad usage or bad scenario, 1 anything else.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace dqlcs::cli {

inline constexpr int kOk = 0;
inline constexpr int kFailure = 1;
inline constexpr int kBadInput = 2;

/// What a command may know of the whole command line beyond its own options.
struct Invocation {
  std::string command_line; ///< as a shell would read it back, for summary.json's provenance
};

/// A command added to the program: its subcommand (holding its options and help), and what runs
/// when it is the one chosen. `run` owns the parsed options; it returns the exit status.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

/// Adds a command to `parent`.
using AddCommand = Command (*)(CLI::App& parent, const Invocation& invocation);

// Each command's add_<name> (commands.def is their one list).
#define DQLCS_COMMAND(name, file) Command add_##name(CLI::App& parent, const Invocation& invocation);
#include "cli/commands.def"
#undef DQLCS_COMMAND

/// `--set KEY=VALUE` (repeatable): a scenario key overridden, as every command that loads one takes it.
CLI::Option* add_set_option(CLI::App& cmd, std::vector<std::string>& sets, const std::string& help);
/// `--format text|csv|json`: what stdout gets.
CLI::Option* add_format_option(CLI::App& cmd, std::string& format, const std::string& help);

/// A file option's value (--save-rules, --plot, --trace) that can be written: checked as the
/// command line is read, before any work (app::output_file_problem).
CLI::Validator writable_file();

/// Seeds as the scenario file allows them: 0 to 2^63 - 1 (not a negative number read modulo 2^64).
CLI::Validator seed_range();

/// `--help` without the parser's type noise ("UINT:UINT in [1 - 10000000]"): an option shows a
/// plain placeholder (N, X, TEXT) or its choices; its description gives the unit and default.
class PlainFormatter final : public CLI::Formatter {
public:
  [[nodiscard]] std::string make_option_opts(const CLI::Option* opt) const override;
};

/// For an ExtrasError: each argument that looks like an option but is none of the subcommand's,
/// with the nearest that is ("--seeds" on run: "did you mean '--seed'?"); else the stray words.
void print_unknown_arguments(const CLI::App& app, int argc, char** argv);

} // namespace dqlcs::cli
