#pragma once
// Reading the files a user names (scenarios, includes, rule files, checkpoints): only regular
// files, and only up to a documented size, so a directory, a FIFO, /dev/zero or a runaway file
// gives a clear error instead of a hang or an exhausted memory.
#include <cstdint>
#include <optional>
#include <string>

namespace dqlcs::dsl {

inline constexpr std::uintmax_t kMiB = 1024 * 1024;
inline constexpr std::uintmax_t kMaxScenarioBytes = 16 * kMiB; ///< a scenario file or an include
inline constexpr std::uintmax_t kMaxRulesBytes = 1024 * kMiB;  ///< a rules file (--load-rules, `rules`) or a checkpoint

/// The bytes of `path`, or nullopt with `error` saying why not ("is a directory, not a file",
/// "is not a regular file (a FIFO, device or socket)", "is 20 MiB; at most 16 MiB are read",
/// "cannot be opened: No such file or directory").
std::optional<std::string> read_text_file(const std::string& path, std::uintmax_t limit, std::string& error);

} // namespace dqlcs::dsl
