#include "dqlcs/app/output/json.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace dqlcs::app {
namespace {

/// A scalar's text: nlohmann's escaping and number spelling. Bytes that are not UTF-8 (a command
/// line may hold them) become U+FFFD rather than an exception.
std::string scalar(const Json& j) { return j.dump(-1, ' ', false, Json::error_handler_t::replace); }

/// `open`: this container one member a line whatever its depth (a top-level member named in
/// json_text's `open_members`).
void write(std::string& out, const Json& j, int depth, int open_levels,
           std::initializer_list<std::string_view> open_members, bool open = false) {
  if (!j.is_structured()) {
    out += scalar(j);
    return;
  }
  const bool object = j.is_object();
  if (j.empty()) {
    out += object ? "{}" : "[]";
    return;
  }
  open = open || depth < open_levels;
  out += object ? '{' : '[';
  bool first = true;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!first) out += open ? "," : ", ";
    first = false;
    if (open) out += '\n' + std::string(2 * static_cast<std::size_t>(depth + 1), ' ');
    const bool named = object && depth == 0 &&
        std::find(open_members.begin(), open_members.end(), std::string_view(it.key())) != open_members.end();
    if (object) out += scalar(Json(it.key())) + ": ";
    write(out, *it, depth + 1, open_levels, open_members, named);
  }
  if (open) out += '\n' + std::string(2 * static_cast<std::size_t>(depth), ' ');
  out += object ? '}' : ']';
}

} // namespace

Json json_number(double v) {
  if (!std::isfinite(v)) return nullptr;
  // Integral values within the exact range of a double print as integers (fmt's "{}" did too).
  if (v == std::trunc(v) && std::fabs(v) < 9.0e15) return static_cast<std::int64_t>(v);
  return v;
}

Json json_seconds(SimTime t) { return json_number(static_cast<double>(t.ns()) / 1e9); }

std::string json_text(const Json& j, int open_levels, std::initializer_list<std::string_view> open_members) {
  std::string out;
  write(out, j, 0, open_levels, open_members);
  return out + '\n';
}

} // namespace dqlcs::app
