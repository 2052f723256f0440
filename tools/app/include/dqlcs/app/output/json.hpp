#pragma once
// JSON through nlohmann::json (#33): every JSON file dqlcs writes is built as a value and printed
// here, so that escaping, nesting and numbers are the library's, and the two choices that are
// ours are made in one place: the layout (json_text) and what a number that is not finite
// becomes (json_number: null, which readers take as "not applicable").
#include "dqlcs/core/sim_time.hpp"

#include <nlohmann/json.hpp>

#include <initializer_list>
#include <string>
#include <string_view>

namespace dqlcs::app {

/// A JSON value whose object keys keep the order they were set in: the order the formats document.
using Json = nlohmann::ordered_json;

/// A number: finite values as they are (an integral one without a fraction, as `fmt` prints it:
/// 14, not 14.0), anything else null: a criterion never reached, a p of no test. The one place
/// that decides what a non-finite number becomes.
Json json_number(double v);

/// A time in seconds: the double nearest its exact decimal (nanoseconds / 1e9, one correctly
/// rounded division), so that it reads back as the 9-decimal text would.
Json json_seconds(SimTime t);

/// The text of a JSON file: containers down to `open_levels` levels deep one member a line,
/// indented by two spaces, and so are the top-level members named in `open_members` (a list of
/// rows: "verdicts", "robots"); other containers on one line, ", " and ": " between their members;
/// a newline at the end. Strings and numbers are nlohmann's (UTF-8 kept, control characters
/// escaped, bytes that are not UTF-8 as U+FFFD).
std::string json_text(const Json& j, int open_levels = 1, std::initializer_list<std::string_view> open_members = {});

} // namespace dqlcs::app
