#pragma once
// Paths (Fig. 6.6): where the robot was at each decision, recorded from the devices' trace (the
// robot's true pose when its sensors were read, which the learner never sees), written as
// path.csv and drawn over the room.
#include "dqlcs/core/experiment.hpp"
#include "dqlcs/devices/estop_monitor.hpp"
#include "dqlcs/devices/trace.hpp"
#include "dqlcs/dsl/scenario.hpp"

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dqlcs::app {

/// One row of path.csv: a decision, or (with `outcome` set) where the trial ended.
struct PathPoint {
  std::uint32_t trial = 0;
  std::uint32_t cycle = 0; ///< 1-based decision number; the end row has the trial's cycles
  SimTime time{};          ///< within the trial: when the sensors were read (end row: the trial's end)
  double x_m = 0.0, y_m = 0.0, heading_rad = 0.0;
  std::string condition;   ///< the driving module's condition as a bit string; empty on the end row
  std::string action;      ///< the action chosen, as a bit string; empty on the end row
  std::string outcome;     ///< end row only: goal, timeout, estop, link_failure
  std::string estop_cause; ///< end row of an E-stop trial: what the robot came close to
  std::string robot = {};  ///< a group's robot (its path.csv has a robot column); empty for a robot alone
};

/// Collects a run's path from the trace: the pose at each cycle's first ping, the decision that
/// followed, and the end of each trial (end_trial, from the run's trial callback).
class PathRecorder final : public devices::TraceSink {
public:
  explicit PathRecorder(const dsl::ScenarioModel& m) : m_(m) {}
  void record(const devices::TraceEvent& e) override;
  /// The trial just ended at `final_pose`, its E-stop (if any) at `estop`: its points, the
  /// decisions and then the end row.
  std::vector<PathPoint> end_trial(const TrialRecord& t, const devices::Pose& final_pose,
                                   const std::optional<devices::EstopContact>& estop);

private:
  const dsl::ScenarioModel& m_;
  std::vector<PathPoint> trial_; ///< the running trial's decisions
  devices::TraceEvent sensed_{}; ///< the running cycle's first ping
  std::uint32_t decisions_ = 0;
};

/// path.csv: trial,cycle,time_s,x_m,y_m,heading_deg,condition,action,outcome,estop_cause.
inline constexpr std::string_view kPathCsvHeader =
    "trial,cycle,time_s,x_m,y_m,heading_deg,condition,action,outcome,estop_cause\n";
/// One point's row; `robot` names it in a group's file (trial_columns).
std::string path_row(const PathPoint& p, std::string_view robot = {});
std::string path_csv(const std::vector<PathPoint>& points);

/// The room (walls, obstacles, beacons, start poses) with the paths of `trials` drawn over it,
/// a dot at each decision and a cross where an E-stop ended one (Fig. 6.6). A group's (points
/// with a robot): a line each robot a trial, a colour a robot, the second trial on dashed.
std::string path_svg(const dsl::ScenarioModel& m, const std::vector<PathPoint>& points,
                     const std::vector<std::uint32_t>& trials, const std::string& title);

/// path.svg of a run of `trials_run` trials: the paths of `path_trials` (0: the last), each once,
/// titled with their numbers.
std::string paths_figure(const dsl::ScenarioModel& m, const std::vector<PathPoint>& points,
                         const std::vector<std::uint32_t>& path_trials, std::uint32_t trials_run);

} // namespace dqlcs::app
