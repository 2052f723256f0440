// `dqlcs rules`: rule tables as Tables 6.3 and 6.4 print them, from a run, a rule table or a saved rule file.
#include "cli/command.hpp"
#include "dqlcs/app/running/rule_file.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace dqlcs::cli {
namespace {

struct RulesArgs {
  std::string path;
  dqlcs::app::RuleFilter filter;
};

int rules(const RulesArgs& a) {
  std::vector<std::string> errors;
  const std::string text = dqlcs::app::print_rule_tables(a.path, errors, a.filter);
  for (const auto& e : errors) std::cerr << e << '\n';
  if (!errors.empty()) return kBadInput;
  std::cout << text;
  return kOk;
}

} // namespace

Command add_rules(CLI::App& parent, const Invocation& /*invocation*/) {
  auto a = std::make_shared<RulesArgs>();

  auto* cmd = parent.add_subcommand(
      "rules",
      "Print rule tables as Tables 6.3/6.4 do, from a run directory, a rules-<module>.csv or a saved rule file");
  cmd->add_option("path", a->path, "Run directory, rules-<module>.csv or --save-rules file")
      ->type_name("PATH")
      ->required();

  cmd->add_flag("--best", a->filter.best,
                "Only the best rule of each condition: the lowest Q, or a bucket brigade's strongest");
  cmd->add_flag("--visited", a->filter.visited, "Only rules whose Q-value was updated at least once");
  cmd->add_option("--condition", a->filter.condition,
                  "Only conditions matching a pattern of 0, 1 and # (either), e.g. 0##1")
      ->type_name("PATTERN");
  return {cmd, [a] { return rules(*a); }};
}

} // namespace dqlcs::cli
