#pragma once
// "Did you mean": the known name nearest a misspelt one, for scenario keys, table names, sensor
// and module names, and the command line's options.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dqlcs::dsl {

/// Optimal string alignment distance: Levenshtein (insertions, deletions, substitutions) plus
/// the swap of two neighbours, so "max_cylces" is one step from "max_cycles".
std::size_t edit_distance(std::string_view a, std::string_view b);

/// Of `known`, the name nearest `word`, if it is near: at most max(2, |word|/3) steps away.
/// The first of equally near names wins.
std::optional<std::string> nearest(std::string_view word, const std::vector<std::string>& known);

/// "; did you mean 'x'?" with the nearest known name, or "" when none is near.
std::string did_you_mean(std::string_view word, const std::vector<std::string>& known);

} // namespace dqlcs::dsl
