// What the program and every command share on the command line: the help formatter, the seed
// option's check, and what an unknown argument is told.
#include "cli/command.hpp"

#include "dqlcs/app/output/output_dir.hpp"
#include "dqlcs/dsl/suggest.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

namespace dqlcs::cli {

std::string PlainFormatter::make_option_opts(const CLI::Option* opt) const {
  if (opt->get_type_size() == 0) return {}; // a flag
  const std::string type = opt->get_type_name();
  std::string shown = type.substr(0, type.find(':'));
  if (const auto brace = type.find('{'); brace != std::string::npos)
    shown = type.substr(brace);
  else if (shown == "UINT" || shown == "INT")
    shown = "N";
  else if (shown == "FLOAT")
    shown = "X";
  if (opt->get_expected_max() == CLI::detail::expected_max_vector_size) shown += " ...";
  if (opt->get_required()) shown += " (required)";
  return " " + shown;
}

CLI::Option* add_set_option(CLI::App& cmd, std::vector<std::string>& sets, const std::string& help) {
  return cmd.add_option("--set", sets, help)->type_name("KEY=VALUE")->allow_extra_args(false);
}

CLI::Option* add_format_option(CLI::App& cmd, std::string& format, const std::string& help) {
  return cmd.add_option("--format", format, help)->check(CLI::IsMember({"text", "csv", "json"}));
}

CLI::Validator writable_file() {
  return CLI::Validator(
             [](std::string& text) -> std::string {
               const auto why = dqlcs::app::output_file_problem(text);
               return why ? fmt::format("{}: {}", text, *why) : std::string{};
             },
             "FILE")
      .name("FILE");
}

CLI::Validator seed_range() {
  return CLI::Validator(
             [](std::string& text) -> std::string {
               std::uint64_t v = 0;
               const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
               if (ec != std::errc{} || end != text.data() + text.size() ||
                   v > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
                 return "a seed is a whole number from 0 to 9223372036854775807, not '" + text + "'";
               return {};
             },
             "0..2^63-1")
      .name("SEED");
}

void print_unknown_arguments(const CLI::App& app, int argc, char** argv) {
  const auto chosen = app.get_subcommands();
  const CLI::App& sub = chosen.empty() ? app : *chosen.front();
  const std::string who = chosen.empty() ? "dqlcs" : "dqlcs " + sub.get_name();
  std::vector<std::string> names;
  for (const CLI::Option* o : sub.get_options()) {
    for (const auto& l : o->get_lnames()) names.push_back("--" + l);
    for (const auto& sn : o->get_snames()) names.push_back("-" + sn);
  }
  bool any_option = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--") break;
    if (arg.size() < 2 || arg[0] != '-') continue;
    const std::string name = arg.substr(0, arg.find('='));
    if (std::find(names.begin(), names.end(), name) != names.end()) continue;
    any_option = true;
    std::cerr << fmt::format("{}: error: unknown option '{}'{}\n", who, name, dqlcs::dsl::did_you_mean(name, names));
  }
  if (!any_option) {
    std::string words;
    for (const auto& w : app.remaining(true)) words += (words.empty() ? "'" : ", '") + w + "'";
    std::cerr << fmt::format("{}: error: unexpected argument{} {}\n", who, app.remaining_size(true) == 1 ? "" : "s",
                             words);
  }
  std::cerr << fmt::format("Run '{} --help' for the options.\n", who);
}

} // namespace dqlcs::cli
