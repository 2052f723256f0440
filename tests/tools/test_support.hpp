#pragma once
// Shared by the tools tests: load a shipped scenario under its repository-relative name (so
// outputs that name the file are the same on every machine) and read files.
#include "dqlcs/app/running/run.hpp"

#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace dqlcs::test {

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// `relative` is e.g. "scenarios/thesis/approach_goal.toml". Read from the source tree (its
/// includes with it), recorded under the relative name, whatever the working directory.
inline dsl::ScenarioModel shipped(const std::string& relative, std::uint64_t seed,
                                  const std::vector<dsl::Override>& overrides = {}) {
  auto r = dsl::load_scenario_file(std::string(DQLCS_SOURCE_DIR) + "/" + relative, overrides);
  for (const auto& e : r.errors) FAIL(e.to_string());
  REQUIRE(r.ok());
  r.value->file = relative;
  r.value->set_seed(seed);
  return std::move(*r.value);
}

} // namespace dqlcs::test
