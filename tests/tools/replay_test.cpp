#include "../scratch_dir.hpp"
#include "dqlcs/app/output/output_dir.hpp"
#include "dqlcs/app/running/replay.hpp"
#include "dqlcs/app/running/run.hpp"
#include "mini_json.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

using namespace dqlcs;

namespace {

/// A run of approach_goal's first `trials` trials written to a folder, as `dqlcs run --out` does,
/// from a copy of the scenario (named by its absolute path) that a test may change afterwards.
struct WrittenRun {
  std::filesystem::path dir, scenario;
  app::RunResult run;
};

WrittenRun written_run(const std::string& name, std::uint32_t trials) {
  WrittenRun w;
  w.dir = test::scratch_dir(name);
  std::filesystem::remove_all(w.dir);
  std::filesystem::create_directories(w.dir);
  w.scenario = w.dir / "approach.toml";
  std::string text = test::read_file(std::string(DQLCS_SOURCE_DIR) + "/scenarios/thesis/approach_goal.toml");
  const std::string include = "include = \"../shared/curly.toml\"";
  text.replace(text.find(include), include.size(),
               "include = \"" + std::string(DQLCS_SOURCE_DIR) + "/scenarios/shared/curly.toml\"");
  std::ofstream(w.scenario) << text;
  auto loaded = dsl::load_scenario_file(w.scenario.string());
  REQUIRE(loaded.ok());
  auto m = std::move(*loaded.value);
  m.set_seed(3);
  m.plan.resize(trials);
  app::RunSettings s;
  s.path = true;
  w.run = app::run_scenario(m, s);
  app::write_output_set((w.dir / "run").string(), app::output_files(m, w.run, false));
  return w;
}

/// The page's data (its <script type="application/json">).
test::Json page_data(const std::string& html) {
  const std::string open = "<script id=\"data\" type=\"application/json\">";
  const auto from = html.find(open) + open.size();
  return test::JsonParser(html.substr(from, html.find("</script>", from) - from)).parse();
}

} // namespace

TEST_CASE("replay: a trial run again is the trial the run had, cycle by cycle", "[tools]") {
  const auto w = written_run("replay-same", 12);
  for (const std::uint32_t trial : {1u, 7u, 12u}) {
    INFO("trial " << trial);
    std::string error;
    const auto html = app::replay_run((w.dir / "run").string(), trial, error);
    REQUIRE(html);
    CHECK(error.empty());
    CHECK(html->find("Content-Security-Policy\" content=\"default-src 'none'") != std::string::npos);
    const auto data = page_data(*html);
    const auto frames = data.at("frames").array();
    const auto& t = w.run.trials[trial - 1];
    REQUIRE(frames.size() == t.result.cycles);
    // Each frame is path.csv's row of that decision: the pose, the condition and the action.
    std::size_t k = 0;
    for (const auto& p : w.run.path_points) {
      if (p.trial != trial) continue;
      if (!p.outcome.empty()) {
        CHECK(data.at("end").at("outcome").str() == p.outcome);
        CHECK(data.at("end").at("x").num() == Approx(p.x_m));
        continue;
      }
      const auto& f = frames.at(k++);
      CHECK(f.at("cycle").num() == p.cycle);
      CHECK(f.at("x").num() == Approx(p.x_m));
      CHECK(f.at("y").num() == Approx(p.y_m));
      CHECK(f.at("condition").str() == p.condition);
      CHECK(f.at("action").str() == p.action);
      CHECK(f.at("sonar").array().size() == 3); // left, middle, right
    }
    CHECK(k == frames.size());
    // The host's phases tile the trial: the last ends where the trial does.
    const auto phases = data.at("phases").array();
    REQUIRE(!phases.empty());
    CHECK(phases.back().at("to").num() == Approx(t.result.duration.seconds()).margin(1e-6));
  }
}

TEST_CASE("replay: refused, with the reason, when the scenario changed, the trial is not in the run or the folder "
          "holds no run",
          "[tools]") {
  const auto w = written_run("replay-refused", 4);
  std::string error;
  CHECK_FALSE(app::replay_run((w.dir / "run").string(), 5, error));
  CHECK(error == "--trial 5: the run has trials 1 to 4");
  CHECK_FALSE(app::replay_run((w.dir / "nothing").string(), 1, error));
  CHECK(error.find("summary.json") != std::string::npos);
  std::filesystem::rename(w.dir / "run" / "trials.csv", w.dir / "trials.csv");
  CHECK_FALSE(app::replay_run((w.dir / "run").string(), 1, error));
  CHECK(error.find("no row for trial 1 to check the replay against") != std::string::npos);
  std::filesystem::rename(w.dir / "trials.csv", w.dir / "run" / "trials.csv");
  REQUIRE(app::replay_run((w.dir / "run").string(), 1, error));
  std::ofstream(w.scenario, std::ios::app) << "\n# changed\n";
  CHECK_FALSE(app::replay_run((w.dir / "run").string(), 1, error));
  CHECK(error.find("has changed since the run") != std::string::npos);
}
