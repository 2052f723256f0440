#pragma once
// Names that become files and folders (a scenario's out/<name>/, rules-<module>.csv, a robot's
// rows, an experiment arm's data/<label>/), and names as a message shows them.
#include <cstddef>
#include <string>
#include <string_view>

namespace dqlcs::dsl {

/// What a file name must be, as messages say it.
inline constexpr std::string_view kFileNameRule = "1-64 letters, digits, '_', '-' or '.', not starting with '.' or '-'";

/// Whether `name` stays one file or folder name, the same on every system: kFileNameRule (not
/// '.'-first, which hides it or climbs out; not '-'-first, which a command reads as an option).
bool is_file_name(std::string_view name);

/// `text` quoted for a message: 'text' whole when it has at most `shown` characters, else its
/// first `shown`, '...' and how long it was: 'xxxx...' (100000 characters).
std::string quoted(std::string_view text, std::size_t shown = 64);

} // namespace dqlcs::dsl
