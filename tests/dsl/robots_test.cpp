#include "scenario_support.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace dqlcs;
using namespace dqlcs::dsl;
using dqlcs::test::replace;
using dqlcs::test::scenario_should_fail;
using dqlcs::test::where;

namespace {

// A small valid group scenario: two robots, b starting 2 m above a; each error case changes one thing.
const std::string kGroup = R"(
[scenario]
name = "g"
seed = 5

[world]
beacons = [ { name = "goal", position_m = [3.0, 0.0] } ]

[robot]
[[robot.groups]]
name = "middle"

[actions]
translation = [
  { label = "fwd", command = "T+", velocity = "00DC" },
  { label = "back", command = "T-", velocity = "0050" },
]

[learner]
inputs = ["middle.range"]
actions = ["translation"]

[costs]
terms = [ { sensor = "middle.range", per_unit = 10.0 } ]

[goal]
all = [ { sensor = "middle.range", equals = 1 } ]

[trials]
count = 30
starts = [ { name = "west", trials = [1, 30], position_m = [0.0, 0.0], jitter_m = 0.1 } ]

[[robots]]
name = "a"

[[robots]]
name = "b"
starts = [ { name = "west", position_m = [0.0, 2.0], heading_deg = 90 } ]
beacon = { frequency = 1 }
down = { from_trial = 10, to_trial = 20 }
)";

/// kGroup with `lines` added to robot b's table.
std::string robot_b(const std::string& lines) { return replace(kGroup, "name = \"b\"\n", "name = \"b\"\n" + lines); }

/// kGroup with robot a alone, `lines` added to its table.
std::string robot_a_alone(const std::string& lines) {
  const std::string t = kGroup.substr(0, kGroup.find("[[robots]]\nname = \"b\""));
  return replace(t, "name = \"a\"\n", "name = \"a\"\n" + lines);
}

ScenarioModel compiled(const std::string& text) {
  const auto r = load_scenario(text, "s.toml");
  for (const auto& e : r.errors) FAIL(e.to_string());
  REQUIRE(r.ok());
  return *r.value;
}

} // namespace

TEST_CASE("dsl: a robot can be down for a span of the group's clock", "[dsl]") {
  const ScenarioModel m =
      compiled(replace(kGroup, "down = { from_trial = 10, to_trial = 20 }", "down = { from_s = 600, to_s = 1800.5 }"));
  const auto& b = m.robots[1];
  CHECK_FALSE(b.down);
  REQUIRE(b.down_time);
  CHECK(b.down_time->first == SimTime::from_ms(600000));
  CHECK(b.down_time->second == SimTime::from_ms(1800500));
  CHECK(b.up_at(SimTime::from_ms(599999)));
  CHECK_FALSE(b.up_at(SimTime::from_ms(600000)));
  CHECK_FALSE(b.up_at(SimTime::from_ms(1800499)));
  CHECK(b.up_at(SimTime::from_ms(1800500)));
}

TEST_CASE("dsl: [[robots]] compiles into members with their own starts, beacon and breakdown", "[dsl]") {
  const ScenarioModel m = compiled(kGroup);
  REQUIRE(m.robots.size() == 2);
  const RobotMember& a = m.robots[0];
  const RobotMember& b = m.robots[1];
  CHECK(a.name == "a");
  CHECK(a.starts[0].pose.position == m.world.starts[0].pose.position); // a keeps the scenario's start
  CHECK(b.starts[0].pose.position.y() == 2.0);
  CHECK(b.starts[0].pose.heading_rad == Approx(devices::deg(90)));
  CHECK(b.starts[0].jitter_m == 0.1); // no jitter given: the scenario's stands
  CHECK_FALSE(a.beacon_frequency);
  CHECK(b.beacon_frequency == 1);
  CHECK_FALSE(a.down);
  CHECK_FALSE(a.down_time);
  CHECK(b.up_in(9));
  CHECK_FALSE(b.up_in(10));
  CHECK_FALSE(b.up_in(20));
  CHECK(b.up_in(21));
  // The first member is seeded with the scenario's seed; the others by their names.
  CHECK(m.member_seed(0) == 5);
  CHECK(m.member_seed(1) == stream_seed(5, "robot.b"));
}

TEST_CASE("dsl: a group of one is the robot alone, at its own starts", "[dsl]") {
  std::string one = kGroup.substr(0, kGroup.find("[[robots]]"));
  one += "[[robots]]\nname = \"solo\"\nstarts = [ { name = \"west\", position_m = [0.5, 0.0] } ]\n";
  const ScenarioModel m = compiled(one);
  CHECK(m.robots.empty());
  CHECK(m.world.starts[0].pose.position.x() == 0.5);
  scenario_should_fail(one + "down = { from_trial = 2, to_trial = 3 }\n",
                       where(one + "down = { from_trial = 2, to_trial = 3 }\n", "down = {", 7),
                       "only robot: down needs others");
  scenario_should_fail(one + "down = { from_s = 2, to_s = 3 }\n",
                       where(one + "down = { from_s = 2, to_s = 3 }\n", "down = {", 7),
                       "only robot: down needs others");
}

TEST_CASE("dsl: [[robots]] errors are located", "[dsl]") {
  SECTION("two robots of one name") {
    const std::string t = replace(kGroup, "name = \"b\"", "name = \"a\"");
    scenario_should_fail(t, where(t, "name = \"a\"\nstarts", 7), "two robots are named 'a'");
  }
  SECTION("a start the scenario does not have") {
    const std::string t =
        replace(kGroup, "{ name = \"west\", position_m = [0.0, 2.0]", "{ name = \"east\", position_m = [0.0, 2.0]");
    scenario_should_fail(t, where(t, "{ name = \"east\""), "no start is named 'east' (the scenario's starts: 'west')");
  }
  SECTION("robots that could start within each other's E-stop clearance") {
    const std::string t = replace(kGroup, "position_m = [0.0, 2.0]", "position_m = [0.0, 0.6]");
    scenario_should_fail(t, where(t, "{ name = \"west\", position_m = [0.0, 0.6]"),
                         "robots 'b' and 'a' can start within each other's E-stop clearance at start 'west'");
  }
  SECTION("robots that would clash only in a shared arena, in separate ones") {
    const std::string t =
        replace(kGroup, "position_m = [0.0, 2.0]", "position_m = [0.0, 0.6]") + "\n[group]\narena = \"separate\"\n";
    const auto r = load_scenario(t, "s.toml");
    for (const auto& e : r.errors) FAIL(e.to_string());
    CHECK(r.ok());
  }
  SECTION("every robot down for every trial") {
    std::string t = replace(kGroup, "from_trial = 10, to_trial = 20", "from_trial = 1, to_trial = 30");
    t = replace(t, "name = \"a\"\n", "name = \"a\"\ndown = { from_trial = 1, to_trial = 30 }\n");
    scenario_should_fail(t, where(t, "[[robots]]\nname = \"b\""),
                         "every robot of the group is down for every one of its 30 trials");
  }
  SECTION("an unknown key under a robot, named by the robot's name, with what a robot may set") {
    const std::string t = robot_b("sensors = 3\n");
    scenario_should_fail(t, where(t, "sensors = 3"),
                         "unknown key 'sensors' in [robots.b]; a robot of [[robots]] sets its name, starts, beacon, "
                         "down and seed, and may give its own robot, actions, learner, modules");
  }
  SECTION("a robot's own learner that is not a table") {
    const std::string t = robot_b("learner = \"bba\"\n");
    scenario_should_fail(t, where(t, "\"bba\""), "robots.b.learner must be a table, not a string");
  }
  SECTION("an unknown key in a robot's own learner, at it, named under the robot") {
    const std::string t = robot_b("learner = { learner = \"bba\", bidd = 1 }\n");
    scenario_should_fail(t, where(t, "bidd"), "unknown key 'bidd' in [robots.b.learner]; did you mean 'bid'?");
  }
  SECTION("a robot's own seed, negative") {
    const std::string t = robot_b("seed = -1\n");
    scenario_should_fail(t, where(t, "-1"), "robots.b.seed = -1 is out of range");
  }
  SECTION("a seed of its own for the only robot") {
    const std::string t = robot_a_alone("seed = 3\n");
    scenario_should_fail(t, where(t, "3\n", 0), "robot 'a' is the only robot: its seed is the scenario's");
  }
  SECTION("a robot of its own whose body is bigger clashes where the scenario's robot would not") {
    const std::string t = robot_b("robot = { radius_m = 1.6 }\n");
    scenario_should_fail(t, where(t, "{ name = \"west\", position_m = [0.0, 2.0]"),
                         "robots 'b' and 'a' can start within each other's E-stop clearance at start 'west'");
  }
  SECTION("a value of the wrong type, at robots.<name>") {
    const std::string t = replace(kGroup, "down = { from_trial = 10, to_trial = 20 }", "down = 3");
    scenario_should_fail(t, where(t, "down = 3", 7), "robots.b.down must be a table, not an integer");
  }
  SECTION("down beyond the trials") {
    const std::string t = replace(kGroup, "to_trial = 20", "to_trial = 31");
    scenario_should_fail(t, where(t, "down = {", 7), "down up to trial 31, but the scenario has 30 trials");
  }
  SECTION("down ending before it begins") {
    const std::string t = replace(kGroup, "to_trial = 20", "to_trial = 9");
    scenario_should_fail(t, where(t, "down = {", 7), "to_trial (9) is before from_trial (10)");
  }
  SECTION("down for a span of simulated time that ends before it begins") {
    const std::string t =
        replace(kGroup, "down = { from_trial = 10, to_trial = 20 }", "down = { from_s = 600, to_s = 600 }");
    scenario_should_fail(t, where(t, "down = {", 7), "to_s (600) is not after from_s (600)");
  }
  SECTION("down for a span of trials and of time at once") {
    const std::string t = replace(kGroup, "down = { from_trial = 10, to_trial = 20 }",
                                  "down = { from_trial = 10, from_s = 1, to_s = 2 }");
    scenario_should_fail(t, where(t, "down = {", 7), "a span of trials (from_trial, to_trial) or of simulated time");
  }
  SECTION("down from a negative time") {
    const std::string t =
        replace(kGroup, "down = { from_trial = 10, to_trial = 20 }", "down = { from_s = -1, to_s = 2 }");
    scenario_should_fail(t, where(t, "-1"), "out of range");
  }
  SECTION("an unknown key") {
    const std::string t = replace(kGroup, "beacon = { frequency = 1 }", "beacon = { frequency = 1, colour = 2 }");
    scenario_should_fail(t, where(t, "colour"), "colour");
  }
  SECTION("a beacon frequency out of range") {
    const std::string t = replace(kGroup, "frequency = 1 }", "frequency = 16 }");
    scenario_should_fail(t, where(t, "16"), "out of range");
  }
}

TEST_CASE("dsl: a robot of [[robots]] may have its own learner, sensors, speeds, costs and seed", "[dsl]") {
  SECTION("a bucket-brigade robot beside a QLCS robot: the kind's parameters are its own, the inputs the scenario's") {
    const std::string t = robot_b("learner = { learner = \"bba\", bid = 0.05, goal_payoff = 900 }\n");
    const ScenarioModel m = compiled(replace(t, "[learner]\n", "[learner]\nalpha = 0.3\n"));
    REQUIRE(m.robots.size() == 2);
    CHECK(m.robots[0].own == nullptr);
    REQUIRE(m.robots[1].own != nullptr);
    CHECK(&m.member(0) == &m);
    const ScenarioModel& b = m.member(1);
    CHECK(m.arch.modules[0].learner == LearnerKind::qlcs);
    CHECK(m.arch.modules[0].params.alpha == 0.3);
    REQUIRE(b.arch.modules.size() == 1);
    CHECK(b.arch.modules[0].learner == LearnerKind::bba);
    CHECK(b.arch.modules[0].bba.economy.bid == 0.05);
    CHECK(b.arch.modules[0].bba.goal_payoff == 900);
    CHECK(b.info[0].input_names == m.info[0].input_names); // inherited
    CHECK(b.warnings.empty());                             // alpha was the scenario's kind's: not carried over
    CHECK(b.plan.trials() == m.plan.trials());
  }
  SECTION("sensors and speeds of its own, merged key by key over the scenario's") {
    const std::string t =
        robot_b("robot = { radius_m = 0.2 }\n"
                "actions = { translation = [ { label = \"fwd\", command = \"T+\", velocity = \"0030\" }, "
                "{ label = \"back\", command = \"T-\", velocity = \"0010\" } ] }\n");
    const ScenarioModel m = compiled(t);
    const ScenarioModel& b = m.member(1);
    CHECK(b.world.robot.radius_m == 0.2);
    CHECK(m.world.robot.radius_m != 0.2);
    CHECK(b.world.robot.groups.size() == m.world.robot.groups.size()); // its groups inherited
    CHECK(b.arch.modules[0].actions->translation->entries[0].command.velocity == 0x30);
    CHECK(m.arch.modules[0].actions->translation->entries[0].command.velocity == 0xDC);
  }
  SECTION("modules of its own replace the scenario's learner") {
    const std::string t =
        robot_b("modules = [ { name = \"mover\", inputs = [\"middle.range\"], actions = [\"translation\"] } ]\n");
    const ScenarioModel m = compiled(t);
    REQUIRE(m.member(1).arch.modules.size() == 1);
    CHECK(m.member(1).arch.modules[0].name == "mover");
    CHECK(m.arch.modules[0].name != "mover");
  }
  SECTION("a seed of its own, whatever the scenario's") {
    ScenarioModel m = compiled(robot_b("seed = 77\n"));
    CHECK(m.member_seed(1) == 77);
    CHECK(m.robots[1].own == nullptr); // a seed alone is no table of its own
    m.set_seed(9);
    CHECK(m.member_seed(1) == 77);
    CHECK(m.member_seed(0) == 9);
  }
  SECTION("a group of one with a learner of its own is that robot alone") {
    const std::string t = robot_a_alone("learner = { learner = \"bba\" }\n");
    const ScenarioModel m = compiled(t);
    CHECK(m.robots.empty());
    CHECK(m.arch.modules[0].learner == LearnerKind::bba);
  }
}

TEST_CASE("dsl: robots that share classifiers between unlike modules are refused unless declared", "[dsl]") {
  const std::string t = robot_b("learner = { learner = \"bba\" }\n") + "\n[sharing]\nat_trial_end = true\n";
  scenario_should_fail(t, where(t, "{ learner = \"bba\" }"),
                       "robots 'a' and 'b' share classifiers ([sharing]), but their modules 'qlcs' differ (learner "
                       "\"qlcs\" and \"bba\")");
  CHECK(load_scenario(t + "unlike_modules = \"ignore\"\n", "s.toml").ok());
  SECTION("modules of other names share nothing, and need no declaration") {
    const std::string u = robot_b("modules = [ { name = \"mover\", inputs = [\"middle.range\"], actions = "
                                  "[\"translation\"], learner = \"bba\" } ]\n") +
        "\n[sharing]\nat_trial_end = true\n";
    CHECK(load_scenario(u, "s.toml").ok());
  }
}

TEST_CASE("dsl: [sharing], [bus] and [measure] map 1:1 onto the group's definitions", "[dsl]") {
  const std::string t = kGroup + R"(
[sharing]
at_trial_end = true
every_cycles = 7
best = 3
merge = "average"

[bus]
bit_rate_bps = 1200
frame_overhead_bits = 16
access = "collide"
slot_ms = 2.5
max_attempts = 4
loss_probability = 0.25

[measure]
robot = "b"
)";
  const ScenarioModel m = compiled(t);
  CHECK(m.sharing.at_trial_end);
  CHECK(m.sharing.every_cycles == 7);
  CHECK(m.sharing.best == 3);
  CHECK(m.sharing.merge == MergeRule::average);
  CHECK(m.bus.bit_rate_bps == 1200.0);
  CHECK(m.bus.frame_overhead_bits == 16);
  CHECK(m.bus.access == devices::BusAccess::collide);
  CHECK(m.bus.slot == SimTime::from_us(2500));
  CHECK(m.bus.max_attempts == 4);
  CHECK(m.bus.loss_probability == 0.25);
  CHECK(m.measured == 1);
  CHECK(m.shared_arena);
  CHECK_FALSE(compiled(t + "[group]\narena = \"separate\"\n").shared_arena);
  // Defaults: no sharing, a 9600 bit/s priority bus, the first robot measured.
  const ScenarioModel d = compiled(kGroup);
  CHECK_FALSE(d.sharing.on());
  CHECK(d.bus.bit_rate_bps == 9600.0);
  CHECK(d.bus.access == devices::BusAccess::priority);
  CHECK(d.measured == 0);
}

TEST_CASE("dsl: [sharing], [bus] and [measure] errors are located", "[dsl]") {
  const std::string alone = kGroup.substr(0, kGroup.find("[[robots]]"));
  SECTION("sharing without a group") {
    const std::string t = alone + "[sharing]\nat_trial_end = true\n";
    scenario_should_fail(t, where(t, "[sharing]"), "[sharing] is between robots: it needs [[robots]] of two or more");
  }
  SECTION("a bus without a group") {
    const std::string t = alone + "[bus]\nbit_rate_bps = 1200\n";
    scenario_should_fail(t, where(t, "[bus]"), "[bus] connects a group");
  }
  SECTION("a merge rule that does not exist") {
    const std::string t = kGroup + "[sharing]\nmerge = \"vote\"\n";
    scenario_should_fail(t, where(t, "\"vote\""), "merge");
  }
  SECTION("a bit rate too low to carry a frame in a trial") {
    const std::string t = kGroup + "[bus]\nbit_rate_bps = 10\n";
    scenario_should_fail(t, where(t, "10\n"), "out of range");
  }
  SECTION("an arena without a group") {
    const std::string t = alone + "[group]\narena = \"separate\"\n";
    scenario_should_fail(t, where(t, "\"separate\""), "[group] arena is the robots'");
  }
  SECTION("a measured robot that is not in the group") {
    const std::string t = kGroup + "[measure]\nrobot = \"z\"\n";
    scenario_should_fail(t, where(t, "\"z\""), "[measure] robot = 'z' is not one of [[robots]] ('a', 'b')");
  }
}
