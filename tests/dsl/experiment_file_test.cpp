// Experiment files (dsl/experiment_file.hpp): arms, claims and their references, read strictly.
#include "dqlcs/dsl/experiment_file.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace dqlcs;

namespace {

const char* const kTwoArms = R"(
[experiment]
name = "alpha"
seeds = "1-20"

[[arm]]
label = "fast"
scenario = "approach.toml"
set = ["learner.alpha=0.9"]

[[arm]]
label = "slow"
scenario = "approach.toml"
)";

/// The first error of `text` (kTwoArms and more) is at line:col and says `words`.
void experiment_should_fail(const std::string& text, std::uint32_t line, std::uint32_t col, const std::string& words) {
  const auto r = dsl::parse_experiment_file(text, "x.toml");
  REQUIRE_FALSE(r.ok());
  REQUIRE_FALSE(r.errors.empty());
  const dsl::Diagnostic& e = r.errors.front();
  INFO(e.to_string());
  CHECK(e.loc.line == line);
  CHECK(e.loc.column == col);
  CHECK(e.message.find(words) != std::string::npos);
  CHECK(e.to_string().rfind("x.toml:" + std::to_string(line) + ":" + std::to_string(col) + ": error: ", 0) == 0);
}

} // namespace

TEST_CASE("experiment file: arms and claims are read with their overrides and tests", "[dsl]") {
  const std::string text = std::string(kTwoArms) + R"(
[[claim]]
id = "fast_wins"
metric = "last20"
arm = "fast"
test = "lower"
than = "slow"
p = 0.01

[[claim]]
id = "near_six"
metric = "last20"
arm = "fast"
test = "about"
value = 6
tolerance = 0.5
reason = "the expert takes 5-6 cycles"
)";
  const auto r = dsl::parse_experiment_file(text, "x.toml");
  INFO((r.errors.empty() ? "" : r.errors.front().to_string()));
  REQUIRE(r.ok());
  const auto& x = *r.value;
  CHECK(x.name.value == "alpha");
  CHECK(x.seeds.value == "1-20");
  REQUIRE(x.arms.size() == 2);
  REQUIRE(x.arms[0].sets.size() == 1);
  CHECK(x.arms[0].sets[0].value.key == "learner.alpha");
  CHECK(x.arms[0].sets[0].value.value == "0.9");
  REQUIRE(x.claims.size() == 2);
  CHECK(x.claims[0].test.value == dsl::ClaimTest::lower);
  CHECK(x.claims[0].p_level == 0.01);
  CHECK(x.claims[1].test.value == dsl::ClaimTest::about);
  CHECK(x.claims[1].tolerance == 0.5);
  CHECK(x.claims[1].id.loc.line == 24);
}

TEST_CASE("experiment file: a claim naming no arm is located at the name, with the nearest", "[dsl]") {
  experiment_should_fail(std::string(kTwoArms) +
                             "[[claim]]\nid = \"c\"\nmetric = \"last20\"\narm = \"fats\"\n"
                             "test = \"at_most\"\nvalue = 7\n",
                         17, 7, "no arm is labelled \"fats\"; did you mean 'fast'?");
}

TEST_CASE("experiment file: an unknown key, a repeated label, a label that is no folder name", "[dsl]") {
  experiment_should_fail(std::string(kTwoArms) + "colour = \"red\"\n", 14, 1, "unknown key 'colour' in [arm[2]]");
  experiment_should_fail(
      R"([experiment]
name = "x"
[[arm]]
label = "a"
scenario = "s.toml"
[[arm]]
label = "a"
scenario = "s.toml"
)",
      7, 9, "two arms are named \"a\"");
  experiment_should_fail("[experiment]\nname = \"x\"\n[[arm]]\nlabel = \"a/b\"\nscenario = \"s.toml\"\n", 4, 9,
                         "must be 1-64 letters, digits"); // A hidden folder (data/.hidden) and a label read as an
                                                          // option are refused, and the message
  // says what is allowed (#50).
  for (const char* bad : {".hidden", "-x", ".", ".."}) {
    INFO(bad);
    experiment_should_fail(std::string("[experiment]\nname = \"x\"\n[[arm]]\nlabel = \"") + bad +
                               "\"\nscenario = \"s.toml\"\n",
                           4, 9, "not starting with '.' or '-'");
  }
}

TEST_CASE("experiment file: a test's missing and foreign keys are named as such", "[dsl]") {
  const std::string head = std::string(kTwoArms) + "[[claim]]\nid = \"c\"\nmetric = \"last20\"\narm = \"fast\"\n";
  experiment_should_fail(head + "test = \"lower\"\n", 14, 1, "missing required key 'than'");
  experiment_should_fail(head + "test = \"at_least\"\nvalue = 1\nthan = \"slow\"\n", 20, 1,
                         "claim[1].than is not read by test = \"at_least\"");
  experiment_should_fail(head + "test = \"about\"\nvalue = 1\nreason = \"r\"\n", 20, 1,
                         "claim[1].reason is not read by test = \"about\" without a tolerance");
  experiment_should_fail(head + "test = \"lower\"\nthan = \"fast\"\n", 19, 8, "compares arm \"fast\" with itself");
  experiment_should_fail(head + "test = \"less\"\n", 18, 8, "must be \"lower\", \"higher\"");
}

TEST_CASE("experiment file: only a file with an [experiment] table is one", "[dsl]") {
  CHECK(dsl::is_experiment_file(kTwoArms));
  CHECK_FALSE(dsl::is_experiment_file("[scenario]\nname = \"s\"\n"));
  CHECK_FALSE(dsl::is_experiment_file("[[[ not toml"));
}

TEST_CASE("experiment file: given where a scenario is wanted, it is named for what it is", "[dsl]") {
  const auto r = dsl::load_scenario(kTwoArms, "x.toml");
  REQUIRE(r.errors.size() == 1);
  CHECK(r.errors[0].to_string().rfind("x.toml:2:1: error: this is an experiment file ([experiment]), not a "
                                      "scenario: `dqlcs report x.toml` runs it",
                                      0) == 0);
}

TEST_CASE("experiment file: judge = \"chapter6\" takes no claims of the file, and its tables only with it", "[dsl]") {
  const std::string judged = std::string(kTwoArms).replace(std::string(kTwoArms).find("seeds"), 0,
                                                           "judge = \"chapter6\"\nthesis_tables = \"t.csv\"\n");
  CHECK(dsl::parse_experiment_file(judged, "x.toml").ok());
  experiment_should_fail(judged +
                             "[[claim]]\nid = \"c\"\nmetric = \"last20\"\narm = \"fast\"\ntest = \"at_most\"\n"
                             "value = 1\n",
                         17, 6, "judges chapter 6's claims in code");
  experiment_should_fail(
      std::string(kTwoArms).replace(std::string(kTwoArms).find("seeds"), 0, "thesis_tables = \"t.csv\"\n"), 4, 1,
      "experiment.thesis_tables is read with judge = \"chapter6\" only");
}

TEST_CASE("experiment file: replication seeds and the family's correction are read, the correction holm unless "
          "declared",
          "[dsl]") {
  auto r = dsl::parse_experiment_file(kTwoArms, "x.toml");
  REQUIRE(r.ok());
  CHECK(r.value->correction.value == "holm");
  CHECK(r.value->replication_seeds.value.empty());
  std::string text = kTwoArms;
  text.replace(text.find("seeds = \"1-20\""), 14,
               "seeds = \"1-20\"\nreplication_seeds = \"101-120\"\ncorrection = \"none\"");
  r = dsl::parse_experiment_file(text, "x.toml");
  REQUIRE(r.ok());
  CHECK(r.value->replication_seeds.value == "101-120");
  CHECK(r.value->replication_seeds.loc.line == 5);
  CHECK(r.value->correction.value == "none");
  text.replace(text.find("\"none\""), 6, "\"bonferroni\"");
  experiment_should_fail(text, 6, 14, "experiment.correction must be \"holm\" or \"none\", not \"bonferroni\"");
}
