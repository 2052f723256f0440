#pragma once
// A scratch folder of a test's own: under the system's temporary folder, named for the test and
// this process, so that two test runs on one machine (two checkouts, say) never share one.
#include <filesystem>
#include <string>
#include <string_view>
#include <unistd.h>

namespace dqlcs::test {

inline std::filesystem::path scratch_dir(std::string_view name) {
  return std::filesystem::temp_directory_path() / (std::string(name) + "-" + std::to_string(::getpid()));
}

} // namespace dqlcs::test
