// The combiner's aliasing probe: what its conditions stood for in the final session.
#include "dqlcs/app/measure/aliasing.hpp"

#include "test_support.hpp"

#include <catch2/catch.hpp>

using namespace dqlcs;

TEST_CASE("aliasing: only a driver that reads modules gets the probe", "[tools]") {
  CHECK(app::aliasing_probe(test::shipped("scenarios/thesis/monolithic.toml", 1), 20).names.empty());
  const auto m = test::shipped("scenarios/thesis/seek_goal_modular.toml", 1);
  auto names = app::kAliasingColumns;
  names.insert(names.end(), app::kExpertColumns.begin(), app::kExpertColumns.end());
  CHECK(app::aliasing_probe(m, 20).names == names); // its [expert] adds two columns
  auto without = m;
  without.expert.clear();
  CHECK(app::aliasing_probe(without, 20).names == app::kAliasingColumns);
}

TEST_CASE("aliasing: a late decision counts as aliased when its condition stood for two raw states", "[tools]") {
  auto m = test::shipped("scenarios/thesis/seek_goal_modular.toml", 1);
  m.expert.clear();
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

TEST_CASE("aliasing: with an expert, a condition conflicts when two of its raw states share no allowed action",
          "[tools]") {
  const auto m = test::shipped("scenarios/thesis/seek_goal_modular.toml", 1);
  REQUIRE(m.expert.size() == 3); // left only: CCW; right only: CW; else anything
  const auto& combiner_def = m.arch.modules[m.expert_module];
  REQUIRE(combiner_def.name == "combiner");
  const auto action = [&](const std::string& label) {
    for (std::uint32_t a = 0; a < 16; ++a)
      if (combiner_def.actions->label(a) == label) return bit_string(a, 4);
    FAIL("no action " << label);
    return std::string();
  };
  const std::string ccw = action("turn CCW fast, forward fast"), cw = action("turn CW slow, stay still");
  const auto [first, last] = m.plan.span(2);
  auto probe = app::aliasing_probe(m, 20).make();
  const std::string combiner = "combiner";
  const auto update = [&](std::uint32_t trial, const std::string& condition, const std::string& sensors,
                          const std::string& act) {
    UpdateRecord r;
    r.trial = trial;
    r.module = &combiner;
    r.condition = condition;
    r.sensors = sensors; // middle.range (3 bits), then left, middle, right Goal #2
    r.action = act;
    probe->on_update(r);
  };
  update(first, "0001", "011001", cw);     // early: 0001 stands for right-only...
  update(last - 5, "0001", "011100", ccw); // ...and left-only: conflicted; CCW agrees
  update(last - 4, "0001", "011001", ccw); // conflicted; CCW at right-only disagrees
  update(last - 3, "0010", "010010", cw);  // 0010: centred at ranges 2 and 1, anything goes
  update(last - 2, "0010", "001010", ccw); // merged but not conflicted
  update(last - 1, "0011", "101001", cw);  // alone; agrees
  const auto v = probe->values(m, app::RunResult{});
  REQUIRE(v.size() == 5);
  CHECK(v[0] == Approx(4.0 / 5.0)); // aliased_decisions: 0001 twice, 0010 twice
  CHECK(v[3] == Approx(2.0 / 5.0)); // conflicted_decisions: 0001 twice
  CHECK(v[4] == Approx(4.0 / 5.0)); // expert_agreement: all but CCW at right-only
}
