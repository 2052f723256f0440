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
  CHECK(r.errors.front().message.find("cannot open the included file") != std::string::npos);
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
