#include "dqlcs/core/monolithic_agent.hpp"

#include <catch2/catch.hpp>

#include <vector>

using namespace dqlcs;

namespace {
Percept range_percept(std::uint8_t range) {
  Percept p;
  p.group_count = 1;
  p.groups[0].range = range;
  return p;
}

struct Log final : UpdateObserver {
  void on_update(const UpdateRecord& r) override { rows.push_back(r); }
  std::vector<UpdateRecord> rows;
};

MonolithicAgent approach_agent(std::uint32_t max_cycles, Log* log) {
  TaskSpec t;
  t.inputs = InputMap{{{0, SensorKind::range}}, 3};
  t.actions.translation = ActionTable{Axis::translation, {{"fwd", {Axis::translation, true, 100}}, {"back", {Axis::translation, false, 100}}}};
  t.costs.terms = {{"range", {0, SensorKind::range}, PenaltyTerm::Kind::per_unit, 10.0, 0}};
  t.costs.estop_cost = 1000.0;
  t.goal.clauses = {{{0, SensorKind::range}, 1, 1}};
  t.max_cycles = max_cycles;
  Qlcs q("approach", RuleBase::enumerate_all(3, 1, 0.0), QlcsParams{0.5, 0.9, 0.0, 0.0, true}, RngStream(1, "x"));
  return MonolithicAgent(t, std::move(q), log);
}
} // namespace

TEST_CASE("agent: the stall counter grows while the decoded state repeats and resets on a change (§5.3.5)", "[core]") {
  MonolithicAgent a = approach_agent(50, nullptr);
  a.begin_trial({1, 0});
  std::vector<std::uint32_t> counters;
  for (const int r : {5, 5, 5, 4, 4, 5})
    counters.push_back(a.on_percept(range_percept(static_cast<std::uint8_t>(r))).stall_counter);
  CHECK(counters == std::vector<std::uint32_t>{0, 1, 2, 0, 1, 0});
  a.begin_trial({2, 0});
  CHECK(a.on_percept(range_percept(5)).stall_counter == 0);
}

TEST_CASE("agent: each percept credits the previous action with the cost of the state it led to", "[core]") {
  Log log;
  MonolithicAgent a = approach_agent(50, &log);
  a.begin_trial({1, 0});
  CHECK(a.on_percept(range_percept(3)).kind == Decision::Kind::act);
  CHECK(log.rows.empty());
  CHECK(a.on_percept(range_percept(2)).kind == Decision::Kind::act);
  REQUIRE(log.rows.size() == 1);
  CHECK(log.rows[0].condition == "011");
  CHECK(log.rows[0].cost == 20.0);
  CHECK(log.rows[0].next_condition == "010");
  CHECK_FALSE(log.rows[0].terminal);
  const Decision d = a.on_percept(range_percept(1));
  CHECK(d.kind == Decision::Kind::goal);
  REQUIRE(log.rows.size() == 2);
  CHECK(log.rows[1].terminal);
  CHECK(log.rows[1].q_after == 0.5 * 10.0);
  CHECK(a.cycles() == 2);
  CHECK(a.trial_cost() == 30.0);
}

TEST_CASE("agent: after max_cycles actions the next percept ends the trial as a timeout", "[core]") {
  Log log;
  MonolithicAgent a = approach_agent(3, &log);
  a.begin_trial({1, 0});
  for (int i = 0; i < 3; ++i) CHECK(a.on_percept(range_percept(6)).kind == Decision::Kind::act);
  CHECK(a.on_percept(range_percept(6)).kind == Decision::Kind::timeout);
  CHECK(a.cycles() == 3);
  CHECK(log.rows.size() == 3);
  CHECK_FALSE(log.rows.back().terminal); // a timeout is not a goal: V(next) still counts
}

TEST_CASE("agent: an E-stop credits the last action with the E-stop cost - terminally", "[core]") {
  Log log;
  MonolithicAgent a = approach_agent(50, &log);
  a.begin_trial({1, 0});
  a.on_percept(range_percept(2));
  a.on_estop();
  REQUIRE(log.rows.size() == 1);
  CHECK(log.rows[0].cost == 1000.0);
  CHECK(log.rows[0].terminal);
  CHECK(log.rows[0].next_condition.empty());
  CHECK(log.rows[0].q_after == 500.0);
}
