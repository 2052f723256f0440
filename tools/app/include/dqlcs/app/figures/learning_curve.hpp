#pragma once
// Learning curves (Figs. 6.2-6.5, 6.8, 6.9): cycles a trial over the run, as SVG, for a robot
// alone or for each robot of a group.
#include "dqlcs/core/experiment.hpp"
#include "dqlcs/dsl/scenario.hpp"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace dqlcs::app {

/// The cycle caps (each session's max_cycles) as a chart's levels: "cycle cap (50)", or one a
/// session ("cycle cap of seek (80)") when the sessions' differ. A trial at its cap timed out.
std::vector<std::pair<double, std::string>> cycle_caps(const dsl::ScenarioModel& m);

/// Cycles a trial, a running mean within the session, timeouts, E-stops and link failures
/// marked, sessions divided, the cycle cap drawn; beyond 400 trials, the mean and IQR of equal
/// bins, and a second panel with the share of each bin's trials that timed out or hit the E-stop.
std::string learning_curve_svg(const dsl::ScenarioModel& m, const std::vector<TrialRecord>& trials);

/// One robot's lines in a group's curves: each trial it ran, numbered by group trial.
struct RobotCurve {
  std::string name;
  std::vector<TrialRecord> trials; ///< record.trial: the group trial
};
/// Each robot's cycles a trial (thin) and running mean (bold) in its colour, every timeout and
/// E-stop marked as the robot alone's curve marks them, sessions divided and each robot's
/// breakdown span marked.
std::string learning_curves_svg(const dsl::ScenarioModel& m, const std::vector<RobotCurve>& robots);

} // namespace dqlcs::app
