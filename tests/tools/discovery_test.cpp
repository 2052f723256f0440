// Rule discovery for the QLCS on the robot (§3.7, ours): a bounded list, '#' covering and the
// genetic step, on scenarios/examples/full_sensors_ga.toml (21 condition bits).
#include "dqlcs/app/running/rule_file.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

using namespace dqlcs;

TEST_CASE("discovery: all 21 sensor bits would be 33 554 432 rules, which check refuses", "[tools]") {
  const auto r =
      dsl::load_scenario_file(std::string(DQLCS_SOURCE_DIR) + "/scenarios/examples/full_sensors_ga.toml",
                              {{"learner.rules", "all"}, {"learner.ga_period", "0"}, {"learner.capacity", "0"}});
  REQUIRE_FALSE(r.ok());
  CHECK(r.errors.front().message.find("would enumerate 33554432 classifiers") != std::string::npos);
}

TEST_CASE("discovery: the list never grows past its capacity, holds '#' conditions, and every classifier "
          "is unique",
          "[tools]") {
  auto m = test::shipped("scenarios/examples/full_sensors_ga.toml", 3, {{"learner.capacity", "400"}});
  m.plan.resize(60);
  const app::RunResult r = app::run_scenario(m, {});
  const RuleBase& rb = r.agent->learners()[0].rules();
  CHECK(rb.size() == 400); // full: 60 trials meet far more than 25 conditions of 16 actions
  std::set<std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>> seen;
  std::size_t general = 0;
  for (const Classifier& c : rb.rules()) {
    CHECK(seen.emplace(c.condition.care, c.condition.bits, c.action).second);
    general += c.condition.specificity() < 21;
    CHECK(std::isfinite(c.q));
    CHECK(c.q >= 0.0);
  }
  CHECK(general > 0);
  // A saved list loads back into the same module, '#' and all, though it is not every rule.
  const std::string saved = app::save_rules(m, *r.agent);
  const auto back = app::load_rules(saved, "r.rules", m);
  for (const auto& e : back.errors) FAIL(e.to_string());
  REQUIRE(back.ok());
  DqlcsAgent fresh = app::make_agent(m);
  app::install_rules(*back.value, fresh, true);
  CHECK(app::save_rules(m, fresh) == saved);
}

TEST_CASE("discovery: without the genetic step every condition has a classifier for each action; offspring "
          "bring conditions that have fewer",
          "[tools]") {
  // Covering gives a condition its classifiers together, one per missing action; on an
  // unbounded list nothing is replaced, so without the genetic step each condition has all 16.
  const auto partial_conditions = [](const RuleBase& rb) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> per_condition;
    for (const Classifier& c : rb.rules()) ++per_condition[{c.condition.care, c.condition.bits}];
    return std::count_if(per_condition.begin(), per_condition.end(), [](const auto& p) { return p.second < 16; });
  };
  auto plain = test::shipped("scenarios/examples/full_sensors_ga.toml", 4,
                             {{"learner.capacity", "0"}, {"learner.ga_period", "0"}});
  plain.plan.resize(20);
  const app::RunResult a = app::run_scenario(plain, {});
  CHECK(partial_conditions(a.agent->learners()[0].rules()) == 0);
  auto evolving = test::shipped("scenarios/examples/full_sensors_ga.toml", 4,
                                {{"learner.capacity", "100000"}, {"learner.ga_period", "5"}});
  evolving.plan.resize(20);
  const app::RunResult b = app::run_scenario(evolving, {});
  CHECK(partial_conditions(b.agent->learners()[0].rules()) > 0);
}
