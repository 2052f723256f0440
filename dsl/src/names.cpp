#include "dqlcs/dsl/names.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace dqlcs::dsl {

bool is_file_name(std::string_view name) {
  return !name.empty() && name.size() <= 64 && name.front() != '.' && name.front() != '-' &&
      std::all_of(name.begin(), name.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
            c == '.';
      });
}

std::string quoted(std::string_view text, std::size_t shown) {
  if (text.size() <= shown) return fmt::format("'{}'", text);
  return fmt::format("'{}...' ({} characters)", text.substr(0, shown), text.size());
}

} // namespace dqlcs::dsl
