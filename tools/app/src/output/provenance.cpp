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

Json summary_head_json(std::string_view format, const dsl::ScenarioModel& m) {
  Json j = Json::object();
  j["format"] = format;
  j["tool"] = kToolVersion;
  j["scenario"] = m.name;
  j["file"] = m.file;
  j["sha256"] = sha256_hex(m.source);
  j["includes"] = includes_json(m);
  j["overrides"] = overrides_json(m.overrides);
  return j;
}

Json includes_json(const dsl::ScenarioModel& m) {
  Json a = Json::array();
  for (const auto& [path, hash] : include_hashes(m)) a.push_back({{"file", path}, {"sha256", hash}});
  return a;
}

Json overrides_json(const std::vector<dsl::Override>& overrides) {
  Json a = Json::array();
  for (const auto& o : overrides) a.push_back(o.key + "=" + o.value);
  return a;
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
