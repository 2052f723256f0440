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

/// Cycles a trial, a running mean within the session, timeouts, E-stops and link failures
/// marked, sessions divided; beyond 400 trials, the mean and IQR of equal bins.
std::string learning_curve_svg(const dsl::ScenarioModel& m, const std::vector<TrialRecord>& trials);

/// One robot's line in a group's curves: (group trial, cycles) of each trial it ran.
struct RobotCurve {
  std::string name;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> points;
};
/// A line a robot, sessions divided and each robot's breakdown span marked.
std::string learning_curves_svg(const dsl::ScenarioModel& m, const std::vector<RobotCurve>& robots);

} // namespace dqlcs::app
