#include "dqlcs/app/measure/compare.hpp"
#include "dqlcs/app/measure/sweep.hpp"
#include "dqlcs/app/running/group.hpp"
#include "dqlcs/app/timing/cycle_timing.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace dqlcs;
using dqlcs::test::shipped;

namespace {

std::string file_of(const std::vector<std::pair<std::string, std::string>>& files, const std::string& name) {
  for (const auto& [n, text] : files)
    if (n == name) return text;
  FAIL("no " + name);
  return {};
}

/// summary.json without the lines that name the scenario file's bytes.
std::string without_provenance(const std::string& json) {
  std::string out;
  std::size_t at = 0;
  while (at < json.size()) {
    const std::size_t end = json.find('\n', at);
    const std::string line = json.substr(at, end - at);
    if (line.find("\"sha256\"") == std::string::npos && line.find("\"file\"") == std::string::npos) out += line + "\n";
    at = end == std::string::npos ? json.size() : end + 1;
  }
  return out;
}

} // namespace

TEST_CASE("group: the group runner with one robot gives the robot alone's trials and rules", "[tools]") {
  const dsl::ScenarioModel alone = shipped("scenarios/thesis/approach_goal.toml", 7);
  dsl::ScenarioModel group = alone;
  group.robots.push_back({"curly", alone.world.starts, std::nullopt, std::nullopt});
  const app::RunResult r = app::run_scenario(alone);
  const auto runs = app::run_group(group).members;
  REQUIRE(runs.size() == 1);
  REQUIRE(runs[0].trials.size() == r.trials.size());
  for (std::size_t i = 0; i < r.trials.size(); ++i) {
    const auto& a = r.trials[i];
    const auto& b = runs[0].trials[i].record;
    CHECK(a.trial == b.trial);
    CHECK(a.result.cycles == b.result.cycles);
    CHECK(a.result.outcome == b.result.outcome);
    CHECK(a.result.duration == b.result.duration);
    CHECK(a.result.cost == b.result.cost);
  }
  CHECK(app::rules_csv(alone, *r.agent, 0) == app::rules_csv(group, *runs[0].agent, 0));
  CHECK(app::counters_json(r.counters) == app::counters_json(runs[0].counters));
}

TEST_CASE("group: a scenario with one of [[robots]] writes exactly the robot alone's outputs", "[tools]") {
  const std::string path = std::string(DQLCS_SOURCE_DIR) + "/scenarios/thesis/approach_goal.toml";
  const std::string text = dqlcs::test::read_file(path) + "\n[[robots]]\nname = \"curly\"\n";
  auto loaded = dsl::load_scenario(text, path);
  for (const auto& e : loaded.errors) FAIL(e.to_string());
  REQUIRE(loaded.ok());
  dsl::ScenarioModel one = *loaded.value;
  one.file = "scenarios/thesis/approach_goal.toml";
  one.set_seed(7);
  const dsl::ScenarioModel alone = shipped("scenarios/thesis/approach_goal.toml", 7);
  const auto a = app::output_files(alone, app::run_scenario(alone), false);
  const auto b = app::output_files(one, app::run_scenario(one), false);
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    INFO(a[i].first);
    CHECK(a[i].first == b[i].first);
    if (a[i].first == "summary.json")
      CHECK(without_provenance(a[i].second) == without_provenance(b[i].second));
    else
      CHECK(a[i].second == b[i].second);
  }
}

TEST_CASE("group: three robots run deterministically, a row per robot a group trial, sharing counted", "[tools]") {
  const dsl::ScenarioModel m = shipped("scenarios/examples/gaff_three_robots.toml", 3);
  REQUIRE(m.robots.size() == 3);
  const auto files1 = app::group_output_files(m, app::run_group(m));
  const auto files2 = app::group_output_files(m, app::run_group(m));
  REQUIRE(files1.size() == 6); // trials, three rule tables, summary, learning curve
  CHECK(files1 == files2);
  CHECK(files1[1].first == "rules-a-monolithic.csv");
  CHECK(files1[3].first == "rules-c-monolithic.csv");
  const std::string trials = file_of(files1, "trials.csv");
  CHECK(trials.rfind(std::string(app::kGroupTrialsCsvHeader), 0) == 0);
  CHECK(trials.find("\n1,a,1,main,left sees,") != std::string::npos);
  CHECK(trials.find("\n1,b,1,main,left sees,") != std::string::npos);
  CHECK(trials.find("\n100,c,100,main,left sees,") != std::string::npos);
  // The robots differ: each has its own streams and learner.
  const std::string summary = file_of(files1, "summary.json");
  CHECK(summary.find("\"sharing\": {\"at_trial_end\": true, \"every_cycles\": 0, \"best\": 8") != std::string::npos);
  // Each robot broadcast 8 classifiers a trial (once it had visited 8), and every frame got through.
  CHECK(summary.find("\"collisions\": 0, \"lost\": 0") != std::string::npos);
  CHECK(summary.find("\"format\": \"dqlcs-group-summary/1\"") != std::string::npos);
  CHECK(summary.find("\"group_trials\": 100") != std::string::npos);
  const auto again = app::run_group(m);
  CHECK(app::rules_csv(m, *again.members[0].agent, 0) != app::rules_csv(m, *again.members[1].agent, 0));
}

TEST_CASE("group: a robot that is down sits its trials out and the others carry on", "[tools]") {
  const dsl::ScenarioModel m = shipped("scenarios/examples/gaff_three_robots.toml", 3,
                                       {{"robots.b.down.from_trial", "20"}, {"robots.b.down.to_trial", "39"}});
  const auto group = app::run_group(m);
  const auto& runs = group.members;
  CHECK(runs[0].trials.size() == 100);
  REQUIRE(runs[1].trials.size() == 80);
  CHECK(runs[2].trials.size() == 100);
  // b's own count goes on where it stopped: its 20th trial is group trial 40.
  CHECK(runs[1].trials[18].group_trial == 19);
  CHECK(runs[1].trials[19].group_trial == 40);
  CHECK(runs[1].trials[19].robot_trial == 20);
  const std::string trials = app::group_trials_csv(m, group);
  CHECK(trials.find("\n25,b,") == std::string::npos);
  CHECK(trials.find("\n40,b,20,") != std::string::npos);
  CHECK(app::group_summary_json(m, group).find("\"down\": {\"from_trial\": 20, \"to_trial\": 39}") !=
        std::string::npos);
}

TEST_CASE("group: a sweep measures the group's [measure] robot", "[tools]") {
  dsl::ScenarioModel m = shipped("scenarios/examples/gaff_three_robots.toml", 1);
  m.plan.resize(12);
  app::SweepSettings settings;
  settings.bootstrap = 0;
  const auto sweeps = app::sweep({m}, {1, 2}, settings);
  const auto runs = app::run_group(m).members;
  REQUIRE(sweeps.size() == 1);
  // The first seed's example curve is robot a's.
  std::vector<std::uint32_t> a;
  for (const auto& t : runs[0].trials) a.push_back(t.record.result.cycles);
  CHECK(sweeps[0].example_cycles == a);
  dsl::ScenarioModel mb = m;
  mb.measured = 1;
  std::vector<std::uint32_t> b;
  for (const auto& t : runs[1].trials) b.push_back(t.record.result.cycles);
  CHECK(app::sweep({mb}, {1}, settings)[0].example_cycles == b);
  CHECK(a != b);
}

TEST_CASE("group: a sweep and a comparison measure a robot that was down, its down trials left out and said so",
          "[tools]") {
  dsl::ScenarioModel m = shipped("scenarios/examples/gaff_three_robots.toml", 1,
                                 {{"robots.b.down.from_trial", "5"}, {"robots.b.down.to_trial", "8"}});
  m.plan.resize(12);
  m.measured = 1; // robot b
  app::SweepSettings settings;
  settings.bootstrap = 0;
  const auto sweeps = app::sweep({m}, {1, 2}, settings);
  REQUIRE(sweeps.size() == 1);
  const auto& s = sweeps[0];
  CHECK(s.left_out == 8); // trials 5-8 in each of two seeds
  // The curve: no seed at trials 5-8, both elsewhere.
  CHECK(s.curve[3].cycles.n() == 2);
  CHECK(s.curve[4].cycles.n() == 0);
  CHECK(s.curve[7].cycles.n() == 0);
  CHECK(s.curve[8].cycles.n() == 2);
  // The metrics count the 8 trials b ran, from its own cycles.
  const auto runs = app::run_group(m).members;
  REQUIRE(runs[1].trials.size() == 8);
  double cycles = 0.0;
  for (const auto& t : runs[1].trials) cycles += t.record.result.cycles;
  const int trials = app::metric_column(m, settings.metrics, "total_trials");
  const int total = app::metric_column(m, settings.metrics, "total_cycles");
  CHECK(app::column_values(s, trials)[0] == 8.0);
  CHECK(app::column_values(s, total)[0] == cycles);
  CHECK(app::left_out_note(s).find("robot 'b', the one measured, was down for 8 of its 24 trials over 2 seeds") !=
        std::string::npos);
  const auto files = app::sweep_files(s, settings);
  const auto curve = std::find_if(files.begin(), files.end(), [](const auto& f) { return f.first == "curve.csv"; });
  REQUIRE(curve != files.end());
  CHECK(curve->second.find("\n5,main,left sees,0,,,,,,,,,,\n") != std::string::npos);
  const auto c = app::compare({s, s}, settings, "total_trials", 0);
  REQUIRE(c.notes.size() == 2);
  CHECK(app::format_comparison(c, app::Format::text).find("left out of its metrics") != std::string::npos);
}

TEST_CASE("group: a comparison of groups is the same whatever the number of threads", "[tools]") {
  dsl::ScenarioModel with = shipped("scenarios/examples/gaff_three_robots.toml", 1);
  dsl::ScenarioModel without = shipped("scenarios/examples/gaff_three_robots.toml", 1,
                                       {{"sharing.at_trial_end", "false"}, {"scenario.name", "alone"}});
  with.plan.resize(15);
  without.plan.resize(15);
  const std::vector<std::uint64_t> seeds{1, 2, 3, 4, 5, 6};
  app::SweepSettings one, two;
  one.jobs = 1;
  two.jobs = 2;
  one.bootstrap = two.bootstrap = 20;
  one.metrics.last = two.metrics.last = 5;
  const auto c1 = app::compare(app::sweep({with, without}, seeds, one), one, "last5", 100);
  const auto c2 = app::compare(app::sweep({with, without}, seeds, two), two, "last5", 100);
  CHECK(app::format_comparison(c1, app::Format::csv) == app::format_comparison(c2, app::Format::csv));
  CHECK(c1.scenarios[0].values != c1.scenarios[1].values); // sharing changed robot a's runs
}

TEST_CASE("group: in separate arenas without sharing, robot a runs exactly as the robot alone", "[tools]") {
  const dsl::ScenarioModel alone = shipped("scenarios/thesis/monolithic.toml", 4);
  dsl::ScenarioModel m = shipped("scenarios/examples/gaff_three_robots.toml", 4,
                                 {{"group.arena", "separate"}, {"sharing.at_trial_end", "false"}});
  CHECK_FALSE(m.shared_arena);
  const app::RunResult r = app::run_scenario(alone);
  const auto g = app::run_group(m);
  REQUIRE(g.members[0].trials.size() == r.trials.size());
  for (std::size_t i = 0; i < r.trials.size(); ++i) {
    CHECK(g.members[0].trials[i].record.result.cycles == r.trials[i].result.cycles);
    CHECK(g.members[0].trials[i].record.result.duration == r.trials[i].result.duration);
  }
  CHECK(app::rules_csv(alone, *r.agent, 0) == app::rules_csv(m, *g.members[0].agent, 0));
  // Sharing over the bus, still in separate arenas: robot a's runs change.
  const auto shared =
      app::run_group(shipped("scenarios/examples/gaff_three_robots.toml", 4, {{"group.arena", "separate"}}));
  CHECK(app::rules_csv(m, *shared.members[0].agent, 0) != app::rules_csv(alone, *r.agent, 0));
  CHECK(shared.bus.delivered > 0);
}

TEST_CASE("group: bucket-brigade robots share their strongest classifiers, and each economy's books balance",
          "[tools]") {
  const dsl::ScenarioModel m = shipped("scenarios/examples/gaff_bba.toml", 5);
  const auto group = app::run_group(m);
  REQUIRE(group.members.size() == 3);
  for (const auto& r : group.members) {
    INFO(r.name);
    CHECK(r.sharing.offered > 0);
    CHECK(r.sharing.received == 2 * r.sharing.offered); // two others, nothing lost
    CHECK(r.sharing.merged > 0);
    CHECK(r.sharing.unmatched == 0); // every robot lists every rule: each one sent has its match
    const BucketBrigade& e = r.agent->learners()[0].bba().economy();
    const auto g = e.ledger();
    CHECK(g.shared != 0.0);
    // strength now = start + payoff − taxes − paid for detector messages + born − died + shared
    const double books = g.start + g.payoff - g.taxes - g.to_detectors + g.born - g.died + g.shared;
    CHECK(e.total_strength() == Approx(books).epsilon(1e-9));
  }
  // The frames are bucket-brigade classifiers': 8 + 4 + (2 + 12) + 8 + 1 + 64 = 99 bits, + 48 overhead.
  CHECK(group.bus.bytes == group.bus.frames * 19);
  const std::string summary = app::group_summary_json(m, group);
  CHECK(summary.find("\"learner\": \"bba\", \"economy\"") != std::string::npos);
  CHECK(summary.find("\"shared\": ") != std::string::npos);
}

TEST_CASE("group: a robot down for a span of the group's clock breaks down in the trial running then, sits out the "
          "trials that start in it, and comes back",
          "[tools]") {
  const dsl::ScenarioModel m = shipped("scenarios/examples/gaff_three_robots.toml", 7,
                                       {{"robots.b.down.from_s", "3000"}, {"robots.b.down.to_s", "9000"}});
  const auto group = app::run_group(m);
  const auto& a = group.members[0].trials;
  const auto& b = group.members[1].trials;
  REQUIRE(a.size() == 100);
  // The group's clock at each group trial's start.
  REQUIRE(group.lengths.size() == 100);
  std::vector<double> start(101, 0.0);
  for (std::uint32_t g = 1; g < 100; ++g) start[g + 1] = start[g] + group.lengths[g - 1].seconds();
  std::size_t breakdowns = 0;
  std::vector<std::uint32_t> ran;
  for (const auto& t : b) {
    ran.push_back(t.group_trial);
    if (t.record.result.outcome != Outcome::breakdown) continue;
    ++breakdowns;
    // Cut short at 3000 s: it began before and would have run past it.
    CHECK(start[t.group_trial] < 3000.0);
    CHECK(start[t.group_trial] + t.record.result.duration.seconds() == Approx(3000.0).margin(1e-6));
    CHECK(t.sharing.offered == 0);
  }
  CHECK(breakdowns == 1);
  for (std::uint32_t g = 1; g <= 100; ++g) {
    const bool in = std::find(ran.begin(), ran.end(), g) != ran.end();
    // It sits out every group trial that starts in [3000, 9000) s, and only those.
    CHECK(in == (start[g] < 3000.0 || start[g] >= 9000.0 - 1e-9));
  }
  CHECK(b.size() < 100);
  const std::string summary = app::group_summary_json(m, group);
  CHECK(summary.find("\"down\": {\"from_s\": 3000, \"to_s\": 9000}") != std::string::npos);
  CHECK(summary.find("\"breakdown\": 1}") != std::string::npos);
  CHECK(app::group_trials_csv(m, group).find(",breakdown,") != std::string::npos);
}

TEST_CASE("group: a QLCS robot and a bucket-brigade robot run in one room, each with its own learner's outputs",
          "[tools]") {
  dsl::ScenarioModel m = shipped("scenarios/examples/mixed_learners.toml", 3);
  m.plan.resize(12);
  REQUIRE(m.robots.size() == 2);
  const auto group = app::run_group(m);
  const auto files = app::group_output_files(m, group);
  CHECK(files == app::group_output_files(m, app::run_group(m))); // deterministic
  CHECK(group.members[0].agent->learners()[0].kind() == LearnerKind::qlcs);
  CHECK(group.members[1].agent->learners()[0].kind() == LearnerKind::bba);
  const std::string summary = file_of(files, "summary.json");
  // Robot holland's modules are a bucket brigade's, with its books; robot q's are not.
  const std::size_t holland = summary.find("{\"name\": \"holland\"");
  REQUIRE(holland != std::string::npos);
  CHECK(summary.find("\"learner\": \"bba\"", holland) != std::string::npos);
  CHECK(summary.substr(0, holland).find("\"learner\": \"bba\"") == std::string::npos);
  CHECK(file_of(files, "rules-q-seeker.csv").find("classifier,condition,action,q") != std::string::npos);
  CHECK(file_of(files, "rules-holland-seeker.csv").find("strength") != std::string::npos);
  // The curve: each robot's cycles and its running mean, in its colour, the cycle cap drawn.
  const std::string curve = file_of(files, "learning-curve.svg");
  for (const char* text : {"q: cycles a trial", "holland: cycles a trial", "q: mean of last 10",
                           "holland: mean of last 10", "cycle cap (80)"})
    CHECK(curve.find(text) != std::string::npos);
}

TEST_CASE("group: robots with modules of their own share through the bus's numbering, by module name", "[tools]") {
  // Robot a has the scenario's monolithic module; b and c the same three modules of their own:
  // b and c merge each other's classifiers, and neither merges a's, nor a theirs.
  const std::string modules =
      "modules = [\n"
      "  { name = \"approach\", inputs = [\"middle.range\"], actions = [\"translation\"] },\n"
      "  { name = \"locate\", inputs = [\"left.goal2\", \"middle.goal2\", \"right.goal2\"], actions = [\"rotation\"] "
      "},\n"
      "  { name = \"combiner\", inputs = [\"approach\", \"locate\"], actions = [\"rotation\", \"translation\"] },\n"
      "]\n";
  const std::string path = std::string(DQLCS_SOURCE_DIR) + "/scenarios/examples/gaff_three_robots.toml";
  std::string text = dqlcs::test::read_file(path);
  for (const char* robot : {"name = \"b\"\n", "name = \"c\"\n"}) {
    const std::size_t at = text.find(robot);
    REQUIRE(at != std::string::npos);
    text.insert(at + std::string(robot).size(), modules);
  }
  auto loaded = dsl::load_scenario(text, path, {{"trials.count", "30"}});
  for (const auto& e : loaded.errors) FAIL(e.to_string());
  REQUIRE(loaded.ok());
  const dsl::ScenarioModel& m = *loaded.value;
  REQUIRE(m.member(1).arch.modules.size() == 3);
  const auto group = app::run_group(m);
  const auto& a = group.members[0].sharing;
  const auto& b = group.members[1].sharing;
  const auto& c = group.members[2].sharing;
  CHECK(a.merged + a.kept == 0); // nothing of b's or c's fits a's module
  CHECK(a.unmatched == a.received);
  CHECK(b.merged + c.merged > 0); // b and c merge each other's
  CHECK(b.unmatched > 0);         // a's monolithic classifiers
  // The bus's numbering: b's and c's modules after a's, under their names.
  app::BusModules bus(m);
  CHECK(bus.exchange(0, *group.members[0].agent) == group.members[0].agent.get());
  CHECK(bus.exchange(1, *group.members[1].agent) != group.members[1].agent.get());
  const auto offered = bus.exchange(1, *group.members[1].agent)->offer(4);
  REQUIRE_FALSE(offered.empty());
  for (const auto& cl : offered) CHECK(cl.module >= 1); // bus numbers 1-3: a's module is 0
}
