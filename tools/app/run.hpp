#pragma once
// What `dqlcs run` does, as a library: build the learner and the timed world from a compiled
// scenario, run the trials, and write the output files. Tests call it in-process.
#include "dqlcs/core/experiment.hpp"
#include "dqlcs/core/monolithic_agent.hpp"
#include "dqlcs/devices/robot_world.hpp"
#include "dqlcs/dsl/scenario.hpp"

#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace dqlcs::app {

/// The learner of a scenario. With `expert`, the scenario's scripted policy instead: greedy, no
/// learning, Q = 0 for the expert's action and 1 for the others (used to calibrate geometry).
MonolithicAgent make_agent(const dsl::ScenarioModel& m, bool expert = false);

/// Collects learner updates in memory (for trajectory.csv).
class TrajectoryRecorder final : public UpdateObserver {
public:
  void on_update(const UpdateRecord& r) override;
  std::string csv;
  std::size_t rows = 0;
};

struct RunResult {
  std::vector<TrialRecord> trials;
  devices::LinkCounters counters; ///< link and device counters summed over the trials
  std::unique_ptr<MonolithicAgent> agent;
  std::string trajectory_csv; ///< empty unless asked for
};

struct RunSettings {
  bool expert = false;
  bool trajectory = false;
  /// Called after every trial (progress output).
  std::function<void(const TrialRecord&)> on_trial;
};

/// Runs every trial of the scenario.
RunResult run_scenario(const dsl::ScenarioModel& m, const RunSettings& settings = {});

/// The counters as a JSON object (summary.json, dqlcs timing --format json).
std::string counters_json(const devices::LinkCounters& c);

/// The output files' contents.
std::string trials_csv(const dsl::ScenarioModel& m, const std::vector<TrialRecord>& trials);
std::string rules_csv(const dsl::ScenarioModel& m, const Qlcs& learner);
/// Cycles a trial, a 10-trial running mean, timeouts and E-stops marked.
std::string learning_curve_svg(const dsl::ScenarioModel& m, const std::vector<TrialRecord>& trials);
std::string summary_json(const dsl::ScenarioModel& m, const RunResult& r, bool expert);

/// The files `dqlcs run` writes, in order: trials.csv, rules-<module>.csv, summary.json,
/// learning-curve.svg and, when the run recorded one, trajectory.csv.
std::vector<std::pair<std::string, std::string>> output_files(const dsl::ScenarioModel& m, const RunResult& r,
                                                              bool expert);

/// Writes `files` (name -> contents) into `dir` (created if missing) so that either all appear or
/// none: each is written to a temporary name first and renamed once all are written. Throws on failure.
void write_outputs_atomically(const std::string& dir, const std::vector<std::pair<std::string, std::string>>& files);

} // namespace dqlcs::app
