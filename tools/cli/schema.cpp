// `dqlcs schema`: the JSON Schema of the scenario language, for editors that complete and validate
// TOML against one (docs/scenario-reference.md says how to point an editor at it).
#include "cli/command.hpp"
#include "dqlcs/dsl/scenario.hpp"

#include <CLI/CLI.hpp>

#include <iostream>

namespace dqlcs::cli {

Command add_schema(CLI::App& parent, const Invocation& /*invocation*/) {
  auto* cmd = parent.add_subcommand(
      "schema", "Print the JSON Schema of scenario files (every key, its type, bounds and choices), for editors");
  cmd->footer("It is made from the key table check reads scenarios with; docs/scenario.schema.json is a copy.");
  return {cmd, [] {
            std::cout << dsl::scenario_json_schema();
            return kOk;
          }};
}

} // namespace dqlcs::cli
