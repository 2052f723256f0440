#include "../scratch_dir.hpp"
#include "dqlcs/dsl/scenario.hpp"

#include <catch2/catch.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace dqlcs::dsl;
namespace fs = std::filesystem;

namespace {

std::string source(const std::string& relative) {
  std::ifstream in(std::string(DQLCS_SOURCE_DIR) + "/" + relative);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A scratch folder with the thesis's approach scenario at top/approach.toml and Curly at shared/.
struct Scratch {
  fs::path dir = dqlcs::test::scratch_dir("dqlcs-include-test");
  Scratch() {
    fs::remove_all(dir);
    fs::create_directories(dir / "top");
    fs::create_directories(dir / "shared");
    write("shared/curly.toml", source("scenarios/shared/curly.toml"));
  }
  ~Scratch() { fs::remove_all(dir); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  }
  std::string approach(const std::string& edit_from = "", const std::string& edit_to = "") const {
    std::string t = source("scenarios/thesis/approach_goal.toml");
    if (!edit_from.empty()) t.replace(t.find(edit_from), edit_from.size(), edit_to);
    return write("top/approach.toml", t);
  }
};

} // namespace

TEST_CASE("dsl include: a shared robot file is read relative to the including file", "[dsl]") {
  const Scratch s;
  const auto r = load_scenario_file(s.approach());
  for (const auto& e : r.errors) FAIL(e.to_string());
  REQUIRE(r.ok());
  CHECK(r.value->world.robot.groups.size() == 3);
  REQUIRE(r.value->includes.size() == 1);
  CHECK(r.value->includes[0].path == (s.dir / "shared/curly.toml").lexically_normal().string());
  CHECK(r.value->includes[0].at.line > 0);
}

TEST_CASE("dsl include: the including file's own keys win over the included file's", "[dsl]") {
  const Scratch s;
  const auto r = load_scenario_file(
      s.approach("[scenario]\n", "[robot]\nradius_m = 0.2\nsonar = { fov_deg = 25 }\n\n[scenario]\n"));
  for (const auto& e : r.errors) FAIL(e.to_string());
  REQUIRE(r.ok());
  CHECK(r.value->world.robot.radius_m == 0.2);
  CHECK(r.value->world.robot.groups[1].sonar.fov_rad == Approx(25.0 * 3.141592653589793 / 180.0));
  CHECK(r.value->world.robot.groups[1].sonar.range_bits == 3); // the rest of Curly's sonar is kept
}

TEST_CASE("dsl include: an error in an included file is located there, with the include chain", "[dsl]") {
  const Scratch s;
  std::string curly = source("scenarios/shared/curly.toml");
  curly.replace(curly.find("radius_m = 0.165"), 16, "radius_m = 0.165\nwheels = 3");
  s.write("shared/bad.toml", curly);
  s.write("shared/middle.toml", "include = \"bad.toml\"\n");
  const std::string top = s.approach("include = \"../shared/curly.toml\"", "include = \"../shared/middle.toml\"");
  const auto r = load_scenario_file(top);
  REQUIRE_FALSE(r.ok());
  const auto& e = r.errors.front();
  const std::string bad = (s.dir / "shared/bad.toml").string();
  const std::string middle = (s.dir / "shared/middle.toml").string();
  CHECK(e.file == bad);
  CHECK(e.message == "unknown key 'wheels' in [robot]");
  const auto line = [](const std::string& text, const std::string& needle) {
    return 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(text.find(needle)), '\n');
  };
  CHECK(e.loc.line == line(curly, "wheels"));
  CHECK(e.to_string() ==
        fmt::format("{}:{}:1: error: unknown key 'wheels' in [robot] (included from {}:1:11, included from "
                    "{}:{}:11)",
                    bad, line(curly, "wheels"), middle, top,
                    line(source("scenarios/thesis/approach_goal.toml"), "include =")));
}

TEST_CASE("dsl include: a missing file, a cycle and a wrong type are errors at the include", "[dsl]") {
  const Scratch s;
  auto r = load_scenario_file(s.approach("../shared/curly.toml", "../shared/nothing.toml"));
  REQUIRE_FALSE(r.ok());
  CHECK(r.errors.front().message.find("cannot be opened: No such file or directory") != std::string::npos);
  CHECK(r.errors.front().loc.line > 0);
  s.write("shared/a.toml", "include = \"b.toml\"\n");
  s.write("shared/b.toml", "include = \"a.toml\"\n");
  r = load_scenario_file(s.approach("../shared/curly.toml", "../shared/a.toml"));
  REQUIRE_FALSE(r.ok());
  CHECK(r.errors.front().message.find("includes itself") != std::string::npos);
  r = load_scenario_file(s.approach("include = \"../shared/curly.toml\"", "include = 3"));
  REQUIRE_FALSE(r.ok());
  CHECK(r.errors.front().message == "include must be a file name or an array of file names");
}

namespace {

/// The thesis's modular scenario at top/modular.toml and a file at top/variant.toml that
/// includes it with `patch` after.
std::string modular_variant(const Scratch& s, const std::string& patch) {
  s.write("top/modular.toml", source("scenarios/thesis/seek_goal_modular.toml"));
  return s.write("top/variant.toml", "include = \"modular.toml\"\n\n" + patch);
}

} // namespace

TEST_CASE("dsl include: files that include one another many times over are refused past 256 loads, once, with "
          "the chain",
          "[dsl]") {
  const Scratch s;
  // Six small files, each including the next four times: 4^6 = 4096 loads within the depth bound.
  for (int k = 0; k < 6; ++k) {
    const std::string next = fmt::format("\"l{}.toml\"", k + 1);
    s.write(fmt::format("shared/l{}.toml", k), fmt::format("include = [{0}, {0}, {0}, {0}]\n", next));
  }
  s.write("shared/l6.toml", "[robot]\n");
  const auto r = load_scenario_file(
      s.approach("include = \"../shared/curly.toml\"", "include = [\"../shared/curly.toml\", \"../shared/l0.toml\"]"));
  REQUIRE_FALSE(r.ok());
  REQUIRE(r.errors.size() == 1);
  const auto& e = r.errors.front();
  CHECK(e.message.find("the includes load more than 256 files") != std::string::npos);
  CHECK(e.message.find("l0.toml -> ") != std::string::npos); // the chain that led there
  CHECK(e.file.find("l") != std::string::npos);
  CHECK(e.loc.line == 1);
}

TEST_CASE("dsl include: a table named after an entry patches that entry of an included array of tables", "[dsl]") {
  const Scratch s;
  const auto r = load_scenario_file(modular_variant(s,
                                                    "[sessions.seek]\nfrozen_ties = \"unused\"\n\n"
                                                    "[modules.locate]\nmessage = \"action_and_condition\"\n"));
  for (const auto& e : r.errors) FAIL(e.to_string());
  REQUIRE(r.ok());
  const auto& m = *r.value;
  REQUIRE(m.plan.sessions.size() == 3); // patched, not replaced: every session is still there
  CHECK(m.plan.sessions[2].name == "seek");
  CHECK(m.learning[2].frozen_ties == dqlcs::TieBreak::unused_string);
  CHECK(m.plan.sessions[2].trials ==
        load_scenario_file((s.dir / "top/modular.toml").string()).value->plan.sessions[2].trials);
  REQUIRE(m.arch.modules.size() == 3);
  CHECK(m.arch.modules[1].name == "locate");
  CHECK(m.arch.modules[1].message == dqlcs::Message::action_and_condition);
  CHECK(m.arch.modules[0].message == dqlcs::Message::action);
  CHECK(m.arch.modules[1].params.alpha == 0.5); // the rest of the entry is kept
}

TEST_CASE("dsl include: patching an entry no included array has is an error at the table, naming those there",
          "[dsl]") {
  const Scratch s;
  const std::string file = modular_variant(s, "[sessions.seeek]\nfrozen_ties = \"unused\"\n");
  const auto r = load_scenario_file(file);
  REQUIRE_FALSE(r.ok());
  REQUIRE(r.errors.size() == 1);
  CHECK(r.errors[0].file == file);
  CHECK(r.errors[0].loc.line == 3);
  CHECK(r.errors[0].message ==
        "[sessions.seeek]: no included entry of [[sessions]] is named 'seeek' (there are 'approach', 'locate', "
        "'seek'); did you mean 'seek'?");
  const auto v = load_scenario_file(modular_variant(s, "sessions.seek = 3\n"));
  REQUIRE_FALSE(v.ok());
  CHECK(v.errors[0].message.find("write a table of keys to change, e.g. [sessions.seek]") != std::string::npos);
}
