#include "dqlcs/app/output/provenance.hpp"

#include "dqlcs/app/output/sha256.hpp"
#include "dqlcs/app/output/text.hpp"
#include "dqlcs/app/version.hpp"

#include <fmt/format.h>

#include <filesystem>

namespace dqlcs::app {

std::vector<std::pair<std::string, std::string>> include_hashes(const dsl::ScenarioModel& m) {
  namespace fs = std::filesystem;
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& inc : m.includes) // as its includer wrote it: the same from any working directory
    out.emplace_back(fs::path(inc.path).lexically_relative(fs::path(inc.from).parent_path()).generic_string(),
                     sha256_hex(inc.text));
  return out;
}

std::string summary_head_json(std::string_view format, const dsl::ScenarioModel& m) {
  return fmt::format("{{\n"
                     "  \"format\": \"{}\",\n"
                     "  \"tool\": {},\n"
                     "  \"scenario\": {},\n"
                     "  \"file\": {},\n"
                     "  \"sha256\": {},\n"
                     "  \"includes\": {},\n"
                     "  \"overrides\": {},\n",
                     format, json_string(kToolVersion), json_string(m.name), json_string(m.file),
                     json_string(sha256_hex(m.source)), includes_json(m), overrides_json(m.overrides));
}

std::string includes_json(const dsl::ScenarioModel& m) {
  std::string s;
  for (const auto& [path, hash] : include_hashes(m))
    s += fmt::format("{}{{\"file\": {}, \"sha256\": {}}}", s.empty() ? "" : ", ", json_string(path), json_string(hash));
  return "[" + s + "]";
}

std::string overrides_json(const std::vector<dsl::Override>& overrides) {
  std::string s;
  for (const auto& o : overrides) s += fmt::format("{}{}", s.empty() ? "" : ", ", json_string(o.key + "=" + o.value));
  return "[" + s + "]";
}

std::string command_line(int argc, const char* const* argv) {
  std::string s = "dqlcs";
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    bool plain = !a.empty();
    for (const char c : a)
      plain = plain &&
          ((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
           std::string_view("_./=,:+-").find(c) != std::string_view::npos);
    if (plain) {
      s += " " + std::string(a);
      continue;
    }
    std::string quoted = "'";
    for (const char c : a) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    s += " " + quoted + "'";
  }
  return s;
}

} // namespace dqlcs::app
