#pragma once
// `dqlcs timing`: the execution cycle of §5.1.6 made visible. A run is recorded as spans on
// device tracks; the analysis splits it into cycles (host request to host request), sums each
// phase per cycle, walks each cycle's critical path backwards from its end, and checks the
// simulated cycle time against a closed form computed from the scenario's timing parameters.
#include "dqlcs/devices/robot_world.hpp"
#include "dqlcs/devices/trace.hpp"
#include "dqlcs/dsl/scenario.hpp"
#include "run.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace dqlcs::app {

/// Keeps every event of a run, shifted by the start of the running trial.
class TraceRecorder final : public devices::TraceSink {
public:
  /// `group_names`: the sensor groups, in packet order (they name the sonar tracks).
  explicit TraceRecorder(std::vector<std::string> group_names) : group_names_(std::move(group_names)) {}
  void record(const devices::TraceEvent& e) override;
  /// Times recorded from now on are shifted by `offset` (the run time at which the trial began).
  void set_offset(SimTime offset) { offset_ = offset; }

  [[nodiscard]] const std::vector<devices::TraceEvent>& events() const { return events_; }
  [[nodiscard]] const std::vector<std::string>& group_names() const { return group_names_; }

private:
  std::vector<std::string> group_names_;
  SimTime offset_{};
  std::vector<devices::TraceEvent> events_;
};

/// The names of the scenario's sensor groups, in packet order.
std::vector<std::string> group_names(const dsl::ScenarioModel& m);

struct PhaseStats {
  std::string name;
  std::string track;
  std::uint64_t cycles = 0;          ///< action cycles in which the phase occurs
  SimTime min{}, median{}, max{};    ///< its duration per cycle, over those cycles
  double share = 0.0;                ///< its time on the critical path / all cycle time (shares sum to 1)
  std::uint64_t critical_cycles = 0; ///< cycles in which some of it lay on the critical path
  double mean_offset_ns = 0.0;       ///< where it starts in the cycle, on average (for ordering)
};

struct TimingReport {
  std::string scenario;
  std::uint64_t seed = 0;
  std::uint64_t trials = 0;
  std::uint64_t action_cycles = 0; ///< cycles that ended in a hold (the ones analysed)
  std::vector<PhaseStats> phases;  ///< in cycle order
  SimTime idle{};                  ///< critical-path time no phase accounts for (0 when the model is whole)
  SimTime cycle_min{}, cycle_median{}, cycle_max{};
  double cycle_mean_s = 0.0;
  double sim_time_s = 0.0;                ///< all simulated time of the run
  double cycles_per_second = 0.0;         ///< action cycles per simulated second
  double metres_per_cycle = 0.0;          ///< how far each action carried the robot, on average
  double degrees_per_cycle = 0.0;         ///< how far it turned
  double moving = 0.0;                    ///< fractions of action-cycle time: the base moving,
  double link = 0.0;                      ///< the critical path on the modem, switch or base link,
  double sensing = 0.0;                   ///< on sonar pings and packaging,
  double compute = 0.0;                   ///< on the host's compute,
  double holding = 0.0;                   ///< in the hold and its stall extension
  double analytic_mean_s = 0.0;           ///< the closed form, averaged over the regular cycles
  double analytic_simulated_mean_s = 0.0; ///< the simulated cycle time, averaged over the same cycles
  std::uint64_t analytic_skipped = 0; ///< irregular cycles left out: retransmissions, commands discarded by an E-stop
  SimTime analytic_max_difference{};  ///< largest |closed form - simulated| over the regular cycles
  SimTime modem_char{};               ///< one modem character time, for scale
  devices::LinkCounters counters;     ///< summed over the run
  std::vector<TrialRecord> trial_records;
};

/// Runs the scenario's trials (stopping after the trial in which `max_cycles` action cycles are
/// reached, when given), recording every span, and analyses them.
struct TimingRun {
  TimingReport report;
  TraceRecorder trace;
};
TimingRun run_timing(const dsl::ScenarioModel& m, std::optional<std::uint64_t> max_cycles);

/// The analysis of a recorded run.
TimingReport analyse(const dsl::ScenarioModel& m, const TraceRecorder& trace);

enum class Format : std::uint8_t { text, csv, json };
std::string format_report(const TimingReport& r, Format f);

/// The Chrome trace-event JSON of a recording (opens in Perfetto and chrome://tracing): one
/// track (thread) per device, "X" events for spans, "i" events for instants.
std::string chrome_trace_json(const TraceRecorder& t, const std::string& process_name);

/// One value of a what-if sweep.
struct WhatIfRow {
  std::string value;
  double cycle_time_s = 0.0;       ///< mean action-cycle time
  double modem_ms_per_cycle = 0.0; ///< critical-path time on the modem, per action cycle
  double moving = 0.0;             ///< fraction of cycle time the base moves
  double metres_per_cycle = 0.0;   ///< how far each action carried the robot
  double degrees_per_cycle = 0.0;  ///< how far it turned
  double mean_cycles = 0.0;        ///< per trial, all trials
  double mean_cycles_last10 = 0.0; ///< per trial, the last ten
  double goal_rate = 0.0;
  double seconds_to_goal = 0.0; ///< simulated seconds per trial that reached the goal
  double seconds_to_goal_last10 = 0.0;
};

/// Runs `scenario` once per value of `key` (an Override), each as a whole learning run.
std::vector<WhatIfRow> what_if(const std::string& scenario_path, const std::string& key,
                               const std::vector<std::string>& values, std::optional<std::uint64_t> seed,
                               std::optional<std::uint64_t> max_cycles, std::vector<dsl::Diagnostic>& errors);
std::string format_what_if(const std::string& key, const std::vector<WhatIfRow>& rows, Format f);
/// Two charts, one above the other: cycle time and modem time against the value; cycles and
/// seconds to the goal against the value.
std::string what_if_svg(const std::string& scenario, const std::string& key, const std::vector<WhatIfRow>& rows);

} // namespace dqlcs::app
