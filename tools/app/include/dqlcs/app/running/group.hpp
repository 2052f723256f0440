#pragma once
// A group run (§4.2.1, Gaff's DLCS): the scenario's [[robots]] in one timed world, each robot
// with its own copy of the learners, group trial after group trial. A robot that is down for a
// group trial sits it out; the others carry on. Its outputs: trials.csv with a row per robot a
// group trial, rules-<robot>-<module>.csv, summary.json with a block per robot, and a learning
// curve with a line per robot.
#include "dqlcs/app/output/provenance.hpp"
#include "dqlcs/core/dqlcs.hpp"
#include "dqlcs/core/experiment.hpp"
#include "dqlcs/devices/group_world.hpp"
#include "dqlcs/dsl/scenario.hpp"

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dqlcs::app {

/// One robot's trial within a group trial.
struct MemberTrial {
  std::uint32_t group_trial = 0; ///< 1-based: the group trial it ran in (the plan's trial number)
  std::uint32_t robot_trial = 0; ///< 1-based: the trials this robot has run, this one included
  TrialRecord record;            ///< record.trial is the group trial
  std::optional<devices::EstopContact> estop;
  SharingCounters sharing;    ///< what it broadcast and was sent in the group trial
  devices::Pose final_pose{}; ///< where its trial ended (for pictures, never for a learner)
};

/// One robot's part of a group run.
struct MemberRun {
  std::string name;
  std::uint64_t seed = 0;
  std::unique_ptr<DqlcsAgent> agent;
  std::vector<MemberTrial> trials;
  devices::LinkCounters counters; ///< summed over its trials
  SharingCounters sharing;        ///< summed over its trials
};

/// A group run: every robot's part, and what the bus carried.
struct GroupRun {
  std::vector<MemberRun> members;
  devices::BusCounters bus;     ///< summed over the group trials
  std::vector<SimTime> lengths; ///< each group trial's length: to its last robot's end or the bus's last frame
};

/// Member i's world description: the scenario's robot (or its own) at the member's starts, seeded by it.
devices::GroupModel group_model(const dsl::ScenarioModel& m);

/// Robot `robot`'s turn in a group trial that starts at `clock` on the group's clock: `agent`
/// drives it unless it is down then; `exchange` shares for it (nullptr: it does not share).
devices::MemberTurn member_turn(const dsl::RobotMember& robot, const TrialContext& ctx, SimTime clock, Agent* agent,
                                ClassifierExchange* exchange);

/// How the bus numbers modules (§4.2.1): every module name of the group once, in robot order and
/// then each robot's module order. A robot whose modules are numbered otherwise (one with modules
/// of its own) shares through a renumbering: it offers its classifiers under the bus's numbers,
/// and a classifier of a module it has not is unmatched. Where every robot has the scenario's
/// modules, the bus's numbers are theirs and each robot shares as itself.
class BusModules {
public:
  explicit BusModules(const dsl::ScenarioModel& m);
  BusModules(const BusModules&) = delete;
  BusModules& operator=(const BusModules&) = delete;
  ~BusModules();
  /// Member i's side of the exchange: `agent` itself, or its renumbering.
  ClassifierExchange* exchange(std::size_t i, DqlcsAgent& agent);

private:
  class Renumbered;
  std::vector<std::vector<std::uint32_t>> to_bus_; ///< per member: its module index -> the bus's
  std::vector<bool> renumbers_;                    ///< per member: its numbering is not the bus's
  std::vector<std::unique_ptr<Renumbered>> renumbered_;
};

/// What a caller of run_group sees of the run, and may record.
struct GroupHooks {
  std::function<void(const MemberRun&, const MemberTrial&)> on_trial; ///< each robot's trial, as its group trial ends
  /// After each group trial (and its robots' on_trial): its number and its length on its clock.
  std::function<void(std::uint32_t group_trial, SimTime duration)> on_group_trial;
  std::function<bool()> stop;              ///< asked after each group trial: true ends the run there
  std::vector<devices::TraceSink*> traces; ///< per robot (missing: none)
  std::vector<UpdateObserver*> observers;  ///< per robot: sees its learners' updates (missing: none)
  devices::TraceSink* bus_trace = nullptr; ///< the bus's frames
};

/// Runs every group trial of the plan (until hooks.stop says so).
GroupRun run_group(const dsl::ScenarioModel& m, const GroupHooks& hooks);
/// `on_trial` sees each robot's trial as the group trial ends.
GroupRun run_group(const dsl::ScenarioModel& m,
                   const std::function<void(const MemberRun&, const MemberTrial&)>& on_trial = {});

/// trials.csv of a group: trials.csv's columns with the robot and its own trial count after the
/// trial, then the classifiers it broadcast, was sent intact and merged in the group trial.
inline constexpr std::string_view kGroupTrialsCsvHeader =
    "trial,robot,robot_trial,session,start,cycles,outcome,sim_time_s,cost,seed,estop_cause,estop_x_m,estop_y_m,"
    "estop_heading_deg,offered,received,merged\n";
std::string group_trials_csv(const dsl::ScenarioModel& m, const GroupRun& run);
std::string group_summary_json(const dsl::ScenarioModel& m, const GroupRun& run, const Provenance& how = {});
std::string group_learning_curve_svg(const dsl::ScenarioModel& m, const GroupRun& run);
/// A group's path.csv, trajectory.csv and economy.csv header: the robot alone's columns with
/// "robot" after the trial (their rows: path_row, trajectory_row and economy_row given the robot).
std::string with_robot_column(std::string_view header);

/// trials.csv, rules-<robot>-<module>.csv per robot and module, summary.json, learning-curve.svg.
std::vector<std::pair<std::string, std::string>> group_output_files(const dsl::ScenarioModel& m, const GroupRun& run,
                                                                    const Provenance& how = {});

} // namespace dqlcs::app
