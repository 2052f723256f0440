#pragma once
// What `dqlcs run` does, as a library: build the learners and the timed world from a compiled
// scenario, run the sessions' trials, and write the output files. Tests call it in-process.
#include "dqlcs/app/figures/learning_curve.hpp"
#include "dqlcs/app/figures/robot_path.hpp"
#include "dqlcs/app/output/json.hpp"
#include "dqlcs/app/output/output_dir.hpp"
#include "dqlcs/app/output/provenance.hpp"
#include "dqlcs/app/running/checkpoint.hpp"
#include "dqlcs/core/dqlcs.hpp"
#include "dqlcs/core/experiment.hpp"
#include "dqlcs/devices/robot_world.hpp"
#include "dqlcs/dsl/scenario.hpp"

#include <functional>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dqlcs::app {

/// The learners of a scenario, one QLCS per module. With `expert`, a single learner's scripted
/// policy instead: greedy, no learning, Q = 0 for the expert's action and 1 for the others.
DqlcsAgent make_agent(const dsl::ScenarioModel& m, bool expert = false);

/// trajectory.csv's header; a row per learner update (RunSettings::trajectory).
inline constexpr std::string_view kTrajectoryCsvHeader =
    "trial,cycle,module,condition,action,cost,next_condition,terminal,q_before,q_after,sensors,inputs\n";
/// One update's row; `robot` names it in a group's file (trial_columns).
std::string trajectory_row(const UpdateRecord& r, std::string_view robot = {});
/// economy.csv's header: with --trajectory and a bucket-brigade module, a row per change of a
/// classifier's strength (EconomyRecord): in a tick, by the payoff, by a birth or a death.
inline constexpr std::string_view kEconomyCsvHeader =
    "trial,cycle,module,event,classifier,won,strength_before,strength_after,bid_paid,taxes,received,payoff\n";
std::string economy_row(const EconomyRecord& r, std::string_view robot = {});
/// Whether a module of `m` learns by the bucket brigade (and a run writes economy.csv with its trajectory).
bool has_bba(const dsl::ScenarioModel& m);

/// trials.csv's header; a row per trial (see trials_csv).
inline constexpr std::string_view kTrialsCsvHeader =
    "trial,session,start,cycles,outcome,sim_time_s,cost,seed,estop_cause,estop_x_m,estop_y_m,estop_heading_deg\n";
std::string trial_row(const dsl::ScenarioModel& m, const TrialRecord& t,
                      const std::optional<devices::EstopContact>& estop);
/// A trial's columns after its number, session to estop_heading_deg (no newline): what a robot's
/// trials.csv row and a group's hold alike.
std::string trial_fields(const dsl::ScenarioModel& m, const TrialRecord& t,
                         const std::optional<devices::EstopContact>& estop);
/// A trials.csv row read back (what a resumed run's earlier trials were); nullopt when it is not
/// one of `m`'s.
std::optional<TrialRecord> parse_trial_row(const dsl::ScenarioModel& m, std::string_view row);

struct RunResult {
  /// Every trial's record: the 40 bytes a trial that summary.json and learning-curve.svg are
  /// computed from, the only thing a run holds that grows with its length.
  std::vector<TrialRecord> trials;
  devices::LinkCounters counters; ///< link and device counters summed over the trials
  std::unique_ptr<DqlcsAgent> agent;
  bool trajectory = false; ///< trajectory.csv was recorded
  bool path = false;       ///< path.csv was recorded
  /// Without RunSettings::stream_dir, the files that grow with the run, whole: trials.csv, and
  /// trajectory.csv when recorded.
  std::string trials_csv, trajectory_csv, economy_csv;
  /// Without stream_dir, every point of path.csv; with it, the points of the trials path.svg draws.
  std::vector<PathPoint> path_points;
  std::vector<std::uint32_t> path_trials; ///< the trials path.svg draws (RunSettings::path_trials)
  /// With stream_dir: the files the run wrote as it went, each as (its name in the set, where it is).
  std::vector<std::pair<std::string, std::string>> streamed;
};

/// A rule base read from a file, for the modules it names (dqlcs-rules format, see rule_file.hpp).
struct SavedRules {
  std::vector<std::pair<std::uint32_t, RuleBase>> modules; ///< Q-learning modules
  struct Bba {
    std::uint32_t module = 0;
    std::vector<BbaClassifier> classifiers;
    std::optional<BucketBrigade::Ledger> ledger; ///< when the file has one (save_rules writes it)
  };
  std::vector<Bba> bba; ///< bucket-brigade modules
  struct Xcs {
    std::uint32_t module = 0;
    std::vector<XcsClassifier> population;
    std::uint64_t time = 0; ///< explore steps so far (the time stamps' clock)
  };
  std::vector<Xcs> xcs; ///< XCS modules
  std::string sha256;   ///< of the file's bytes, when read from a file
};

struct RunSettings {
  bool expert = false;
  bool trajectory = false;
  bool path = false; ///< record path.csv (the robot's pose at each decision)
  /// Drive the world through its stepped path (RobotWorld::advance and decide, as an outside
  /// learner's Environment does), the learners answering each awaited decision: the files are
  /// the same as the callback path's (tests hold it).
  bool stepped = false;
  /// The trials path.svg draws (0: the last); those beyond the run are left out.
  std::vector<std::uint32_t> path_trials = {1, 17};
  const SavedRules* start_from = nullptr; ///< replaces the named modules' rule bases before the first trial
  UpdateObserver* observer = nullptr;     ///< also sees every learner update (not with `trajectory`)
  devices::TraceSink* trace = nullptr;    ///< also sees every event of the devices' trace (a replay's)
  std::uint32_t stop_after = 0;           ///< > 0: the run ends after this trial, the plan as it is (a replay's)
  /// Called after every trial (progress output).
  std::function<void(const TrialRecord&)> on_trial;
  /// Asked after every trial: true ends the run there (Python's Ctrl-C, which then raises).
  std::function<bool()> stop;
  /// Where trials.csv, trajectory.csv and path.csv are written as the run goes, so that memory
  /// does not grow with them (named `stream_prefix` + the name; RunResult::streamed lists them).
  /// Empty: they are kept in RunResult.
  std::string stream_dir;
  std::string stream_prefix;
  /// Continue a run from its state after trial `resume->done` (a checkpoint's) instead of from
  /// the first trial; `start_from` is not applied again, the state's rule bases stand. The files
  /// in stream_dir are cut back to the state's marks and continued; the earlier trials' records
  /// are read back from trials.csv.
  const RunState* resume = nullptr;
  /// With `on_checkpoint` (and stream_dir): after every checkpoint_every-th trial but the last,
  /// it is handed the run's state, all that a resumed run needs to continue exactly, the files
  /// in stream_dir written to the disk as far as it counts them.
  std::uint32_t checkpoint_every = 0;
  std::function<void(const RunState&)> on_checkpoint;
};

/// Runs every session's trials.
RunResult run_scenario(const dsl::ScenarioModel& m, const RunSettings& settings = {});

/// The counters as a JSON object (summary.json, dqlcs timing --format json).
Json counters_json(const devices::LinkCounters& c);

/// The output files' contents.
/// trials.csv: trial,session,start,cycles,outcome,sim_time_s,cost,seed, and for a trial an E-stop
/// ended, estop_cause,estop_x_m,estop_y_m,estop_heading_deg (the object, its nearest point, the
/// robot's heading). Of a run kept in memory.
std::string trials_csv(const RunResult& r);
/// Per classifier: whether it is the best of its condition, the first of lowest Q among the
/// classifiers with the same condition (the `best` column of the rule tables).
std::vector<bool> best_of_condition(const RuleBase& rb);
/// The same for a Q-learning module as it now chooses: the best of each condition, except that
/// with frozen_ties = "unused" a condition with a string of its own marks the rule that emits it
/// (what the frozen thinker actually sends; the `best` column of its rule tables and a sweep's
/// best_rate).
std::vector<bool> best_of_condition(const ModuleLearner& learner);
/// Module `u`'s rule table, in classifier order (Tables 6.3, 6.4); a module read by others also
/// says which of their classifiers each of its output strings feeds.
std::string rules_csv(const dsl::ScenarioModel& m, const DqlcsAgent& agent, std::uint32_t u);
/// `how`: the command line and rule file the run came from (Provenance).
std::string summary_json(const dsl::ScenarioModel& m, const RunResult& r, bool expert, const Provenance& how = {});
/// summary.json's "modules": each module's classifiers and shape, and a bucket brigade's books.
Json modules_json(const dsl::ScenarioModel& m, const DqlcsAgent& agent);

/// The files `dqlcs run` writes, in order: trials.csv, one rules-<module>.csv per module,
/// summary.json, learning-curve.svg and, when the run recorded them, trajectory.csv, path.csv and
/// path.svg (trials 1 and 17, as Fig. 6.6, or as many of them as ran); those the run streamed
/// (RunResult::streamed) left out.
std::vector<std::pair<std::string, std::string>> output_files(const dsl::ScenarioModel& m, const RunResult& r,
                                                              bool expert, const Provenance& how = {});

/// Mean cycles of the last `n` trials of session `s`.
double mean_cycles_last(const dsl::ScenarioModel& m, const std::vector<TrialRecord>& t, std::uint32_t s,
                        std::uint32_t n);

} // namespace dqlcs::app
