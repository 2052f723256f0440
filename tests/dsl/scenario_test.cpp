#include "scenario_support.hpp"

#include <catch2/catch.hpp>

#include <filesystem>

#include <string>

using namespace dqlcs;
using namespace dqlcs::dsl;
using dqlcs::test::replace;
using dqlcs::test::scenario_should_fail;
using dqlcs::test::where;

namespace {

// A small valid scenario; each error case below changes one thing in it.
const std::string kBase = R"(
[scenario]
name = "t"

[world]
beacons = [ { name = "goal", position_m = [1.0, 0.0] } ]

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
epsilon = 0.1

[costs]
terms = [ { sensor = "middle.range", per_unit = 10.0 } ]

[goal]
all = [ { sensor = "middle.range", equals = 1 } ]

[trials]
count = 3
starts = [ { trials = [1, 3], position_m = [0.0, 0.0] } ]
)";

} // namespace

TEST_CASE("dsl: the base scenario compiles with documented defaults", "[dsl]") {
  const auto r = load_scenario(kBase, "s.toml");
  for (const auto& e : r.errors) FAIL(e.to_string());
  REQUIRE(r.ok());
  const ScenarioModel& m = *r.value;
  CHECK(m.name == "t");
  CHECK(m.seed == 1);
  REQUIRE(m.arch.modules.size() == 1);
  CHECK(m.arch.modules[0].name == "qlcs");
  CHECK(m.arch.condition_bits(0) == 3);
  CHECK(m.arch.modules[0].output_bits == 1);
  CHECK(m.learning[0].max_cycles == 50);
  CHECK(m.arch.modules[0].params.epsilon == 0.1);
  CHECK(m.world.timing.modem.baud == 2400);
  CHECK(m.world.robot.groups[0].sonar.range_bits == 3);
  CHECK(m.plan.trials() == 3);
  CHECK(m.interpretation(0, 2, 1) == "If middle.range = 2, back");
}

TEST_CASE("dsl: a TOML syntax error is reported where it is", "[dsl]") {
  const std::string t = replace(kBase, "count = 3", "count = = 3");
  scenario_should_fail(t, where(t, "= = 3", 2), "");
}

TEST_CASE("dsl: an unknown key is an error at the key", "[dsl]") {
  const std::string t = replace(kBase, "epsilon = 0.1", "epsilon = 0.1\nepsilom = 0.2");
  scenario_should_fail(t, where(t, "epsilom"), "unknown key 'epsilom' in [learner]");
}

TEST_CASE("dsl: an unknown section is an error", "[dsl]") {
  const std::string t = kBase + "\n[timming]\nhold_s = 1\n";
  scenario_should_fail(t, where(t, "timming"), "unknown key 'timming'");
}

TEST_CASE("dsl: a value of the wrong type is an error at the value", "[dsl]") {
  const std::string t = replace(kBase, "epsilon = 0.1", "epsilon = \"lots\"");
  scenario_should_fail(t, where(t, "\"lots\""), "learner.epsilon must be a number, not a string");
}

TEST_CASE("dsl: a name with a control character is an error at the value; a description may hold newlines", "[dsl]") {
  for (const char* bad : {"\"a\\u0000b\"", "\"a\\tb\"", "\"a\\u007fb\""}) {
    const std::string t = replace(kBase, "name = \"t\"", std::string("name = ") + bad);
    scenario_should_fail(t, where(t, bad), "holds a control character");
  }
  const std::string prose = replace(kBase, "[scenario]", "[scenario]\ndescription = \"two\\nlines\\tand a tab\"");
  CHECK(load_scenario(prose, "t.toml").ok());
}

TEST_CASE("dsl: a start inside an obstacle, or within the E-stop's clearance of a wall, is an error at the start",
          "[dsl]") {
  // Curly's footprint is 0.23 m in radius and its E-stop fires at 0.05 m.
  const std::string start = "{ trials = [1, 3], position_m = [0.0, 0.0] }";
  std::string t = replace(kBase, "[world]\n",
                          "[world]\ncircles = [ { name = \"post\", center_m = [0.1, 0.0], radius_m = 0.1 } ]\n");
  scenario_should_fail(t, where(t, start), "start at (0.00, 0.00) m puts the robot inside obstacle post");
  t = replace(kBase, "[world]\n",
              "[world]\nwalls = [ { name = \"north\", from_m = [-2.0, 0.26], to_m = [2.0, 0.26] } ]\n");
  scenario_should_fail(t, where(t, start), "is within the E-stop's clearance (0.05 m) of wall north");
  // Clear of it, but not wherever its jitter puts it.
  const std::string jittered = "{ trials = [1, 3], position_m = [0.0, -0.1], jitter_m = 0.1 }";
  t = replace(replace(kBase, start, jittered), "[world]\n",
              "[world]\nwalls = [ { name = \"north\", from_m = [-2.0, 0.26], to_m = [2.0, 0.26] } ]\n");
  scenario_should_fail(t, where(t, jittered), "at the farthest of its jitter");
  // A wall far enough away is no error.
  t = replace(kBase, "[world]\n",
              "[world]\nwalls = [ { name = \"north\", from_m = [-2.0, 0.5], to_m = [2.0, 0.5] } ]\n");
  CHECK(load_scenario(t, "s.toml").ok());
}

TEST_CASE("dsl: a beacon inside a wall is an error at its position", "[dsl]") {
  const std::string t = replace(
      kBase, "[world]\n", "[world]\nwalls = [ { name = \"east\", from_m = [1.05, -2.0], to_m = [1.05, 2.0] } ]\n");
  scenario_should_fail(t, where(t, "[1.0, 0.0]"), "beacon 'goal' at (1.00, 0.00) m is inside wall 'east'");
}

TEST_CASE("dsl: an out-of-range value is an error at the value", "[dsl]") {
  const std::string t = replace(kBase, "epsilon = 0.1", "epsilon = 1.5");
  scenario_should_fail(t, where(t, "1.5"), "out of range");
}

TEST_CASE("dsl: structural credit's weight and distance reach the learner, and are checked where written", "[dsl]") {
  const std::string ok =
      replace(kBase, "epsilon = 0.1", "epsilon = 0.1\nstructural_weight = 0.25\nstructural_distance = 2");
  const auto r = load_scenario(ok, "t.toml");
  for (const auto& e : r.errors) FAIL(e.to_string());
  REQUIRE(r.ok());
  CHECK(r.value->arch.modules[0].params.structural_weight == 0.25);
  CHECK(r.value->arch.modules[0].params.structural_distance == 2);
  const std::string heavy = replace(kBase, "epsilon = 0.1", "epsilon = 0.1\nstructural_weight = 1.5");
  scenario_should_fail(heavy, where(heavy, "structural_weight = 1.5", 20),
                       "learner.structural_weight = 1.5 is out of range");
  const std::string far = replace(kBase, "epsilon = 0.1", "epsilon = 0.1\nstructural_distance = 0");
  scenario_should_fail(far, where(far, "structural_distance = 0", 22),
                       "learner.structural_distance = 0 is out of range");
}

TEST_CASE("dsl: a missing required key is an error at its table", "[dsl]") {
  const std::string t = replace(kBase, "inputs = [\"middle.range\"]\n", "");
  scenario_should_fail(t, where(t, "[learner]"), "missing required key 'inputs' in [learner]");
}

TEST_CASE("dsl: an unknown sensor name is an error at the name", "[dsl]") {
  const std::string t = replace(kBase, "inputs = [\"middle.range\"]", "inputs = [\"midle.range\"]");
  scenario_should_fail(t, where(t, "\"midle.range\""), "did you mean 'middle.range'?");
  const std::string u = replace(kBase, "inputs = [\"middle.range\"]", "inputs = [\"middle.rnage\"]");
  scenario_should_fail(u, where(u, "\"middle.rnage\""), "did you mean 'middle.range'?");
}

TEST_CASE("dsl: an action table that does not fill its bits is an error", "[dsl]") {
  const std::string t =
      replace(kBase, "  { label = \"back\"",
              "  { label = \"still\", command = \"T+\", velocity = \"0000\" },\n  { label = \"back\"");
  scenario_should_fail(t, where(t, "[\n  { label = \"fwd\""), "power of two");
}

TEST_CASE("dsl: a velocity that is not four hex digits is an error at the velocity", "[dsl]") {
  const std::string t = replace(kBase, "velocity = \"0050\"", "velocity = \"50\"");
  scenario_should_fail(t, where(t, "\"50\""), "four upper-case hex digits");
}

TEST_CASE("dsl: a rotation command in a translation table is an error", "[dsl]") {
  const std::string t = replace(kBase, "command = \"T-\"", "command = \"R-\"");
  scenario_should_fail(t, where(t, "\"R-\""), "must be \"T+\" or \"T-\"");
}

TEST_CASE("dsl: trials without a start pose are an error", "[dsl]") {
  const std::string t = replace(kBase, "trials = [1, 3]", "trials = [1, 2]");
  scenario_should_fail(t, where(t, "[ { trials"), "trial 3 has no start pose");
}

TEST_CASE("dsl: a goal that can never hold is an error", "[dsl]") {
  const std::string t = replace(kBase, "equals = 1 }", "equals = 9 }");
  scenario_should_fail(t, where(t, "{ sensor = \"middle.range\", equals = 9"), "can never hold");
}

TEST_CASE("dsl: a goal that always holds, or reaches past the sensor's values, is an error that says which", "[dsl]") {
  // middle.range has 3 bits here: values 0..7.
  const std::string always = replace(kBase, "equals = 1 }", "at_most = 20 }");
  scenario_should_fail(always, where(always, "{ sensor = \"middle.range\", at_most = 20"),
                       "always holds: its values are 0..7");
  const std::string past = replace(kBase, "equals = 1 }", "at_least = 2, at_most = 20 }");
  scenario_should_fail(past, where(past, "{ sensor = \"middle.range\", at_least"),
                       "reaches past its values 0..7: say at_most = 7");
  const std::string crossed = replace(kBase, "equals = 1 }", "at_least = 5, at_most = 2 }");
  scenario_should_fail(crossed, where(crossed, "{ sensor = \"middle.range\", at_least"),
                       "at_least 5 is above at_most 2");
}

TEST_CASE("dsl: a cost term needs per_unit - or when and cost", "[dsl]") {
  const std::string t = replace(kBase, "per_unit = 10.0 }", "per_unit = 10.0, when = 0 }");
  scenario_should_fail(t, where(t, "{ sensor = \"middle.range\", per_unit"), "either per_unit");
}

TEST_CASE("dsl: range_bits must be 2 - 3 or 4", "[dsl]") {
  const std::string t = replace(kBase, "name = \"middle\"", "name = \"middle\"\nsonar = { range_bits = 5 }");
  scenario_should_fail(t, where(t, "5 }"), "robot.groups[1].sonar.range_bits = 5 is out of range");
}

TEST_CASE("dsl: two sensor groups of one name are an error at the second", "[dsl]") {
  const std::string t =
      replace(kBase, "name = \"middle\"\n", "name = \"middle\"\n[[robot.groups]]\nname = \"middle\"\n");
  scenario_should_fail(t, where(t, "[[robot.groups]]\nname = \"middle\"\n\n[actions]"),
                       "two sensor groups are named 'middle'");
}

TEST_CASE("dsl: an expert action must be one of the action labels", "[dsl]") {
  const std::string t = kBase + "\n[expert]\nrules = [ { condition = \"###\", action = \"fly\" } ]\n";
  scenario_should_fail(t, where(t, "\"fly\""), "expert action \"fly\" matches no action label");
}

TEST_CASE("dsl: a negative penalty is an error: all reinforcement is a cost", "[dsl]") {
  const std::string t = replace(kBase, "per_unit = 10.0", "per_unit = -10.0");
  scenario_should_fail(t, where(t, "-10.0"), "must not be negative");
}

TEST_CASE("dsl: every error of a file is reported - not just the first", "[dsl]") {
  std::string t = replace(kBase, "epsilon = 0.1", "epsilon = 2.0\nalpha = -1");
  t = replace(t, "count = 3", "count = 3\nmax_cycles = 0");
  const auto r = load_scenario(t, "s.toml");
  CHECK(r.errors.size() == 3);
}

TEST_CASE("dsl: a missing file is an error value naming the file", "[dsl]") {
  const auto r = load_scenario_file("/nonexistent/x.toml");
  REQUIRE(r.errors.size() == 1);
  CHECK(r.errors[0].to_string() ==
        "/nonexistent/x.toml: error: the scenario file cannot be opened: No such file or directory");
}

TEST_CASE("dsl: every shipped scenario compiles", "[dsl]") {
  std::size_t n = 0;
  for (const char* dir : {"/scenarios/thesis", "/scenarios/examples"})
    for (const auto& e : std::filesystem::directory_iterator(std::string(DQLCS_SOURCE_DIR) + dir)) {
      if (e.path().extension() != ".toml") continue;
      INFO(e.path().string());
      const auto r = load_scenario_file(e.path().string());
      for (const auto& err : r.errors) FAIL(err.to_string());
      CHECK(r.ok());
      ++n;
    }
  CHECK(n == 23); // a scenario added or removed changes this on purpose
}

TEST_CASE("dsl: locate goal's inputs are left - middle - right Goal 2 - as in the thesis", "[dsl]") {
  const auto r = load_scenario_file(std::string(DQLCS_SOURCE_DIR) + "/scenarios/thesis/locate_goal.toml");
  REQUIRE(r.ok());
  CHECK(r.value->info[0].input_names == std::vector<std::string>{"left.goal2", "middle.goal2", "right.goal2"});
  CHECK(r.value->plan.sessions[0].start_for(30) == 0);
  CHECK(r.value->plan.sessions[0].start_for(31) == 1);
  CHECK(r.value->plan.sessions[0].start_for(70) == 2);
  CHECK(r.value->interpretation(0, 0b100, 0b10) == "If goal is at left, turn CCW fast");
}

TEST_CASE("dsl: a scenario name that would leave the output folder is an error at the name", "[dsl]") {
  for (const char* bad : {"../escape", "a/b", ".hidden", "", "with space"}) {
    const std::string t = replace(kBase, "name = \"t\"", std::string("name = \"") + bad + "\"");
    INFO(bad);
    scenario_should_fail(t, where(t, std::string("\"") + bad + "\""), "names output files");
  }
  // A name of 100,000 characters is shown cut, with its length, not echoed whole (#50).
  const std::string t = replace(kBase, "name = \"t\"", "name = \"" + std::string(100'000, 'x') + "\"");
  const auto r = load_scenario(t, "long.toml");
  REQUIRE_FALSE(r.ok());
  const std::string message = r.errors.front().to_string();
  CHECK(message.find("(100000 characters) names output files") != std::string::npos);
  CHECK(message.size() < 300);
}

TEST_CASE("dsl: the E-stop's old poll_ms is an error that says the E-stop is exact now", "[dsl]") {
  const std::string t = replace(kBase, "[robot]\n", "[robot]\nestop = { clearance_m = 0.05, poll_ms = 20 }\n");
  scenario_should_fail(t, where(t, "poll_ms"), "robot.estop.poll_ms is no longer read");
}

TEST_CASE("dsl: a misspelt key or table is answered with the nearest one the table can hold", "[dsl]") {
  const std::string t = replace(kBase, "epsilon = 0.1", "epsilon = 0.1\nepsilom = 0.2");
  scenario_should_fail(t, where(t, "epsilom"), "unknown key 'epsilom' in [learner]; did you mean 'epsilon'?");
  const std::string u = replace(kBase, "[learner]", "[learner]\nalhpa = 0.4");
  scenario_should_fail(u, where(u, "alhpa"), "did you mean 'alpha'?"); // two letters swapped
  const std::string far = kBase + "\n[zzzzzz]\n";
  const auto r = dsl::load_scenario(far, "s.toml");
  REQUIRE_FALSE(r.errors.empty());
  CHECK(r.errors[0].message.find("did you mean") == std::string::npos); // nothing near: no guess
}

TEST_CASE("dsl: a translation that crosses half the way to the nearest object in one cycle is a warning, not an error",
          "[dsl]") {
  const auto quiet = load_scenario(kBase, "s.toml");
  REQUIRE(quiet.ok());
  CHECK(quiet.value->warnings.empty());
  // Beacon 0.75 m away: 0.42 m of gap to its housing; forward at 0.22 m/s for the 1.26 s cycle of one
  // sensor group is 0.28 m.
  const std::string t = replace(kBase, "position_m = [1.0, 0.0]", "position_m = [0.75, 0.0]");
  const auto r = load_scenario(t, "s.toml");
  for (const auto& e : r.errors) FAIL(e.to_string());
  REQUIRE(r.ok());
  REQUIRE(r.value->warnings.size() == 1);
  const auto& w = r.value->warnings[0];
  CHECK(w.loc.line == where(t, "velocity = \"00DC\"", 11).line);
  CHECK(w.to_string().find("s.toml:" + std::to_string(w.loc.line) + ":") == 0);
  CHECK(w.to_string().find(": warning: translation 'fwd' carries the robot 0.28 m a cycle (0.220 m/s × 1.26 s") !=
        std::string::npos);
  CHECK(w.message.find("more than half the 0.42 m from start 1 to the nearest object") != std::string::npos);
}

TEST_CASE("dsl: a turn wider in one cycle than the goal detectors see together is a warning", "[dsl]") {
  // One group: a 45° goal2 cone. 400 counts × 0.1°/s = 40°/s over the 1.26 s cycle is 51°; 300 is 38°.
  const std::string rotations = R"([actions]
rotation = [
  { label = "spin", command = "R+", velocity = "0190" },
  { label = "turn", command = "R-", velocity = "012C" },
]
)";
  const std::string t = replace(kBase, "[actions]\n", rotations);
  const auto r = load_scenario(t, "s.toml");
  for (const auto& e : r.errors) FAIL(e.to_string());
  REQUIRE(r.ok());
  REQUIRE(r.value->warnings.size() == 1);
  const auto& w = r.value->warnings[0];
  CHECK(w.loc.line == where(t, "velocity = \"0190\"").line);
  CHECK(w.message.find("rotation 'spin' turns the robot 51° a cycle (40.0°/s × 1.26 s") == 0);
  CHECK(w.message.find("more than the 45° the goal detectors see together") != std::string::npos);
  // Three groups 30° apart, each seeing 45°, see 105° together: no warning.
  std::string three = replace(t, "[[robot.groups]]\nname = \"middle\"\n",
                              "groups = [ { name = \"left\", angle_deg = 30 }, { name = \"middle\" }, "
                              "{ name = \"right\", angle_deg = -30 } ]\n");
  const auto wide = load_scenario(three, "s.toml");
  for (const auto& e : wide.errors) FAIL(e.to_string());
  CHECK(wide.value->warnings.empty());
}

TEST_CASE("dsl: a file's key errors and its semantic errors are reported together", "[dsl]") {
  // A misspelt key (read step) and an unknown sensor (compile step): both, in one pass.
  std::string t = replace(kBase, "inputs = [\"middle.range\"]", "inputs = [\"midle.range\"]");
  t = replace(t, "[scenario]\n", "[scenario]\ndescriptoin = \"x\"\n");
  const auto r = dsl::load_scenario(t, "two.toml");
  REQUIRE(r.errors.size() == 2);
  CHECK(r.errors[0].message.find("unknown key 'descriptoin'") != std::string::npos);
  CHECK(r.errors[1].message.find("unknown sensor 'midle.range'") != std::string::npos);
  CHECK(r.errors[1].loc.line == where(t, "\"midle.range\"").line);
}

TEST_CASE("dsl: a value that cannot be read is not reported again by the compile step", "[dsl]") {
  // inputs of the wrong type: one error at it, not a second "needs at least one input" there.
  const std::string t = replace(kBase, "inputs = [\"middle.range\"]", "inputs = \"middle.range\"");
  const auto r = dsl::load_scenario(t, "one.toml");
  REQUIRE(r.errors.size() == 1);
  CHECK(r.errors[0].loc.line == where(t, "\"middle.range\"").line);
}

TEST_CASE("dsl: learner = \"xcs\" takes Butz and Wilson's parameters, and the other kinds' keys only warn", "[dsl]") {
  const std::string xcs =
      replace(kBase, "epsilon = 0.1",
              "epsilon = 0.1\nlearner = \"xcs\"\npopulation = 800\nbeta = 0.15\naccuracy_alpha = 0.2\nepsilon0 = 5\n"
              "nu = 4\ngamma = 0.8\ntheta_ga = 30\ncrossover = 0.7\nmutation = 0.02\ntheta_del = 25\ndelta = 0.2\n"
              "theta_sub = 15\ncover_hash = 0.4\np_init = 1\nerror_init = 2\nfitness_init = 3\np_explore = 0.25\n"
              "theta_mna = 2\nga_subsumption = false\naction_set_subsumption = false\nreward_offset = 50\n"
              "goal_reward = 900\nbid = 0.2");
  const auto r = load_scenario(xcs, "t.toml");
  for (const auto& e : r.errors) FAIL(e.to_string());
  REQUIRE(r.ok());
  const ModuleDef& d = r.value->arch.modules[0];
  CHECK(d.learner == LearnerKind::xcs);
  const XcsParams& p = d.xcs.xcs;
  CHECK(p.population == 800);
  CHECK(p.beta == 0.15);
  CHECK(p.alpha == 0.2);
  CHECK(p.epsilon0 == 5);
  CHECK(p.nu == 4);
  CHECK(p.gamma == 0.8);
  CHECK(p.theta_ga == 30);
  CHECK(p.chi == 0.7);
  CHECK(p.mu == 0.02);
  CHECK(p.theta_del == 25);
  CHECK(p.delta == 0.2);
  CHECK(p.theta_sub == 15);
  CHECK(p.p_hash == 0.4);
  CHECK(p.p_init == 1);
  CHECK(p.epsilon_init == 2);
  CHECK(p.fitness_init == 3);
  CHECK(p.p_explore == 0.25);
  CHECK(p.theta_mna == 2);
  CHECK_FALSE(p.ga_subsumption);
  CHECK_FALSE(p.action_set_subsumption);
  CHECK(d.xcs.reward_offset == 50);
  CHECK(d.xcs.goal_reward == 900);
  CHECK(d.cover); // XCS's population starts empty
  CHECK_FALSE(d.enumerated());
  // epsilon is the Q-learner's and bid the bucket brigade's: each said so at its key.
  REQUIRE(r.value->warnings.size() == 2);
  CHECK(r.value->warnings[0].loc.line == where(xcs, "epsilon = 0.1").line);
  CHECK(r.value->warnings[0].message.find("epsilon (a key of learner = \"qlcs\") is not read") != std::string::npos);
  CHECK(r.value->warnings[1].message.find("bid (a key of learner = \"bba\") is not read") != std::string::npos);
  // An XCS key on a Q-learning module warns too.
  const auto q = load_scenario(replace(kBase, "epsilon = 0.1", "epsilon = 0.1\ntheta_ga = 25"), "t.toml");
  REQUIRE(q.ok());
  REQUIRE(q.value->warnings.size() == 1);
  CHECK(q.value->warnings[0].message.find("theta_ga (a key of learner = \"xcs\") is not read") != std::string::npos);
}

TEST_CASE("dsl: an XCS module's keys out of range, and a population too small to cover, are errors", "[dsl]") {
  const std::string x = replace(kBase, "epsilon = 0.1", "learner = \"xcs\"\nbeta = 0");
  scenario_should_fail(x, where(x, "beta = 0", 7), "learner.beta = 0 is out of range");
  const std::string nu = replace(kBase, "epsilon = 0.1", "learner = \"xcs\"\nnu = 1000");
  scenario_should_fail(nu, where(nu, "nu = 1000", 5), "learner.nu = 1000 is out of range");
  const auto small = load_scenario(replace(kBase, "epsilon = 0.1", "learner = \"xcs\"\npopulation = 1"), "t.toml");
  REQUIRE_FALSE(small.ok());
  CHECK(small.errors[0].message.find("population = 1, fewer than the") != std::string::npos);
  const auto mna = load_scenario(replace(kBase, "epsilon = 0.1", "learner = \"xcs\"\ntheta_mna = 5000"), "t.toml");
  REQUIRE_FALSE(mna.ok());
  CHECK(mna.errors[0].message.find("theta_mna = 5000 but only") != std::string::npos);
}

TEST_CASE("dsl: learner = \"bba\" takes the bucket brigade's keys, and the Q-learner's keys only warn", "[dsl]") {
  const std::string bba =
      replace(kBase, "epsilon = 0.1",
              "epsilon = 0.1\nlearner = \"bba\"\nboard_size = 2\nbid = 0.2\nhead_tax = 0.01\nbid_tax = 0.05\n"
              "producer_tax = 0.001\nenvironment_suppliers = false\ninitial_strength = 20\npayoff_offset = 30\n"
              "goal_payoff = 500\ncapacity = 100\ncover_hash = 0.5\nga_period = 50\ncrossover = 0.7\nmutation = 0.02\n"
              "chaining = 0.25\nchaining_couples = false");
  const auto r = load_scenario(bba, "t.toml");
  for (const auto& e : r.errors) FAIL(e.to_string());
  REQUIRE(r.ok());
  const ModuleDef& d = r.value->arch.modules[0];
  CHECK(d.learner == LearnerKind::bba);
  CHECK(d.bba.economy.board_size == 2);
  CHECK(d.bba.economy.bid == 0.2);
  CHECK(d.bba.economy.head_tax == 0.01);
  CHECK(d.bba.economy.bid_tax == 0.05);
  CHECK(d.bba.economy.producer_tax == 0.001);
  CHECK_FALSE(d.bba.economy.environment_suppliers);
  CHECK(d.bba.initial_strength == 20);
  CHECK(d.bba.economy.initial_strength == 20);
  CHECK(d.bba.payoff_offset == 30);
  CHECK(d.bba.goal_payoff == 500);
  CHECK(d.bba.economy.discovery.capacity == 100);
  CHECK(d.bba.economy.discovery.cover_hash == 0.5);
  CHECK(d.bba.economy.discovery.ga_period == 50);
  CHECK(d.bba.economy.discovery.crossover == 0.7);
  CHECK(d.bba.economy.discovery.mutation == 0.02);
  CHECK(d.bba.economy.chaining == 0.25);
  CHECK_FALSE(d.bba.economy.chaining_couples);
  CHECK_FALSE(d.bba.economy.cover); // rules = "all"
  // epsilon is the Q-learner's: not read, and said so at the key.
  REQUIRE(r.value->warnings.size() == 1);
  CHECK(r.value->warnings[0].loc.line == where(bba, "epsilon = 0.1").line);
  CHECK(r.value->warnings[0].message.find("epsilon (a key of learner = \"qlcs\") is not read") != std::string::npos);
  // And the other way: a bucket-brigade key on a Q-learning module warns too.
  const auto q = load_scenario(replace(kBase, "epsilon = 0.1", "epsilon = 0.1\nbid = 0.2"), "t.toml");
  REQUIRE(q.ok());
  REQUIRE(q.value->warnings.size() == 1);
  CHECK(q.value->warnings[0].message.find("bid (a key of learner = \"bba\") is not read") != std::string::npos);
  // rules = "cover" starts the list empty and turns the cover operators on.
  const auto cover = load_scenario(replace(bba, "capacity = 100", "capacity = 100\nrules = \"cover\""), "t.toml");
  REQUIRE(cover.ok());
  CHECK(cover.value->arch.modules[0].bba.economy.cover);
}

TEST_CASE("dsl: rule discovery's keys reach a Q-learning module too, without a warning", "[dsl]") {
  const std::string t = replace(kBase, "epsilon = 0.1",
                                "epsilon = 0.1\nrules = \"cover\"\ncapacity = 8\ncover_hash = 0.25\nga_period = 5\n"
                                "crossover = 0.5\nmutation = 0.1");
  const auto r = load_scenario(t, "t.toml");
  for (const auto& e : r.errors) FAIL(e.to_string());
  REQUIRE(r.ok());
  CHECK(r.value->warnings.empty());
  const ModuleDef& d = r.value->arch.modules[0];
  CHECK(d.params.discovery.capacity == 8);
  CHECK(d.params.discovery.cover_hash == 0.25);
  CHECK(d.params.discovery.ga_period == 5);
  CHECK(d.params.discovery.crossover == 0.5);
  CHECK(d.params.discovery.mutation == 0.1);
  CHECK_FALSE(d.enumerated());
  // The defaults: no bound, exact covering, no genetic step: the thesis.
  const auto plain = load_scenario(kBase, "t.toml");
  REQUIRE(plain.ok());
  const RuleDiscovery& none = plain.value->arch.modules[0].params.discovery;
  CHECK(none.capacity == 0);
  CHECK(none.cover_hash == 0.0);
  CHECK(none.ga_period == 0);
  CHECK(plain.value->arch.modules[0].enumerated());
  // A genetic step on a list of every rule: still rules = "all", but the list evolves.
  const auto evolving =
      load_scenario(replace(kBase, "epsilon = 0.1", "epsilon = 0.1\ncapacity = 16\nga_period = 5"), "t.toml");
  for (const auto& e : evolving.errors) FAIL(e.to_string());
  REQUIRE(evolving.ok());
  CHECK_FALSE(evolving.value->arch.modules[0].enumerated());
}

TEST_CASE("dsl: a capacity too small for a state's classifiers, or for every rule, is an error", "[dsl]") {
  // Two actions: covering gives a state two classifiers.
  const std::string small = replace(kBase, "epsilon = 0.1", "epsilon = 0.1\nrules = \"cover\"\ncapacity = 1");
  scenario_should_fail(small, where(small, "[learner]"), "capacity = 1, fewer classifiers than its 2 actions");
  // rules = "all" holds 2^(3 + 1) = 16 rules, of either learner kind.
  const std::string all = replace(kBase, "epsilon = 0.1", "epsilon = 0.1\ncapacity = 15");
  scenario_should_fail(all, where(all, "[learner]"), "keeps all 16 rules (rules = \"all\") but capacity = 15");
  const std::string bba = replace(kBase, "epsilon = 0.1", "learner = \"bba\"\ncapacity = 15");
  scenario_should_fail(bba, where(bba, "[learner]"), "keeps all 16 rules");
  const std::string ga = replace(kBase, "epsilon = 0.1", "epsilon = 0.1\nga_period = 3");
  scenario_should_fail(ga, where(ga, "ga_period", 12), "learner.ga_period = 3 needs capacity = N");
}

TEST_CASE("dsl: a bucket-brigade key out of range is an error at its value", "[dsl]") {
  const auto fails = [](const std::string& key_value, std::uint32_t column, const std::string& words) {
    const std::string t = replace(kBase, "epsilon = 0.1", "learner = \"bba\"\nhead_tax = 0.5\n" + key_value);
    scenario_should_fail(t, where(t, key_value, column), words);
  };
  fails("bid = 1.0", 6, "learner.bid = 1 is out of range: the bid fraction b of eq. 3.3 is > 0 and < 1");
  fails("bid = 0", 6, "the bid fraction b");
  fails("bid_tax = 0.6", 10, "head_tax + bid_tax <= 1");
  fails("board_size = 0", 13, "learner.board_size = 0 is out of range");
  fails("initial_strength = 0", 19, "learner.initial_strength = 0 is out of range");
  fails("mutation = 2", 11, "learner.mutation = 2 is out of range");
  fails("capacity = -1", 11, "learner.capacity = -1 is out of range");
  fails("ga_period = 10", 12, "learner.ga_period = 10 needs capacity = N");
  fails("goal_payoff = 1e13", 14, "learner.goal_payoff = 10000000000000 is out of range");
  fails("chaining = 1.5", 11, "learner.chaining = 1.5 is out of range");
  fails("chaining = 0.1", 11, "learner.chaining = 0.1 needs board_size >= 2");
  fails("chaining = -0.1", 11, "learner.chaining = -0.1 is out of range");
  const std::string kind = replace(kBase, "epsilon = 0.1", "learner = \"holland\"");
  scenario_should_fail(kind, where(kind, "\"holland\""), "learner.learner");
}

TEST_CASE("dsl: an E-stop cheaper than one step into the dearest state is a warning, with the numbers", "[dsl]") {
  // 3-bit range: the dearest state reads 7, 10 × 7 = 70 a step; 50 more when the goal is unseen.
  std::string t = replace(kBase, "terms = [ { sensor = \"middle.range\", per_unit = 10.0 } ]",
                          "estop = 100\nterms = [ { sensor = \"middle.range\", per_unit = 10.0 },\n"
                          "  { sensor = \"middle.goal2\", when = 0, cost = 50 } ]");
  const auto r = load_scenario(t, "s.toml");
  for (const auto& e : r.errors) FAIL(e.to_string());
  REQUIRE(r.ok());
  REQUIRE(r.value->warnings.size() == 1);
  const auto& w = r.value->warnings[0];
  CHECK(w.loc.line == where(t, "[costs]").line);
  CHECK(w.message.find("costs.estop = 100 is below 120, the cost of one step into the dearest state (middle.range = "
                       "7 costs 70, middle.goal2 = 0 costs 50)") == 0);
  // At 120 the E-stop costs as much as that step: no warning; nor for kBase's default 1000.
  CHECK(load_scenario(replace(t, "estop = 100", "estop = 120"), "s.toml").value->warnings.empty());
  // Two terms on one sensor: its dearest value is the one whose terms sum highest (0: 40, not 7: 35).
  const std::string same = replace(kBase, "terms = [ { sensor = \"middle.range\", per_unit = 10.0 } ]",
                                   "estop = 30\nterms = [ { sensor = \"middle.range\", per_unit = 5.0 },\n"
                                   "  { sensor = \"middle.range\", when = 0, cost = 40 } ]");
  const auto s = load_scenario(same, "s.toml");
  REQUIRE(s.ok());
  REQUIRE(s.value->warnings.size() == 1);
  CHECK(s.value->warnings[0].message.find("below 40, the cost of one step into the dearest state (middle.range = 0 "
                                          "costs 40)") != std::string::npos);
}
