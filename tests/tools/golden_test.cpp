// Golden-output tests: whole output files, byte for byte, against tests/golden/.
// Regenerate on purpose only, with the reason in the commit message: tools/regen-golden.sh
#include "dqlcs/app/running/group.hpp"
#include "mini_json.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <set>

using namespace dqlcs;

namespace {
/// `name` is the scenario's file under scenarios/thesis/, or `folder/name` under scenarios/; its
/// golden folder is tests/golden/<name>. `stepped`: the world driven through its stepped path.
void check_golden(std::string name, std::uint64_t seed, bool stepped = false) {
  const std::string scenario = "scenarios/" + (name.find('/') == std::string::npos ? "thesis/" + name : name) + ".toml";
  name = name.substr(name.find('/') + 1);
  const auto m = test::shipped(scenario, seed);
  app::RunSettings s;
  // As tools/regen-golden.sh runs it, from the source folder: summary.json records the command.
  // A group's run (tests/golden/groups.txt) has no trajectory yet.
  s.trajectory = m.robots.empty();
  s.stepped = stepped;
  const app::Provenance how{"dqlcs run " + scenario + " --seed 7" + (s.trajectory ? " --trajectory" : "") +
                            " --quiet --out tests/golden/" + name};
  const auto files = m.robots.empty() ? app::output_files(m, app::run_scenario(m, s), false, how)
                                      : app::group_output_files(m, app::run_group(m), how);
  // The same set of files: a file the run no longer writes, or a new one, fails as a change does.
  std::set<std::string> produced, expected;
  for (const auto& f : files) produced.insert(f.first);
  for (const auto& e : std::filesystem::directory_iterator(std::string(DQLCS_SOURCE_DIR) + "/tests/golden/" + name))
    expected.insert(e.path().filename().string());
  INFO(name << ": the run's files and tests/golden/" << name << "'s differ");
  CHECK(produced == expected);
  for (const auto& [file, contents] : files) {
    const std::string golden = test::read_file(std::string(DQLCS_SOURCE_DIR) + "/tests/golden/" + name + "/" + file);
    INFO(name << "/" << file << " differs from its golden file; if on purpose, run tools/regen-golden.sh");
    REQUIRE_FALSE(golden.empty());
    CHECK(contents == golden);
  }
}
} // namespace

TEST_CASE("golden: approach goal at seed 7 matches tests/golden/approach_goal", "[golden]") {
  check_golden("approach_goal", 7);
}

TEST_CASE("golden: locate goal at seed 7 matches tests/golden/locate_goal", "[golden]") {
  check_golden("locate_goal", 7);
}

TEST_CASE("golden: monolithic at seed 7 matches tests/golden/monolithic", "[golden]") { check_golden("monolithic", 7); }

TEST_CASE("golden: holistic at seed 7 matches tests/golden/holistic", "[golden]") { check_golden("holistic", 7); }

TEST_CASE("golden: seek goal modular at seed 7 matches tests/golden/seek_goal_modular", "[golden]") {
  check_golden("seek_goal_modular", 7);
}

TEST_CASE("golden: the bucket brigade's approach goal at seed 7 matches tests/golden/bba_approach_goal", "[golden]") {
  check_golden("examples/bba_approach_goal", 7);
}

TEST_CASE("golden: the bucket brigade's locate goal at seed 7 matches tests/golden/bba_locate_goal", "[golden]") {
  check_golden("examples/bba_locate_goal", 7);
}

TEST_CASE("golden: the bucket brigade's monolithic docking at seed 7 matches tests/golden/bba_monolithic", "[golden]") {
  check_golden("examples/bba_monolithic", 7);
}

TEST_CASE("golden: the bucket brigade with the triggered chaining operator at seed 7 matches tests/golden/bba_chaining",
          "[golden]") {
  check_golden("examples/bba_chaining", 7);
}

TEST_CASE("golden: the QLCS with covering and the genetic algorithm on all 21 sensor bits at seed 7 matches "
          "tests/golden/full_sensors_ga",
          "[golden]") {
  check_golden("examples/full_sensors_ga", 7);
}

TEST_CASE("golden: XCS's approach goal at seed 7 matches tests/golden/xcs_approach_goal", "[golden]") {
  check_golden("examples/xcs_approach_goal", 7);
}

TEST_CASE("golden: three robots sharing classifiers at seed 7 match tests/golden/gaff_three_robots", "[golden]") {
  check_golden("examples/gaff_three_robots", 7);
}

TEST_CASE("golden: three robots, one down for a span, at seed 7 match tests/golden/gaff_breakdown", "[golden]") {
  check_golden("examples/gaff_breakdown", 7);
}

TEST_CASE("golden: three bucket-brigade robots sharing classifiers at seed 7 match tests/golden/gaff_bba", "[golden]") {
  check_golden("examples/gaff_bba", 7);
}

TEST_CASE("golden: the world stepped as an outside learner steps it writes the callback path's files", "[golden]") {
  check_golden("approach_goal", 7, true);
  check_golden("seek_goal_modular", 7, true); // three modules, three sessions
  check_golden("examples/bba_chaining", 7, true);
  check_golden("examples/full_sensors_ga", 7, true); // E-stops, covering, the genetic step
  check_golden("examples/xcs_approach_goal", 7, true);
}

TEST_CASE("golden: every group scenario of tests/golden/groups.txt has a golden test", "[golden]") {
  CHECK(test::read_file(std::string(DQLCS_SOURCE_DIR) + "/tests/golden/groups.txt") ==
        "examples/gaff_three_robots\nexamples/gaff_breakdown\nexamples/gaff_bba\n");
}

TEST_CASE("golden: every scenario of tests/golden/scenarios.txt has a golden test", "[golden]") {
  const std::string list = test::read_file(std::string(DQLCS_SOURCE_DIR) + "/tests/golden/scenarios.txt");
  CHECK(list ==
        "thesis/approach_goal\nthesis/locate_goal\nthesis/monolithic\nthesis/holistic\nthesis/seek_goal_modular\n"
        "examples/bba_approach_goal\nexamples/bba_locate_goal\nexamples/bba_monolithic\nexamples/bba_chaining\n"
        "examples/full_sensors_ga\nexamples/xcs_approach_goal\n");
}

namespace {

/// A bucket brigade's books in a golden summary.json's economy: the strength at the end is the
/// start, plus payoff, minus taxes and what was paid for detector messages, plus births, minus
/// deaths, plus what sharing brought in.
void check_books(const test::Json& economy) {
  const double books = economy.at("strength_start").num() + economy.at("payoff").num() - economy.at("taxes").num() -
      economy.at("paid_for_detector_messages").num() + economy.at("born").num() - economy.at("died").num() +
      economy.at("shared").num();
  CHECK(economy.at("strength_end").num() == Approx(books).epsilon(1e-9));
}

test::Json golden_summary(const std::string& name) {
  return test::JsonParser(test::read_file(std::string(DQLCS_SOURCE_DIR) + "/tests/golden/" + name + "/summary.json"))
      .parse();
}

} // namespace

TEST_CASE("golden: a robot alone's bucket brigade shares nothing, and its books balance", "[golden]") {
  for (const char* name : {"bba_approach_goal", "bba_locate_goal", "bba_monolithic", "bba_chaining"}) {
    INFO(name);
    const test::Json doc = golden_summary(name); // held: a range-for would not keep the temporary alive
    for (const auto& module : doc.at("modules").array()) {
      const auto& economy = module.at("economy");
      CHECK(economy.at("shared").num() == 0.0);
      check_books(economy);
    }
  }
}

TEST_CASE("golden: each robot of the bucket brigade's group took strength by sharing, and its books balance",
          "[golden]") {
  const test::Json doc = golden_summary("gaff_bba");
  const auto& robots = doc.at("robots").array();
  REQUIRE(robots.size() == 3);
  for (const auto& robot : robots) {
    INFO(robot.at("name").str());
    CHECK(robot.at("trials").num() == 100);
    CHECK(robot.at("sharing").at("merged").num() > 0);
    CHECK(robot.at("sharing").at("unmatched").num() == 0);
    const auto& economy = robot.at("modules").array().at(0).at("economy");
    CHECK(economy.at("shared").num() > 0.0); // replace_if_better only raises strengths
    check_books(economy);
  }
  // The learning curve draws each robot's cycles and running mean, named in its legend.
  const std::string svg = test::read_file(std::string(DQLCS_SOURCE_DIR) + "/tests/golden/gaff_bba/learning-curve.svg");
  for (const char* r : {">a: cycles a trial<", ">b: mean of last 10<", ">c: mean of last 10<"})
    CHECK(svg.find(r) != std::string::npos);
}
