// [[modules]], [architecture] and [[sessions]]: what the compile step checks.
#include "scenario_support.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace dqlcs;
using namespace dqlcs::dsl;
using dqlcs::test::replace;
using dqlcs::test::scenario_should_fail;
using dqlcs::test::where;

namespace {

const std::string kHead = R"(
[scenario]
name = "dol"

[world]
beacons = [ { name = "goal", position_m = [1.0, 0.0] } ]

[robot]
[[robot.groups]]
name = "middle"

[actions]
rotation = [
  { label = "cw", command = "R+", velocity = "0028" },
  { label = "ccw", command = "R-", velocity = "0028" },
]
translation = [
  { label = "fwd", command = "T+", velocity = "00DC" },
  { label = "back", command = "T-", velocity = "0050" },
]

[costs]
terms = [ { sensor = "middle.range", per_unit = 10.0, modules = ["near"] } ]

[goal]
all = [ { sensor = "middle.range", equals = 1 } ]
)";

const std::string kModules = R"(
[[modules]]
name = "near"
inputs = ["middle.range"]
output_bits = 1

[[modules]]
name = "look"
inputs = ["middle.goal2"]
output_bits = 1

[[modules]]
name = "top"
inputs = ["near", "look"]
actions = ["rotation", "translation"]
)";

const std::string kSession = R"(
[[sessions]]
name = "one"
trials = 2
starts = [ { trials = [1, 2], position_m = [0.0, 0.0] } ]
)";

} // namespace

TEST_CASE("dsl modules: a DOL system compiles - the combiner reads the thinkers and drives", "[dsl]") {
  const auto r = load_scenario(kHead + kModules + kSession, "s.toml");
  for (const auto& e : r.errors) FAIL(e.to_string());
  REQUIRE(r.ok());
  const ScenarioModel& m = *r.value;
  REQUIRE(m.arch.modules.size() == 3);
  CHECK(m.arch.condition_bits(2) == 2);
  CHECK(m.plan.sessions[0].driver == 2U);
  CHECK(m.learning[0].learns == std::vector<bool>{true, true, true});
  CHECK(m.consumers(0) == std::vector<std::uint32_t>{2});
  CHECK(m.learning[0].costs.terms[0].modules == std::vector<std::uint32_t>{0});
  CHECK(m.interpretation(2, 0b10, 0b01) == "If near says 1 and look says 0, cw, back");
}

TEST_CASE("dsl modules: a cycle in the module graph is an error at the inputs that close it", "[dsl]") {
  const std::string t = replace(kHead + kModules + kSession, "inputs = [\"middle.range\"]\noutput_bits = 1",
                                "inputs = [\"top\"]\noutput_bits = 1");
  scenario_should_fail(t, where(t, "[\"near\", \"look\"]"), "the module graph has a cycle: near <- top <- near");
}

TEST_CASE("dsl modules: a module needs actions or output_bits", "[dsl]") {
  const std::string t = replace(kHead + kModules + kSession, "inputs = [\"middle.goal2\"]\noutput_bits = 1\n",
                                "inputs = [\"middle.goal2\"]\n");
  scenario_should_fail(t, where(t, "[[modules]]\nname = \"look\""), "module 'look' needs actions = [...]");
}

TEST_CASE("dsl modules: an input that is neither a module nor a sensor is an error at its name", "[dsl]") {
  const std::string t = replace(kHead + kModules + kSession, "[\"near\", \"look\"]", "[\"near\", \"lok\"]");
  scenario_should_fail(t, where(t, "\"lok\""), "unknown sensor 'lok'");
  scenario_should_fail(t, where(t, "\"lok\""), "did you mean 'look'?"); // a module's name is near too
}

TEST_CASE("dsl modules: two modules read by nobody need drive = to say which moves the robot", "[dsl]") {
  const std::string t = replace(kHead + kModules + kSession, "inputs = [\"near\", \"look\"]", "inputs = [\"near\"]");
  scenario_should_fail(t, where(t, "[[sessions]]"), "say which drives the robot with drive");
}

TEST_CASE("dsl modules: a session cannot teach a module its driver does not read", "[dsl]") {
  const std::string t =
      replace(kHead + kModules + kSession, "trials = 2\n", "trials = 2\ndrive = \"top\"\nlearn = [\"ghost\"]\n");
  scenario_should_fail(t, where(t, "\"ghost\""), "learn: no module is named 'ghost'");
  const std::string u =
      replace(kHead + kModules + kSession, "trials = 2\n", "trials = 2\ndrive = \"top\"\nlearn = [\"nera\"]\n");
  scenario_should_fail(u, where(u, "\"nera\""), "learn: no module is named 'nera'; did you mean 'near'?");
}

TEST_CASE("dsl modules: a thinker without actions cannot drive", "[dsl]") {
  const std::string t = replace(kHead + kModules + kSession, "trials = 2\n", "trials = 2\ndrive = \"near\"\n");
  scenario_should_fail(t, where(t, "\"near\"\nstarts"), "module 'near' cannot drive the robot");
}

TEST_CASE("dsl modules: [learner] and [[modules]] do not go together", "[dsl]") {
  const std::string t =
      kHead + "\n[learner]\ninputs = [\"middle.range\"]\nactions = [\"translation\"]\n" + kModules + kSession;
  scenario_should_fail(t, where(t, "[[modules]]"), "either one [learner] or [[modules]]");
}

TEST_CASE("dsl modules: [trials] and [[sessions]] do not go together", "[dsl]") {
  const std::string t =
      kHead + kModules + kSession + "\n[trials]\ncount = 1\nstarts = [ { trials = [1, 1], position_m = [0, 0] } ]\n";
  scenario_should_fail(t, where(t, "[[sessions]]"), "either [trials] (one session) or [[sessions]]");
}

TEST_CASE("dsl modules: routed credit needs cost terms that name modules", "[dsl]") {
  std::string t = replace(kHead + kModules + kSession, ", modules = [\"near\"]", "");
  t = replace(t, "trials = 2\n", "trials = 2\ncredit = \"routed\"\n");
  scenario_should_fail(t, where(t, "\"routed\""), "credit = \"routed\" needs cost terms that name their modules");
}

TEST_CASE("dsl modules: a cost term routed to an unknown module is an error at the name", "[dsl]") {
  const std::string t = replace(kHead + kModules + kSession, "modules = [\"near\"]", "modules = [\"far\"]");
  scenario_should_fail(t, where(t, "\"far\""), "costs.terms: no module is named 'far'");
}

TEST_CASE("dsl modules: a peer group needs at least two members that drive", "[dsl]") {
  const std::string t = kHead + kModules + "\n[architecture]\nkind = \"peer\"\nmembers = [\"top\"]\n" + kSession;
  scenario_should_fail(t, where(t, "[\"top\"]"), "at least two peer modules");
  // With no members at all, the error stands where the kind is (#31: every error is located).
  const std::string none = kHead + kModules + "\n[architecture]\nkind = \"peer\"\n" + kSession;
  scenario_should_fail(none, where(none, "\"peer\""), "kind = \"peer\" needs architecture.members");
}

TEST_CASE("dsl modules: each session's trials must be covered by its starts", "[dsl]") {
  const std::string t = replace(kHead + kModules + kSession, "trials = [1, 2]", "trials = [1, 1]");
  scenario_should_fail(t, where(t, "[ { trials"), "trial 2 has no start pose");
}

TEST_CASE("dsl modules: sessions chain their trials and carry their own goal and costs", "[dsl]") {
  const std::string two = kSession + R"(
[[sessions]]
name = "two"
trials = 3
drive = "top"
learn = ["top"]
goal = { all = [ { sensor = "middle.goal2", equals = 1 } ] }
starts = [ { trials = [1, 3], position_m = [0.0, 0.0] } ]
)";
  const auto r = load_scenario(kHead + kModules + two, "s.toml");
  for (const auto& e : r.errors) FAIL(e.to_string());
  REQUIRE(r.ok());
  const auto& m = *r.value;
  CHECK(m.plan.trials() == 5);
  CHECK(m.plan.span(1) == std::pair<std::uint32_t, std::uint32_t>{3, 5});
  CHECK(m.plan.locate(4) == std::pair<std::uint32_t, std::uint32_t>{1, 2});
  CHECK(m.learning[1].learns == std::vector<bool>{false, false, true});
  CHECK(m.learning[1].goal.clauses[0].sensor.kind == SensorKind::goal2);
  CHECK(m.learning[0].goal.clauses[0].sensor.kind == SensorKind::range);
}

TEST_CASE("dsl modules: frozen_ties says how frozen modules break ties; its default follows frozen", "[dsl]") {
  const auto ties_of = [](const std::string& extra) {
    const std::string t = replace(kHead + kModules + kSession, "trials = 2\n", "trials = 2\n" + extra);
    const auto r = load_scenario(t, "s.toml");
    for (const auto& e : r.errors) FAIL(e.to_string());
    REQUIRE(r.ok());
    return r.value->learning[0].frozen_ties;
  };
  CHECK(ties_of("") == TieBreak::first); // frozen = "greedy": the thesis's reading
  CHECK(ties_of("frozen = \"epsilon\"\n") == TieBreak::random);
  CHECK(ties_of("frozen_ties = \"fixed_random\"\n") == TieBreak::fixed_random);
  CHECK(ties_of("frozen_ties = \"unused\"\n") == TieBreak::unused_string);
  CHECK(ties_of("frozen = \"epsilon\"\nfrozen_ties = \"first\"\n") == TieBreak::first);
  const std::string bad = replace(kHead + kModules + kSession, "trials = 2\n", "trials = 2\nfrozen_ties = \"unusd\"\n");
  scenario_should_fail(bad, where(bad, "\"unusd\""),
                       "sessions[1].frozen_ties must be \"first\", \"random\", \"fixed_random\" or \"unused\", not "
                       "\"unusd\"; did you mean 'unused'?");
}

TEST_CASE("dsl modules: unused-string ties need frozen modules that keep all their rules", "[dsl]") {
  std::string t =
      replace(kHead + kModules + kSession, "trials = 2\n", "trials = 2\nlearn = [\"top\"]\nfrozen_ties = \"unused\"\n");
  t = replace(t, "inputs = [\"middle.range\"]\noutput_bits = 1\n",
              "inputs = [\"middle.range\"]\noutput_bits = 1\nrules = \"cover\"\n");
  scenario_should_fail(t, where(t, "\"unused\""), "module 'near' has rules = \"cover\"");
}

TEST_CASE("dsl modules: message = action_and_condition widens what a thinker tells the combiner", "[dsl]") {
  const std::string t = replace(kHead + kModules + kSession, "inputs = [\"middle.range\"]\noutput_bits = 1\n",
                                "inputs = [\"middle.range\"]\noutput_bits = 1\nmessage = \"action_and_condition\"\n");
  const auto r = load_scenario(t, "s.toml");
  for (const auto& e : r.errors) FAIL(e.to_string());
  REQUIRE(r.ok());
  const ScenarioModel& m = *r.value;
  CHECK(m.arch.modules[0].message == Message::action_and_condition);
  CHECK(m.arch.condition_bits(2) == (1 + 3) + 1); // near's action and its 3-bit range, then look's action
  CHECK(m.interpretation(2, 0b10111, 0b01) == "If near says 1011 and look says 1, cw, back");
  const std::string bad = replace(t, "\"action_and_condition\"", "\"action_and_conditon\"");
  scenario_should_fail(bad, where(bad, "\"action_and_conditon\""), "did you mean 'action_and_condition'?");
}

TEST_CASE("dsl modules: delegate needs modules the driver reads that can move the robot", "[dsl]") {
  const auto with = [](const std::string& extra) {
    return replace(kHead + kModules + kSession, "trials = 2\n", "trials = 2\n" + extra);
  };
  const std::string none = with("delegate = 0.3\n");
  scenario_should_fail(none, where(none, "0.3"), "no module the driving module reads has actions");
  const std::string alone = with("delegates = [\"near\"]\n");
  scenario_should_fail(alone, where(alone, "delegates = [", 12), "delegates goes with delegate");
  const std::string named = with("delegate = 0.3\ndelegates = [\"near\"]\n");
  scenario_should_fail(named, where(named, "delegates = [", 13), "module 'near' has no actions");
  const std::string out_of_range = with("delegate = 1.5\n");
  scenario_should_fail(out_of_range, where(out_of_range, "1.5"), "out of range");
  // A thinker with its own table can be delegated to; by default every such module the driver reads.
  std::string ok = replace(with("delegate = 0.25\n"), "inputs = [\"middle.range\"]\noutput_bits = 1\n",
                           "inputs = [\"middle.range\"]\nactions = [\"translation\"]\n");
  const auto r = load_scenario(ok, "s.toml");
  for (const auto& e : r.errors) FAIL(e.to_string());
  REQUIRE(r.ok());
  CHECK(r.value->learning[0].delegate == 0.25);
  CHECK(r.value->learning[0].delegates == std::vector<std::uint32_t>{0});
}

TEST_CASE("dsl modules: [expert] describes the driver over its raw sensor bits, with * in action labels", "[dsl]") {
  const std::string expert = "\n[expert]\nrules = [ { condition = \"###1\", action = \"ccw*\" }, "
                             "{ condition = \"####\", action = \"*, fwd\" } ]\n";
  const auto r = load_scenario(kHead + kModules + kSession + expert, "s.toml");
  for (const auto& e : r.errors) FAIL(e.to_string());
  REQUIRE(r.ok());
  const ScenarioModel& m = *r.value;
  CHECK(m.expert_module == 2);
  REQUIRE(m.expert.size() == 2);
  CHECK(m.expert[0].condition.length == 4); // near's middle.range (3 bits), then look's middle.goal2
  const auto labels = [&](const ExpertRule& rule) {
    std::vector<std::string> out;
    for (const auto a : rule.actions) out.push_back(m.arch.modules[2].actions->label(a));
    return out;
  };
  CHECK(labels(m.expert[0]) == std::vector<std::string>{"ccw, fwd", "ccw, back"});
  CHECK(labels(m.expert[1]) == std::vector<std::string>{"cw, fwd", "ccw, fwd"});
}

TEST_CASE("dsl modules: an [expert] condition is as wide as the driver's raw sensors, and a label must match",
          "[dsl]") {
  const std::string t =
      kHead + kModules + kSession + "\n[expert]\nrules = [ { condition = \"##\", action = \"*\" } ]\n";
  scenario_should_fail(t, where(t, "\"##\""), "condition \"##\" must be 4 characters of 0, 1 or #");
  const std::string u =
      kHead + kModules + kSession + "\n[expert]\nrules = [ { condition = \"####\", action = \"fly*\" } ]\n";
  scenario_should_fail(u, where(u, "\"fly*\""), "expert action \"fly*\" matches no action label");
}

TEST_CASE("dsl modules: an empty [[sessions]] or [[modules]] array is an error where it is written", "[dsl]") {
  // At the top: after a table header, `sessions = []` would belong to that table.
  const std::string top = "sessions = []\n" + kHead + kModules;
  scenario_should_fail(top, where(top, "[]"), "[[sessions]] is empty: a scenario needs at least one session");
  const std::string none = "modules = []\n" + kHead + kSession;
  scenario_should_fail(none, where(none, "[]"), "[[modules]] is empty: a scenario needs at least one learning module");
}
