#pragma once
// How a run or a sweep was made, for the files it writes: the tool, the scenario's bytes (and
// its includes') by SHA-256, the overrides, a rule base it started from, the command line.
// Paths are recorded as given, or as the including file names them: never via the working directory.
#include "dqlcs/app/output/json.hpp"
#include "dqlcs/dsl/scenario.hpp"

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dqlcs::app {

/// How a run was asked for, kept beside what it did (never inside the run): summary.json records
/// it. Empty fields are recorded as null.
struct Provenance {
  std::string command = {};           ///< the command line, as command_line() quotes it
  std::string load_rules_file = {};   ///< the rule file the run started from (--load-rules), as given
  std::string load_rules_sha256 = {}; ///< the SHA-256 of that file's bytes
};

/// Each included file, relative to the folder of the file that includes it, as the include
/// names it ("../shared/curly.toml"), and the SHA-256 of its bytes as read.
std::vector<std::pair<std::string, std::string>> include_hashes(const dsl::ScenarioModel& m);

/// The JSON array [{"file": ..., "sha256": ...}, ...] of include_hashes.
Json includes_json(const dsl::ScenarioModel& m);

/// The JSON array of the model's overrides as "KEY=VALUE" strings.
Json overrides_json(const std::vector<dsl::Override>& overrides);

/// A summary.json's first members, in this order: "format", "tool", "scenario", "file", "sha256",
/// "includes", "overrides"; the caller adds the rest.
Json summary_head_json(std::string_view format, const dsl::ScenarioModel& m);

/// A command line as one string a shell would read back: the program named "dqlcs", each
/// argument quoted when it holds anything beyond [A-Za-z0-9_./=,:+-].
std::string command_line(int argc, const char* const* argv);

} // namespace dqlcs::app
