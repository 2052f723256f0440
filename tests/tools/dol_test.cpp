// The distributed learners at scenario level: modular shaping's frozen thinkers, saved rule
// bases, the thesis's comparison of the three architectures, and the sweep.
#include "../scratch_dir.hpp"
#include "dqlcs/app/running/rule_file.hpp"

#include "dqlcs/app/measure/sweep.hpp"
#include "dqlcs/app/timing/cycle_timing.hpp"
#include "dqlcs/core/stats.hpp"
#include "test_support.hpp"
#include <fmt/format.h>

#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

using namespace dqlcs;

TEST_CASE("modular shaping: a frozen thinker's Q-values are bit-identical before and after the combiner session",
          "[tools]") {
  const auto m = test::shipped("scenarios/thesis/seek_goal_modular.toml", 4);
  DqlcsAgent agent = app::make_agent(m);
  devices::RobotWorld world(m.world);
  const std::uint32_t seek_first = m.plan.span(2).first,
                      seek_last = m.plan.span(2).second; // clang 14 cannot capture a structured binding
  std::vector<std::vector<Classifier>> before;
  run_experiment(world, agent, m.plan, [&](const TrialRecord& t) {
    if (t.trial == seek_first - 1)
      for (const auto& q : agent.learners()) before.push_back(q.rules().rules());
  });
  REQUIRE(before.size() == 3);
  for (std::uint32_t u = 0; u < 2; ++u) { // approach and locate: frozen in "seek"
    const auto& after = agent.learners()[u].rules().rules();
    REQUIRE(after.size() == before[u].size());
    for (std::size_t i = 0; i < after.size(); ++i) {
      CHECK(std::memcmp(&after[i].q, &before[u][i].q, sizeof(double)) == 0);
      CHECK(after[i].visits == before[u][i].visits);
    }
  }
  // The combiner learned in "seek", and only there.
  std::uint64_t combiner_visits_before = 0, combiner_visits_after = 0;
  for (const auto& c : before[2]) combiner_visits_before += c.visits;
  for (const auto& c : agent.learners()[2].rules().rules()) combiner_visits_after += c.visits;
  CHECK(combiner_visits_before == 0);
  CHECK(combiner_visits_after > 0);
  CHECK(seek_last == m.plan.trials());
}

TEST_CASE("rules: load then save without learning gives the same file - and the same decisions", "[tools]") {
  const auto trained = test::shipped("scenarios/thesis/approach_goal.toml", 1);
  const auto first = app::run_scenario(trained);
  const std::string saved = app::save_rules(trained, *first.agent);

  auto frozen = test::shipped("scenarios/thesis/approach_goal.toml", 2);
  frozen.arch.modules[0].params.learning = false;
  auto loaded = app::load_rules(saved, "saved.rules", frozen);
  for (const auto& e : loaded.errors) FAIL(e.to_string());
  REQUIRE(loaded.ok());
  app::RunSettings s;
  s.start_from = &*loaded.value;
  s.trajectory = true;
  const auto replay1 = app::run_scenario(frozen, s);
  CHECK(app::save_rules(frozen, *replay1.agent) == saved);

  auto reloaded = app::load_rules(app::save_rules(frozen, *replay1.agent), "again.rules", frozen);
  REQUIRE(reloaded.ok());
  s.start_from = &*reloaded.value;
  const auto replay2 = app::run_scenario(frozen, s);
  CHECK(replay2.trajectory_csv == replay1.trajectory_csv);
  CHECK(app::trials_csv(replay2) == app::trials_csv(replay1));
  // A trained policy, replayed without learning, does better than the untrained start did.
  CHECK(mean_cycles(replay1.trials, 1, 10) < mean_cycles(first.trials, 1, 10));
}

namespace {
void rules_should_fail(const std::string& text, std::uint32_t line, std::uint32_t col, const std::string& words) {
  const auto m = test::shipped("scenarios/thesis/seek_goal_modular.toml", 1);
  const auto r = app::load_rules(text, "r.rules", m);
  REQUIRE_FALSE(r.ok());
  INFO(r.errors.front().to_string());
  CHECK(r.errors.front().loc.line == line);
  CHECK(r.errors.front().loc.column == col);
  CHECK(r.errors.front().message.find(words) != std::string::npos);
}
} // namespace

TEST_CASE("rules: a bad rule file is an error at its line and column", "[tools]") {
  const std::string head = "# dqlcs-rules 1\nmodule,classifier,condition,action,q,visits\n";
  rules_should_fail("dqlcs rules\n", 1, 1, "not a dqlcs rule file");
  rules_should_fail(head + "approch,1,000,00,0,0\n", 3, 1,
                    "no module of scenario 'seek_goal_modular' is named 'approch'");
  rules_should_fail(head + "approach,1,0000,00,0,0\n", 3, 12, "3-bit conditions");
  rules_should_fail(head + "approach,1,000,0#,0,0\n", 3, 16, "2-bit actions of 0 and 1");
  rules_should_fail(head + "approach,1,000,00,-1,0\n", 3, 19, "q must be a number from 0 to 1e30");
  rules_should_fail(head + "approach,1,000,00,abc,0\n", 3, 19, "q must be a number from 0 to 1e30");
  rules_should_fail(head + "approach,1,000,00,1e308,0\n", 3, 19, "q must be a number from 0 to 1e30"); // #31
  rules_should_fail(head + "approach,2,000,00,0,0\n", 3, 10, "classifier number must be 1");
  rules_should_fail(head + "approach,1,000,00,0\n", 3, 1, "a row has 6 fields");
  rules_should_fail(head + "approach,1,000,00,0,0\n", 3, 1, "keeps all 32 rules, the file has 1");
  rules_should_fail("", 1, 1, "the file has no header line and no rules");
  rules_should_fail(head + "approach,1,###,00,0,0\n", 3, 12, "\"###\" is not exact");
  rules_should_fail(head + "approach,1,000,00,0,0\napproach,2,000,00,0,0\n", 4, 12,
                    "already has a classifier \"000\" -> \"00\"");
}

TEST_CASE("rules: dqlcs rules stops at a bad row of any table, at its line, whatever the file is named", "[tools]") {
  namespace fs = std::filesystem;
  const fs::path dir = test::scratch_dir("dqlcs-rules-print-test");
  fs::create_directories(dir);
  const auto print = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    std::vector<std::string> errors;
    const std::string out = app::print_rule_tables((dir / name).string(), errors);
    return std::pair{out, errors};
  };
  auto [out, errors] = print("bad.csv", "classifier,condition,action,q\n1,000,00,2.5\n2,0\n3,001,00,1\n");
  REQUIRE(errors.size() == 1);
  CHECK(errors[0] ==
        (dir / "bad.csv").string() +
            ":3:1: error: a row has 2 fields, the header 4 (the table is "
            "printed up to here)");
  CHECK(out.find("Rule table of module 'bad'") != std::string::npos);
  CHECK(out.find("2.50") != std::string::npos);
  std::tie(out, errors) = print("q.rules",
                                "# dqlcs-rules 1\n# scenario: x\nmodule,classifier,condition,action,q,"
                                "visits\nm,1,000,00,nan,0\n");
  REQUIRE(errors.size() == 1);
  CHECK(errors[0].find("q.rules:4:1: error: q \"nan\" is not a finite number") != std::string::npos);
  std::tie(out, errors) = print("big.rules",
                                "# dqlcs-rules 1\n# scenario: x\nmodule,classifier,condition,action,q,"
                                "visits\nm,1,000,00,1e308,0\n");
  REQUIRE(errors.size() == 1);
  CHECK(errors[0].find("big.rules:4:1: error: q \"1e308\" is not a finite number within +-1e30") != std::string::npos);
  std::tie(out, errors) = print("c.csv", "classifier,condition,action,q\n1,0x1,00,1\n");
  REQUIRE(errors.size() == 1);
  CHECK(errors[0].find(":2:1: error: condition \"0x1\" is not a string of 0, 1 and #") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("rules: dqlcs rules prints each module's table with the best rules marked and what thinkers feed",
          "[tools]") {
  namespace fs = std::filesystem;
  const auto m = test::shipped("scenarios/thesis/holistic.toml", 1);
  const auto r = app::run_scenario(m);
  const fs::path dir = test::scratch_dir("dqlcs-rules-print");
  fs::remove_all(dir);
  app::write_output_set(dir.string(), app::output_files(m, r, false));
  std::vector<std::string> errors;
  const std::string text = app::print_rule_tables(dir.string(), errors);
  CHECK(errors.empty());
  CHECK(text.find("Rule table of module 'approach'") != std::string::npos);
  CHECK(text.find("Rule table of module 'combiner'") != std::string::npos);
  CHECK(text.find("-> feeds combiner #1-64") != std::string::npos);
  CHECK(text.find("If approach says 00 and locate says 00,") != std::string::npos);
  fs::remove_all(dir);
}

// The three architectures of §6 over 300 seeds (the final session's last-20 mean cycles, median
// [IQR]), measured when written with `dqlcs compare ... --seeds 1-300`: monolithic 19.23
// [15.90-22.51], holistic 43.12 [40.77-45.25], modular 23.83 [14.88-33.36]. Monolithic vs
// holistic p = 1e-99, A12 0.000; modular vs holistic p = 7e-69, A12 0.086; modular vs monolithic
// p = 7.5e-08, A12 0.627 (monolithic fewer cycles). The thesis ranks modular first; at this scale
// it is not: the thinkers' frozen messages alias states (see seek_goal_modular.toml). The test
// pins what the data show, the holding claims and the failing one; a change that flips any of
// them has changed the learning and must say so.
TEST_CASE("thesis §6.4 over 300 seeds: monolithic and modular beat holistic, and modular does not beat monolithic",
          "[thesis]") {
  std::vector<dsl::ScenarioModel> models;
  for (const char* f : {"scenarios/thesis/monolithic.toml", "scenarios/thesis/holistic.toml",
                        "scenarios/thesis/seek_goal_modular.toml"})
    models.push_back(test::shipped(f, 1));
  std::vector<std::uint64_t> seeds;
  for (std::uint64_t s = 1; s <= 300; ++s) seeds.push_back(s);
  app::SweepSettings st;
  st.jobs = 2;
  st.bootstrap = 10;
  const auto rows = app::sweep(models, seeds, st);
  INFO(app::format_sweep(rows, st, app::Format::text));
  const auto last20 = [&](std::size_t i) {
    return column_values(rows[i], app::metric_column(rows[i].model, st.metrics, "last20"));
  };
  const auto mono = last20(0), holistic = last20(1), modular = last20(2);
  const auto mono_vs_holistic = mann_whitney(mono, holistic);
  const auto modular_vs_holistic = mann_whitney(modular, holistic);
  const auto modular_vs_mono = mann_whitney(modular, mono);
  CHECK(mono_vs_holistic.p < 1e-6);
  CHECK(mono_vs_holistic.a12 < 0.1); // monolithic fewer cycles in over 90% of pairs
  CHECK(modular_vs_holistic.p < 1e-6);
  CHECK(modular_vs_holistic.a12 < 0.25);
  CHECK(summarize(modular).median > summarize(mono).median); // the thesis's ranking fails here
  CHECK(modular_vs_mono.a12 > 0.5);
}

TEST_CASE("sweep: every output file is the same for one thread and for three", "[tools]") {
  std::vector<dsl::ScenarioModel> models{test::shipped("scenarios/thesis/locate_goal.toml", 1),
                                         test::shipped("scenarios/examples/peer.toml", 1)};
  const std::vector<std::uint64_t> seeds{3, 1, 4, 1, 5};
  app::SweepSettings one, three;
  one.jobs = 1;
  three.jobs = 3;
  one.metrics.last = three.metrics.last = 10;
  const auto a = app::sweep(models, seeds, one);
  const auto b = app::sweep(models, seeds, three);
  REQUIRE(a.size() == 2);
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto fa = app::sweep_files(a[i], one);
    const auto fb = app::sweep_files(b[i], three);
    REQUIRE(fa.size() == fb.size());
    for (std::size_t k = 0; k < fa.size(); ++k) {
      INFO(fa[k].first);
      CHECK(fa[k].second == fb[k].second);
    }
  }
  CHECK(app::format_sweep(a, one, app::Format::csv) == app::format_sweep(b, three, app::Format::csv));
  std::string error;
  CHECK(app::parse_seeds("1-3,7", error) == std::vector<std::uint64_t>{1, 2, 3, 7});
  CHECK(app::parse_seeds("3-1", error).empty());
  CHECK(error.find("3-1 ends before it starts") != std::string::npos);
  CHECK(app::parse_seeds("x", error).empty());
  // The top of the range: 2^63 - 1 is a seed, 2^64 - 1 is not, and nothing wraps.
  CHECK(app::parse_seeds("9223372036854775806-9223372036854775807", error) ==
        std::vector<std::uint64_t>{9223372036854775806ULL, 9223372036854775807ULL});
  CHECK(app::parse_seeds("18446744073709551615", error).empty());
  CHECK(app::parse_seeds("1-1000000,1000001", error).empty());
  CHECK(error.find("too many seeds") != std::string::npos);
}

TEST_CASE("reward vector: a thinker is charged only the penalty terms routed to it", "[tools]") {
  const auto m = test::shipped("scenarios/examples/reward_vector.toml", 1);
  app::RunSettings s;
  s.trajectory = true;
  auto small = m;
  small.plan.resize(5);
  const auto r = app::run_scenario(small, s);
  std::istringstream in(r.trajectory_csv);
  std::string line;
  std::getline(in, line);
  std::size_t checked = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    if (f[2] != "approach" || f[6] == "estop") continue;
    // The approach thinker's next condition is the range: its cost is 10 × that range, nothing else.
    CHECK(std::strtod(f[5].c_str(), nullptr) == 10.0 * std::stoi(f[6], nullptr, 2));
    ++checked;
  }
  CHECK(checked > 20);
}

TEST_CASE("peer and three-layer examples run and reproduce themselves", "[tools]") {
  for (const char* f : {"scenarios/examples/peer.toml", "scenarios/examples/three_layers.toml"}) {
    auto m = test::shipped(f, 2);
    m.plan.resize(10);
    const auto a = app::run_scenario(m);
    const auto b = app::run_scenario(m);
    CHECK(app::trials_csv(a) == app::trials_csv(b));
    CHECK(a.trials.size() == 10);
  }
}

TEST_CASE("trajectory: a combiner's rows carry the raw sensors and each thinker's string behind its condition",
          "[tools]") {
  auto m = test::shipped("scenarios/thesis/seek_goal_modular.toml", 3);
  app::RunSettings s;
  s.trajectory = true;
  const auto r = app::run_scenario(m, s);
  std::istringstream in(r.trajectory_csv);
  std::string line;
  std::getline(in, line);
  CHECK(line == "trial,cycle,module,condition,action,cost,next_condition,terminal,q_before,q_after,sensors,inputs");
  std::map<std::string, std::set<std::string>> stands_for; // combiner condition -> raw sensor strings
  std::size_t combiner_rows = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    if (f.size() == 11) f.emplace_back(); // an empty last field
    REQUIRE(f.size() == 12);
    if (f[2] != "combiner") {
      CHECK(f[10] == f[3]); // a thinker of sensors alone: the raw bits are its condition
      CHECK(f[11].empty());
      continue;
    }
    ++combiner_rows;
    // "approach=ab locate=cd": the combiner's condition is the thinkers' strings, in input order.
    const auto a = f[11].find("approach="), l = f[11].find(" locate=");
    REQUIRE(a == 0);
    REQUIRE(l != std::string::npos);
    CHECK(f[3] == f[11].substr(9, l - 9) + f[11].substr(l + 8));
    CHECK(f[10].size() == 6); // 3 range bits for approach, 3 goal bits for locate
    stands_for[f[3]].insert(f[10]);
  }
  CHECK(combiner_rows > 100);
  // The frozen thinkers alias: some combiner condition stands for more than one sensor state.
  std::size_t widest = 0;
  for (const auto& [cond, raw] : stands_for) widest = std::max(widest, raw.size());
  CHECK(widest > 1);
}

TEST_CASE("rules: a rule base of another scenario gives one error a module, not one a classifier", "[tools]") {
  const auto mono = test::shipped("scenarios/thesis/monolithic.toml", 1);
  std::string text = "# dqlcs-rules 1\nmodule,classifier,condition,action,q,visits\n";
  for (int i = 1; i <= 1024; ++i) text += fmt::format("monolithic,{},000,00,0,0\n", i); // 3-bit conditions: wrong
  const auto r = app::load_rules(text, "other.rules", mono);
  REQUIRE(r.errors.size() == 2);
  CHECK(r.errors[0].message.find("6-bit conditions") != std::string::npos);
  CHECK(r.errors[1].message == "1023 more rows of module 'monolithic' not read after its first error (line 3)");
  CHECK(r.errors[1].loc.line == 4);
}

TEST_CASE("the modular examples are seek_goal_modular with one choice changed, run for run", "[tools]") {
  const std::vector<std::pair<const char*, dsl::Override>> examples = {
      {"scenarios/examples/modular_unused_strings.toml", {"sessions.seek.frozen_ties", "unused"}},
      {"scenarios/examples/modular_locate_message.toml", {"modules.locate.message", "action_and_condition"}},
  };
  for (const auto& [file, choice] : examples) {
    const auto example = test::shipped(file, 4);
    const auto variant = test::shipped("scenarios/thesis/seek_goal_modular.toml", 4, {choice});
    const auto thesis = test::shipped("scenarios/thesis/seek_goal_modular.toml", 4);
    const auto a = app::run_scenario(example);
    const auto b = app::run_scenario(variant);
    CHECK(app::trials_csv(a) == app::trials_csv(b));
    CHECK(app::trials_csv(a) != app::trials_csv(app::run_scenario(thesis))); // the choice matters
  }
}

TEST_CASE("rules: with frozen_ties = \"unused\" the best column marks the string a frozen thinker sends", "[tools]") {
  const auto m = test::shipped("scenarios/examples/modular_unused_strings.toml", 3);
  const auto r = app::run_scenario(m);
  const ModuleLearner& approach = r.agent->learners()[0];
  REQUIRE(approach.qlcs().params().ties == TieBreak::unused_string);
  const RuleBase& rb = approach.rules();
  const std::vector<bool> sent = app::best_of_condition(approach);
  const std::vector<bool> lowest = app::best_of_condition(rb);
  std::size_t own = 0;
  for (std::uint32_t state = 0; state < 8; ++state) { // the approach thinker's 3-bit ranges
    const auto string = approach.qlcs().own_string(state);
    for (std::size_t i = 0; i < rb.size(); ++i) {
      if (rb[i].condition.bits != state) continue;
      INFO("condition " << rb[i].condition.to_string() << " action " << rb[i].action);
      CHECK(sent[i] == (string ? rb[i].action == *string : bool(lowest[i])));
    }
    own += string.has_value();
  }
  CHECK(own >= 1); // the never-trained goal state has a string of its own
  // The rule table says the same, and a thesis scenario's (ties first) is unchanged.
  const auto csv = app::rules_csv(m, *r.agent, 0);
  std::size_t line = 0, marked = 0;
  for (std::size_t at = csv.find('\n') + 1; at < csv.size(); at = csv.find('\n', at) + 1, ++line) {
    const auto fields = csv.substr(at, csv.find('\n', at) - at);
    std::size_t comma = 0;
    for (int k = 0; k < 5; ++k) comma = fields.find(',', comma) + 1;
    const bool best = fields[comma] == '1';
    CHECK(best == bool(sent[line]));
    marked += best;
  }
  CHECK(marked == 8); // one rule a condition
  const auto thesis = test::shipped("scenarios/thesis/seek_goal_modular.toml", 3);
  const auto t = app::run_scenario(thesis);
  CHECK(app::best_of_condition(t.agent->learners()[0]) == app::best_of_condition(t.agent->learners()[0].rules()));
}
