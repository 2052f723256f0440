#include "dqlcs/app/running/replay.hpp"

#include "dqlcs/app/figures/replay.hpp"
#include "dqlcs/app/output/sha256.hpp"
#include "dqlcs/app/output/text.hpp"
#include "dqlcs/app/running/run.hpp"
#include "dqlcs/dsl/text_file.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

namespace dqlcs::app {

std::optional<std::string> replay_run(const std::string& run_dir, std::uint32_t trial, std::string& error) {
  const std::string summary_path = (std::filesystem::path(run_dir) / "summary.json").string();
  const auto summary_text = dsl::read_text_file(summary_path, std::uintmax_t{1} << 24, error);
  if (!summary_text) {
    error = fmt::format("{}: {} (a folder `dqlcs run --out` wrote holds one)", summary_path, error);
    return std::nullopt;
  }
  nlohmann::json s;
  try {
    s = nlohmann::json::parse(*summary_text);
    if (s.at("format") == "dqlcs-group-summary/1") {
      error = fmt::format("{}: the run is a group's; a replay shows one robot alone so far (dqlcs run --path draws a "
                          "group's paths)",
                          summary_path);
      return std::nullopt;
    }
    if (s.at("format") != "dqlcs-summary/3") throw std::runtime_error("not a run's summary (dqlcs-summary/3)");
    if (!s.at("load_rules").is_null()) {
      error = fmt::format("{}: the run started from a rule file (--load-rules); a replay runs from empty rule bases "
                          "only so far",
                          summary_path);
      return std::nullopt;
    }
  } catch (const std::exception& e) {
    error = fmt::format("{}: {}", summary_path, e.what());
    return std::nullopt;
  }
  const std::string file = s.at("file").get<std::string>();
  std::vector<dsl::Override> overrides;
  for (const auto& o : s.at("overrides")) {
    auto parsed = dsl::parse_override(o.get<std::string>());
    if (!parsed) {
      error = fmt::format("{}: override '{}' is not KEY=VALUE", summary_path, o.get<std::string>());
      return std::nullopt;
    }
    overrides.push_back(*parsed);
  }
  auto loaded = dsl::load_scenario_file(file, overrides);
  if (!loaded.ok()) {
    error = fmt::format("the run's scenario, {} (as the run named it, from the folder it was run in), does not load{}",
                        file, loaded.errors.empty() ? "" : ": " + loaded.errors.front().to_string());
    return std::nullopt;
  }
  dsl::ScenarioModel m = std::move(*loaded.value);
  if (sha256_hex(m.source) != s.at("sha256").get<std::string>()) {
    error = fmt::format("{} has changed since the run (its SHA-256 differs from summary.json's): the trial would not "
                        "be the one run",
                        file);
    return std::nullopt;
  }
  const auto trials = s.at("trials").get<std::uint32_t>();
  if (trial < 1 || trial > trials) {
    error = fmt::format("--trial {}: the run has trials 1 to {}", trial, trials);
    return std::nullopt;
  }
  m.set_seed(s.at("seed").get<std::uint64_t>());
  if (m.plan.trials() != trials) m.plan.resize(trials); // the run's --trials, as run applied it
  TrialTrace trace(trial);
  RunSettings settings;
  settings.expert = s.at("policy") == "expert";
  settings.path = true;
  settings.path_trials = {trial};
  settings.trace = &trace;
  settings.stop_after = trial; // the trials before it run as they did; none after
  settings.on_trial = [&](const TrialRecord& t) { trace.end_trial(t.trial); };
  const RunResult r = run_scenario(m, settings);
  const TrialRecord& t = r.trials.back();
  // What the run wrote of the trial: its cycles and outcome, to compare.
  // What the run wrote of the trial (its row of trials.csv, the header first): its cycles and outcome.
  const std::string trials_path = (std::filesystem::path(run_dir) / "trials.csv").string();
  std::ifstream rows(trials_path);
  std::string row;
  for (std::uint32_t k = 0; k <= trial && std::getline(rows, row); ++k) {
  }
  const auto f = csv_split(row);
  if (f.size() < 5 || f[0] != std::to_string(trial) || f[3] != std::to_string(t.result.cycles) ||
      f[4] != to_string(t.result.outcome)) {
    error = rows ? fmt::format("trial {} run again took {} cycles to {}, but the run's trials.csv says '{}': the "
                               "scenario, an include or this build differs from the run's",
                               trial, t.result.cycles, to_string(t.result.outcome), row)
                 : fmt::format("{}: no row for trial {} to check the replay against", trials_path, trial);
    return std::nullopt;
  }
  const PathPoint* end = nullptr;
  for (const auto& p : r.path_points)
    if (p.trial == trial && !p.outcome.empty()) end = &p;
  if (end == nullptr) throw std::logic_error("replay_run: the trial has no end row");
  return replay_html(m, t, trace.events(), *end, fmt::format("the run in {} (seed {})", run_dir, m.seed));
}

} // namespace dqlcs::app
