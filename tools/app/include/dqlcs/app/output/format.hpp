#pragma once
// What a command prints on stdout: a table for people (text), or the same numbers for a
// spreadsheet (csv) or a script (json).
#include <cstdint>
#include <string_view>

namespace dqlcs::app {

enum class Format : std::uint8_t { text, csv, json };

/// "csv" and "json" by name; anything else is text (the command line checks the choices).
constexpr Format parse_format(std::string_view f) {
  return f == "csv" ? Format::csv : f == "json" ? Format::json : Format::text;
}

} // namespace dqlcs::app
