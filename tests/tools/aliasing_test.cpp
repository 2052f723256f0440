// The combiner's aliasing probe: what its conditions stood for in the final session.
#include "app/aliasing.hpp"

#include "test_support.hpp"

#include <catch2/catch.hpp>

using namespace dqlcs;

TEST_CASE("aliasing: only a driver that reads modules gets the probe", "[tools]") {
  CHECK(app::aliasing_probe(test::shipped("scenarios/thesis/monolithic.toml", 1), 20).names.empty());
  const auto m = test::shipped("scenarios/thesis/seek_goal_modular.toml", 1);
  const auto spec = app::aliasing_probe(m, 20);
  CHECK(spec.names == app::kAliasingColumns);
}

TEST_CASE("aliasing: a late decision counts as aliased when its condition stood for two raw states", "[tools]") {
  const auto m = test::shipped("scenarios/thesis/seek_goal_modular.toml", 1);
  const auto [first, last] = m.plan.span(2); // the seek session, 80 trials: its last 20 are late
  auto probe = app::aliasing_probe(m, 20).make();
  const std::string combiner = "combiner", thinker = "approach";
  const auto update = [&](std::uint32_t trial, const std::string* module, const std::string& condition,
                          const std::string& sensors) {
    UpdateRecord r;
    r.trial = trial;
    r.module = module;
    r.condition = condition;
    r.sensors = sensors;
    probe->on_update(r);
  };
  update(first - 1, &combiner, "0000", "zzz"); // before the final session: not counted
  update(first, &combiner, "0001", "aaa");     // early: 0001 stands for aaa and bbb
  update(first + 1, &combiner, "0001", "bbb");
  update(last - 5, &combiner, "0001", "aaa"); // late, aliased
  update(last - 4, &combiner, "0010", "ccc"); // late, 0010 stands for ccc alone
  update(last - 3, &combiner, "0010", "ccc");
  update(last - 2, &thinker, "0001", "ddd");  // another module: not counted
  update(last - 1, &combiner, "0011", "ddd"); // late, alone
  const auto v = probe->values(m, app::RunResult{});
  REQUIRE(v.size() == 3);
  CHECK(v[0] == Approx(1.0 / 4.0)); // aliased_decisions
  CHECK(v[1] == 4.0);               // raw_states: aaa bbb ccc ddd
  CHECK(v[2] == 3.0);               // conditions: 0001 0010 0011
}
