#pragma once
// A trial as it happened, in one offline HTML page (`dqlcs replay`): the room, the robot moving
// along the poses its trace records, with its heading; at each cycle what each sonar heard, the
// condition the host decoded and the action it chose; and a time bar of the execution cycle's
// phases. Play, pause, step and scrub; nothing is fetched (a Content-Security-Policy forbids it).
#include "dqlcs/app/figures/robot_path.hpp"
#include "dqlcs/core/experiment.hpp"
#include "dqlcs/devices/trace.hpp"
#include "dqlcs/dsl/scenario.hpp"

#include <optional>
#include <string>
#include <vector>

namespace dqlcs::app {

/// Keeps the trace events of one trial of a run (`trial`, 1-based), and lets the others go.
class TrialTrace final : public devices::TraceSink {
public:
  explicit TrialTrace(std::uint32_t trial) : trial_(trial) {}
  void record(const devices::TraceEvent& e) override { running_.push_back(e); }
  /// A trial ended: its events are kept when it is the one wanted.
  void end_trial(std::uint32_t trial);
  [[nodiscard]] const std::vector<devices::TraceEvent>& events() const { return kept_; }

private:
  std::uint32_t trial_;
  std::vector<devices::TraceEvent> running_, kept_;
};

/// The page of trial `t` of a run of `m`, from the trial's trace events (times within the trial)
/// and its end row of path.csv (where it ended, and what an E-stop came close to). `source` says
/// where the run came from, for the page's heading.
std::string replay_html(const dsl::ScenarioModel& m, const TrialRecord& t,
                        const std::vector<devices::TraceEvent>& events, const PathPoint& end,
                        const std::string& source);

} // namespace dqlcs::app
