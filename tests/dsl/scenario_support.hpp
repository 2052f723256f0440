#pragma once
// Helpers for DSL tests: edit an inline scenario, find where a piece of it stands, and check that
// loading it fails at exactly that line and column.
#include "dqlcs/dsl/scenario.hpp"

#include <catch2/catch.hpp>

#include <string>

namespace dqlcs::test {

inline std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto p = text.find(from);
  REQUIRE(p != std::string::npos);
  return text.replace(p, from.size(), to);
}

/// 1-based line and column of the first `needle` in `text` (plus `offset` columns).
inline dsl::SourceLoc where(const std::string& text, const std::string& needle, std::uint32_t offset = 0) {
  const auto p = text.find(needle);
  REQUIRE(p != std::string::npos);
  dsl::SourceLoc loc{1, 1};
  for (std::size_t i = 0; i < p; ++i) {
    if (text[i] == '\n') {
      ++loc.line;
      loc.column = 1;
    } else {
      ++loc.column;
    }
  }
  loc.column += offset;
  return loc;
}

/// The scenario must fail with its first error at exactly `at`, its message containing `words`.
inline void scenario_should_fail(const std::string& text, dsl::SourceLoc at, const std::string& words) {
  const auto r = dsl::load_scenario(text, "s.toml");
  REQUIRE_FALSE(r.ok());
  REQUIRE_FALSE(r.errors.empty());
  const dsl::Diagnostic& e = r.errors.front();
  INFO(e.to_string());
  CHECK(e.loc.line == at.line);
  CHECK(e.loc.column == at.column);
  CHECK(e.message.find(words) != std::string::npos);
  CHECK(e.to_string().rfind("s.toml:" + std::to_string(at.line) + ":" + std::to_string(at.column) + ": error: ", 0) ==
        0);
}

} // namespace dqlcs::test
