#include "dqlcs/core/dqlcs.hpp"
#include "dqlcs/core/task.hpp"

#include <catch2/catch.hpp>

using namespace dqlcs;

namespace {
Percept three_groups(GroupReading l, GroupReading m, GroupReading r) {
  Percept p;
  p.group_count = 3;
  p.groups[0] = l;
  p.groups[1] = m;
  p.groups[2] = r;
  return p;
}
} // namespace

namespace {
/// An architecture of one module reading `sensors`, ranges `range_bits` wide.
Architecture reading(std::vector<SensorRef> sensors, std::uint8_t range_bits) {
  ModuleDef m;
  m.name = "m";
  m.range_bits = range_bits;
  for (const auto s : sensors) m.inputs.push_back(ModuleInput{false, s, 0});
  Architecture a;
  a.modules.push_back(m);
  return a;
}
} // namespace

TEST_CASE("task: inputs concatenate in the order chosen - ranges at range_bits (§5.3.2)", "[core]") {
  const Percept p = three_groups({2, false, true, false}, {5, false, false, false}, {7, false, true, true});
  const std::vector<std::uint32_t> none;
  const auto goals = reading({{0, SensorKind::goal2}, {1, SensorKind::goal2}, {2, SensorKind::goal2}}, 3);
  CHECK(goals.condition_bits(0) == 3);
  CHECK(goals.encode(0, p, none) == 0b101);
  const auto mono =
      reading({{0, SensorKind::goal2}, {1, SensorKind::goal2}, {2, SensorKind::goal2}, {1, SensorKind::range}}, 3);
  CHECK(mono.condition_bits(0) == 6);
  CHECK(mono.encode(0, p, none) == 0b101'101);
  const auto obstacle_first = reading({{2, SensorKind::obstacle}, {0, SensorKind::range}}, 4);
  CHECK(obstacle_first.encode(0, p, none) == 0b1'0010);
}

TEST_CASE("task: Table 6.1 penalties on the state an action led to", "[core]") {
  CostModel c;
  c.terms = {
      {"range", {1, SensorKind::range}, PenaltyTerm::Kind::per_unit, 10.0, 0, {0}},
      {"left", {0, SensorKind::goal2}, PenaltyTerm::Kind::when_equal, 12.5, 0, {1}},
      {"middle", {1, SensorKind::goal2}, PenaltyTerm::Kind::when_equal, 50.0, 0, {1}},
      {"right", {2, SensorKind::goal2}, PenaltyTerm::Kind::when_equal, 12.5, 0, {1}},
  };
  CHECK(c.cost(three_groups({0, false, false, false}, {3, false, false, false}, {0, false, false, false})) == 30 + 75);
  CHECK(c.cost(three_groups({0, false, false, false}, {1, false, true, false}, {0, false, false, false})) == 10 + 25);
  CHECK(c.cost(three_groups({0, false, true, false}, {1, false, true, false}, {0, false, true, false})) == 10);
  // Reward vector: each module is charged the terms routed to it.
  const Percept far = three_groups({0, false, false, false}, {3, false, true, false}, {0, false, false, false});
  CHECK(c.cost_for(far, 0) == 30);
  CHECK(c.cost_for(far, 1) == 25);
  CHECK(c.cost_for(far, 2) == 0);
}

TEST_CASE("task: the goal is a conjunction of sensor ranges", "[core]") {
  GoalTest g{{{{1, SensorKind::goal2}, 1, 1}, {{1, SensorKind::range}, 1, 1}}};
  CHECK(g.reached(three_groups({}, {1, false, true, false}, {})));
  CHECK_FALSE(g.reached(three_groups({}, {2, false, true, false}, {})));
  CHECK_FALSE(g.reached(three_groups({}, {1, false, false, false}, {})));
  CHECK_FALSE(GoalTest{}.reached(three_groups({}, {}, {})));
}

TEST_CASE("task: an action string is the rotation index then the translation index (§6.1)", "[core]") {
  ActionCodec codec;
  codec.rotation = ActionTable{Axis::rotation,
                               {{"CW fast", {Axis::rotation, true, 0x28}},
                                {"CW slow", {Axis::rotation, true, 0x14}},
                                {"CCW fast", {Axis::rotation, false, 0x28}},
                                {"CCW slow", {Axis::rotation, false, 0x14}}}};
  codec.translation = ActionTable{Axis::translation,
                                  {{"fwd fast", {Axis::translation, true, 0xDC}},
                                   {"fwd slow", {Axis::translation, true, 0x1E}},
                                   {"still", {Axis::translation, true, 0}},
                                   {"rev slow", {Axis::translation, false, 0x50}}}};
  CHECK(codec.bits() == 4);
  const RobotAction a = codec.decode(0b10'11);
  REQUIRE(a.count == 2);
  CHECK(a.commands[0] == MotorCommand{Axis::rotation, false, 0x28});
  CHECK(a.commands[1] == MotorCommand{Axis::translation, false, 0x50});
  CHECK(codec.label(0b01'00) == "CW slow, fwd fast");
}

TEST_CASE("task: field() reads each input back out of an encoded state", "[core]") {
  const auto m = reading({{0, SensorKind::goal2}, {1, SensorKind::range}, {2, SensorKind::obstacle}}, 3);
  const std::uint32_t state = 0b1'101'0;
  CHECK(m.field(0, state, 0) == 1);
  CHECK(m.field(0, state, 1) == 5);
  CHECK(m.field(0, state, 2) == 0);
}
