#include "../scratch_dir.hpp"
#include "dqlcs/app/figures/charts.hpp"
#include "dqlcs/app/running/group.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

using namespace dqlcs;

namespace {
std::vector<std::pair<std::string, std::string>> files_of(const dsl::ScenarioModel& m) {
  app::RunSettings s;
  s.trajectory = true;
  return app::output_files(m, app::run_scenario(m, s), false);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(f);
  return out;
}
} // namespace

TEST_CASE("run: the same scenario and seed give byte-identical output files", "[tools]") {
  const auto m = test::shipped("scenarios/thesis/locate_goal.toml", 3);
  const auto a = files_of(m);
  const auto b = files_of(m);
  REQUIRE(a.size() == 5);
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(a[i].first == b[i].first);
    CHECK(a[i].second == b[i].second);
  }
}

TEST_CASE("run: another seed gives different output files", "[tools]") {
  const auto a = files_of(test::shipped("scenarios/thesis/approach_goal.toml", 1));
  const auto b = files_of(test::shipped("scenarios/thesis/approach_goal.toml", 2));
  CHECK(a[0].second != b[0].second); // trials.csv
  CHECK(a[4].second != b[4].second); // trajectory.csv
}

TEST_CASE("run: every q_after in trajectory.csv is the update formula applied to its own row", "[tools]") {
  // Replay the trajectory from an all-zero Q table: q_before must be the replayed Q, and q_after
  // must equal max(0, (1-a) q_before + a (cost + g V(next))) exactly, V(next) = 0 when terminal.
  const auto m = test::shipped("scenarios/thesis/approach_goal.toml", 5);
  const auto files = files_of(m);
  const std::string& traj = files[4].second;
  std::map<std::pair<std::string, std::string>, double> q;
  const auto& md = m.arch.modules[0];
  const auto actions = std::uint32_t{1} << md.output_bits;
  std::istringstream in(traj);
  std::string line;
  std::getline(in, line);
  CHECK(line == "trial,cycle,module,condition,action,cost,next_condition,terminal,q_before,q_after,sensors,inputs");
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    const auto f = split(line);
    REQUIRE(f.size() == 11); // the empty `inputs` field of a module of sensors alone ends the line
    CHECK(f[10] == f[3]);    // its raw sensor bits are its condition
    const double cost = std::strtod(f[5].c_str(), nullptr);
    const bool terminal = f[7] == "1";
    const double q_before = std::strtod(f[8].c_str(), nullptr);
    const double q_after = std::strtod(f[9].c_str(), nullptr);
    CHECK(q_before == q[{f[3], f[4]}]);
    double v = 0.0;
    if (!terminal) {
      v = q[{f[6], bit_string(0, md.output_bits)}];
      for (std::uint32_t a = 1; a < actions; ++a) v = std::min(v, q[{f[6], bit_string(a, md.output_bits)}]);
    }
    const double expected =
        std::max(0.0, (1.0 - md.params.alpha) * q_before + md.params.alpha * (cost + md.params.gamma * v));
    CHECK(q_after == expected);
    q[{f[3], f[4]}] = q_after;
    ++rows;
  }
  CHECK(rows > 500);
}

TEST_CASE("run: rules csv lists classifiers in Table 6.3 order and marks each condition's best", "[tools]") {
  const auto m = test::shipped("scenarios/thesis/approach_goal.toml", 1);
  const std::string rules = files_of(m)[1].second;
  std::istringstream in(rules);
  std::string line;
  std::getline(in, line);
  CHECK(line == "classifier,condition,action,q,visits,best,interpretation");
  std::getline(in, line);
  CHECK(line.rfind("1,000,00,", 0) == 0);
  CHECK(rules.find("\"If goal is 1 unit away, forward fast\"") != std::string::npos);
  int best = 0;
  while (std::getline(in, line)) best += split(line)[5] == "1";
  CHECK(best == 8 - 1); // one best per condition; the first row was read above
}

TEST_CASE("run: outputs appear all together or not at all", "[tools]") {
  namespace fs = std::filesystem;
  const fs::path parent = test::scratch_dir("dqlcs-atomic-test");
  const fs::path dir = parent / "out";
  fs::remove_all(parent);
  const auto entries = [](const fs::path& d) {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(d)) names.insert(e.path().filename().string());
    return names;
  };
  app::write_output_set(dir.string(), {{"a.csv", "1\n"}, {"b.csv", "2\n"}});
  CHECK(test::read_file((dir / "a.csv").string()) == "1\n");
  CHECK(test::read_file((dir / "b.csv").string()) == "2\n");
  CHECK(test::read_file((dir / ".dqlcs").string()).find("\na.csv\nb.csv\n") != std::string::npos);
  // A file name that cannot be created (its folder would be the file c.csv) makes the whole write
  // fail and leaves the old set as it was, with nothing staged beside it.
  CHECK_THROWS(app::write_output_set(dir.string(), {{"c.csv", "3\n"}, {"c.csv/d.csv", "4\n"}}));
  CHECK(entries(dir) == std::set<std::string>{".dqlcs", "a.csv", "b.csv"});
  CHECK(entries(parent) == std::set<std::string>{"out"});
  // A new set replaces the old one whole: no file of the old set stays behind.
  app::write_output_set(dir.string(), {{"c.csv", "3\n"}, {"data/d.csv", "4\n"}});
  CHECK(entries(dir) == std::set<std::string>{".dqlcs", "c.csv", "data"});
  CHECK(entries(parent) == std::set<std::string>{"out"});
  // A folder of someone else's files is never replaced.
  fs::create_directories(parent / "mine");
  std::ofstream(parent / "mine" / "notes.txt") << "mine\n";
  CHECK_THROWS_WITH(app::write_output_set((parent / "mine").string(), {{"a.csv", "1\n"}}),
                    Catch::Contains("holds files dqlcs did not write"));
  CHECK(entries(parent / "mine") == std::set<std::string>{"notes.txt"});
  fs::remove_all(parent);
}

TEST_CASE("run: --out is checked and locked before the work starts", "[tools]") {
  namespace fs = std::filesystem;
  const fs::path parent = test::scratch_dir("dqlcs-out-lock-test");
  fs::remove_all(parent);
  fs::create_directories(parent);
  std::string error;
  auto first = app::OutputDir::open((parent / "out").string(), error);
  REQUIRE(first);
  CHECK(fs::is_directory(parent / "out"));
  CHECK_FALSE(app::OutputDir::open((parent / "out").string(), error)); // a second writer, at once
  CHECK(error.find("another dqlcs process is writing into it") != std::string::npos);
  first->replace({{"a.csv", "1\n"}});
  first.reset(); // released
  CHECK(app::OutputDir::open((parent / "out").string(), error));
  std::ofstream(parent / "file") << "x";
  CHECK_FALSE(app::OutputDir::open((parent / "file").string(), error));
  CHECK(error.find("it is a file, not a folder") != std::string::npos);
  CHECK_FALSE(app::OutputDir::open("/proc/dqlcs-out", error));
  fs::remove_all(parent);
}

TEST_CASE("run: a file option under /proc or /sys is refused before the work, and a writable one leaves nothing",
          "[tools]") {
  namespace fs = std::filesystem;
  // Root may write /proc and /sys by their permission bits; making a file there fails (#50).
  for (const char* bad : {"/proc/dqlcs-rules.csv", "/sys/dqlcs-plot.svg"}) {
    INFO(bad);
    const auto why = app::output_file_problem(bad);
    REQUIRE(why);
    // As root: "cannot create a file in /proc"; as anyone else, access() already says so.
    CHECK((why->find("cannot create a file in") != std::string::npos ||
           why->find("cannot write into") != std::string::npos));
  }
  const fs::path parent = test::scratch_dir("dqlcs-output-file-probe");
  fs::remove_all(parent);
  fs::create_directories(parent);
  CHECK_FALSE(app::output_file_problem((parent / "rules.csv").string()));
  CHECK(fs::is_empty(parent));                                                    // the probe made and removed its file
  CHECK_FALSE(app::output_file_problem((parent / "new" / "rules.csv").string())); // folders to be made: not probed
  CHECK(fs::is_empty(parent));
  fs::remove_all(parent);
}

TEST_CASE("run: the expert policy is greedy and never learns", "[tools]") {
  const auto m = test::shipped("scenarios/thesis/approach_goal.toml", 1);
  app::RunSettings s;
  s.expert = true;
  const auto r = app::run_scenario(m, s);
  for (const auto& c : r.agent->learners()[0].rules().rules()) CHECK(c.visits == 0);
  for (const auto& t : r.trials) {
    CHECK(t.result.outcome == Outcome::goal);
    CHECK(t.result.cycles <= 7);
  }
}

TEST_CASE("run: every shipped scenario runs its first trials to a sane end", "[tools]") {
  namespace fs = std::filesystem;
  std::size_t n = 0;
  for (const char* dir : {"scenarios/thesis", "scenarios/examples"})
    for (const auto& e : fs::directory_iterator(std::string(DQLCS_SOURCE_DIR) + "/" + dir)) {
      if (e.path().extension() != ".toml") continue;
      INFO(e.path().string());
      auto m = test::shipped(std::string(dir) + "/" + e.path().filename().string(), 3);
      m.plan.resize(4);
      std::vector<TrialRecord> trials;
      std::vector<std::pair<std::string, std::string>> files;
      if (m.robots.empty()) {
        const auto r = app::run_scenario(m);
        trials = r.trials;
        files = app::output_files(m, r, false);
      } else { // a group: four group trials of every robot
        const auto runs = app::run_group(m);
        for (const auto& run : runs.members)
          for (const auto& t : run.trials) trials.push_back(t.record);
        files = app::group_output_files(m, runs);
      }
      REQUIRE(trials.size() == 4 * std::max<std::size_t>(1, m.robots.size()));
      for (const auto& t : trials) {
        CHECK(t.result.cycles <= 1000);
        CHECK(std::isfinite(t.result.cost));
        CHECK(t.result.duration > SimTime{});
      }
      for (const auto& [name, text] : files) {
        INFO(name);
        // No field or value may be a non-finite number (printed as inf or nan).
        std::string token;
        std::size_t non_finite = 0;
        for (const char c : text + "\n") {
          if (std::string_view(",: \n\t[]{}\"=<>()").find(c) != std::string_view::npos) {
            non_finite += token == "inf" || token == "-inf" || token == "nan" || token == "-nan";
            token.clear();
          } else {
            token += c;
          }
        }
        CHECK(non_finite == 0);
      }
      ++n;
    }
  CHECK(n == 23); // five thesis scenarios, seventeen examples
}

TEST_CASE("check --print: the effective scenario is TOML that loads again and runs the same trials", "[tools]") {
  for (const char* f : {"scenarios/thesis/seek_goal_modular.toml", "scenarios/examples/walls_two_beacons.toml"}) {
    INFO(f);
    auto r = dsl::load_scenario_file(std::string(DQLCS_SOURCE_DIR) + "/" + f, {dsl::Override{"timing.hold_s", "0.7"}});
    REQUIRE(r.ok());
    CHECK(r.value->effective.find("\ninclude =") == std::string::npos); // merged, not referenced
    auto again = dsl::load_scenario(r.value->effective, "effective.toml");
    for (const auto& e : again.errors) FAIL(e.to_string());
    REQUIRE(again.ok());
    CHECK(again.value->world.timing.hold == SimTime::from_ms(700));
    auto a = *r.value;
    auto b = *again.value;
    a.plan.resize(12);
    b.plan.resize(12);
    CHECK(app::trials_csv(app::run_scenario(a)) == app::trials_csv(app::run_scenario(b)));
  }
}

TEST_CASE("learning curve: a long run is drawn in bins, with the share of each bin's E-stops in a panel of its own",
          "[tools]") {
  auto m = test::shipped("scenarios/thesis/approach_goal.toml", 2);
  m.plan.resize(3000);
  const auto run = app::run_scenario(m);
  const std::string svg = app::learning_curve_svg(m, run.trials);
  const std::size_t bin = 15; // 3000 trials in bins of ceil(3000 / 200)
  CHECK(svg.find("mean cycles of 15 trials (band: their IQR)") != std::string::npos);
  CHECK(svg.find("mean of last 150") != std::string::npos); // a twentieth of the run
  CHECK(svg.find("how its trials ended") != std::string::npos);
  CHECK(svg.find("share of the 15 trials a point") != std::string::npos);
  CHECK(svg.find("<circle") == std::string::npos); // no dot at each of 200 bins to bury the line
  std::vector<double> shares;
  for (std::size_t b = 0; b < run.trials.size(); b += bin) {
    double estops = 0;
    for (std::size_t i = b; i < std::min(b + bin, run.trials.size()); ++i)
      estops += run.trials[i].result.outcome == Outcome::estop ? 1 : 0;
    shares.push_back(estops / static_cast<double>(std::min(bin, run.trials.size() - b)));
  }
  REQUIRE(std::any_of(shares.begin(), shares.end(), [](double v) { return v > 0; }));
  const std::string key = "data-series=\"estop-share\" data-y=\"";
  const std::size_t at = svg.find(key);
  REQUIRE(at != std::string::npos);
  std::istringstream drawn(svg.substr(at + key.size(), svg.find('"', at + key.size()) - at - key.size()));
  std::vector<double> read;
  for (double v = 0; drawn >> v;) read.push_back(v);
  REQUIRE(read.size() == shares.size());
  for (std::size_t k = 0; k < shares.size(); ++k) CHECK(read[k] == Approx(shares[k]));
  CHECK(svg.size() < 60'000); // 200 points a series, not 3000
}

TEST_CASE("charts: a title starts at the left edge, and a long one takes a smaller font to fit the canvas", "[tools]") {
  const std::vector<app::Series> one = {{"s", {{0, 1}, {1, 2}}}};
  const auto font = [](const std::string& svg) {
    const std::string at = "<text x=\"12\" y=\"22\" font-size=\"";
    const auto from = svg.find(at);
    REQUIRE(from != std::string::npos);
    return std::stod(svg.substr(from + at.size()));
  };
  const auto width = [](const std::string& svg) { return std::stod(svg.substr(svg.find("width=\"") + 7)); };
  const std::string short_title = app::line_chart("a short title", "x", "y", one);
  CHECK(font(short_title) == 15.0);
  // 150 characters at 0.56 em each: 15 px would need 1260 px, more than the canvas.
  const std::string long_title = app::line_chart(std::string(150, 'w'), "x", "y", one);
  CHECK(font(long_title) < 15.0);
  CHECK(font(long_title) * 0.56 * 150 <= width(long_title) - 24 + 1e-6);
}

TEST_CASE("learning curve: the cycle cap is drawn at max_cycles, and the y axis reaches past it", "[tools]") {
  auto m = test::shipped("scenarios/thesis/monolithic.toml", 7);
  m.plan.resize(30);
  const auto run = app::run_scenario(m);
  REQUIRE(std::any_of(run.trials.begin(), run.trials.end(),
                      [&](const auto& t) { return t.result.cycles == m.learning.front().max_cycles; }));
  const std::string svg = app::learning_curve_svg(m, run.trials);
  const std::string label = fmt::format("cycle cap ({})", m.learning.front().max_cycles);
  const std::size_t at = svg.find(">" + label + "<");
  REQUIRE(at != std::string::npos);
  // The cap's line and the top tick: the y axis's labels are the texts anchored at their end.
  double top_tick = 0;
  for (std::size_t k = svg.find("text-anchor=\"end\">"); k != std::string::npos;
       k = svg.find("text-anchor=\"end\">", k + 1)) {
    const std::size_t from = k + std::string("text-anchor=\"end\">").size();
    const std::string text = svg.substr(from, svg.find('<', from) - from);
    if (!text.empty() && std::isdigit(static_cast<unsigned char>(text[0])))
      top_tick = std::max(top_tick, std::stod(text));
  }
  CHECK(top_tick > m.learning.front().max_cycles); // a trial at the cap is not drawn on the frame
  // The cap's dashed line lies at the same height as a trial at the cap in the cycles line.
  const std::size_t line = svg.rfind("<line", at);
  REQUIRE(line != std::string::npos);
  const std::size_t y1 = svg.find("y1=\"", line) + 4;
  const std::string cap_y = svg.substr(y1, svg.find('"', y1) - y1);
  CHECK(svg.find("," + cap_y + " ") != std::string::npos); // a polyline point "x,y " at that height
}
