#pragma once
// `dqlcs timing`: the execution cycle of §5.1.6 made visible. A run is recorded as spans on
// device tracks; the analysis splits it into cycles (host request to host request), sums each
// phase per cycle, walks each cycle's critical path backwards from its end, and checks the
// simulated cycle time against a closed form computed from the scenario's timing parameters.
#include "dqlcs/app/output/format.hpp"
#include "dqlcs/app/running/run.hpp"
#include "dqlcs/devices/bus.hpp"
#include "dqlcs/devices/robot_world.hpp"
#include "dqlcs/devices/trace.hpp"
#include "dqlcs/dsl/scenario.hpp"

#include "dqlcs/core/stats.hpp"

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dqlcs::app {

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

/// Durations counted by value, for their min, median and max exactly: memory grows with the
/// distinct values, not the count (a phase of fixed length costs nothing per cycle).
class DurationCounts {
public:
  void add(SimTime t);
  [[nodiscard]] std::uint64_t size() const { return n_; }
  /// Precondition: size() > 0. The median is the element at size()/2 of the sorted values.
  [[nodiscard]] SimTime min() const;
  [[nodiscard]] SimTime median() const;
  [[nodiscard]] SimTime max() const;

private:
  void compact() const;
  mutable std::vector<std::pair<std::int64_t, std::uint64_t>> counts_; ///< sorted by value, after compact()
  mutable std::vector<std::int64_t> fresh_;                            ///< added since
  std::uint64_t n_ = 0;
};

/// The analysis of a run's trace, fed a trial's events at a time and holding only the trial
/// still open: a cycle runs from one sensing to the next, so a trial's last cycle is closed by
/// the next trial's first sensing (or the run's end). Memory is then bounded by the longest
/// trial plus DurationCounts, whatever the number of trials.
class TimingAnalysis {
public:
  explicit TimingAnalysis(const dsl::ScenarioModel& m);
  /// The next trial's events, in the order they were recorded, on the run's clock.
  void add_trial(std::vector<devices::TraceEvent> events);
  /// The report of every trial added (the analysis is spent).
  [[nodiscard]] TimingReport finish();

private:
  struct Acc {
    std::string track;
    DurationCounts per_cycle;
    std::int64_t critical_ns = 0;
    std::uint64_t critical_cycles = 0;
    double offset_sum = 0.0;
  };
  /// The cycles that begin in `ev`, the last of them ending at `end_ns`.
  void analyse_cycles(const std::vector<devices::TraceEvent>& ev, std::int64_t end_ns);

  const dsl::ScenarioModel* m_;
  std::vector<std::string> groups_;
  std::vector<devices::TraceEvent> open_; ///< the trials whose last cycle is not yet closed
  std::int64_t run_end_ = 0;              ///< the latest end of a span so far
  std::map<std::string, Acc> acc_;
  DurationCounts cycle_times_;
  std::uint64_t analytic_skipped_ = 0;
  std::int64_t idle_ns_ = 0, total_ns_ = 0, moving_ns_ = 0, link_ns_ = 0, sensing_ns_ = 0, compute_ns_ = 0,
               hold_ns_ = 0;
  double analytic_sum_ = 0.0;
  double simulated_sum_ = 0.0; ///< over the same cycles as analytic_sum_
  double metres_sum_ = 0.0;
  double degrees_sum_ = 0.0;
  std::int64_t analytic_max_diff_ = 0;
};

/// A run's trace events, shifted by the start of the running trial: kept (for
/// chrome_trace_json), handed a trial at a time to a TimingAnalysis, or both.
class TraceRecorder final : public devices::TraceSink {
public:
  /// `group_names`: the sensor groups, in packet order (they name the sonar tracks).
  explicit TraceRecorder(std::vector<std::string> group_names, bool keep = true, TimingAnalysis* analysis = nullptr)
      : group_names_(std::move(group_names)), keep_(keep), analysis_(analysis) {}
  void record(const devices::TraceEvent& e) override;
  /// The running trial has ended (its events go to the analysis); the next one begins at
  /// `offset` on the run's clock (the times recorded from now on are shifted by it).
  void begin_trial(SimTime offset);
  /// The analysis is finished (and may be gone): nothing more is handed to it.
  void end_analysis() { analysis_ = nullptr; }

  [[nodiscard]] const std::vector<devices::TraceEvent>& events() const { return events_; }
  [[nodiscard]] const std::vector<std::string>& group_names() const { return group_names_; }

private:
  std::vector<std::string> group_names_;
  bool keep_ = true;
  TimingAnalysis* analysis_ = nullptr;
  SimTime offset_{};
  std::vector<devices::TraceEvent> events_; ///< with keep_
  std::vector<devices::TraceEvent> trial_;  ///< the running trial's, for the analysis
};

/// Runs the scenario's trials (stopping after the trial in which `max_cycles` action cycles are
/// reached, when given), analysing every span as its trial ends. With `keep_trace` the trace is
/// kept too (for chrome_trace_json): then memory grows with the run, otherwise it does not.
struct TimingRun {
  TimingReport report;
  TraceRecorder trace;
};
TimingRun run_timing(const dsl::ScenarioModel& m, std::optional<std::uint64_t> max_cycles, bool keep_trace = false);

/// The analysis of a recorded run, as one trial.
TimingReport analyse(const dsl::ScenarioModel& m, const TraceRecorder& trace);

/// The group's bus over a run (§4.2.1): how long its frames held the medium and how busy it was.
struct BusTiming {
  std::uint64_t frames = 0; ///< frame spans on the medium, collided ones included
  SimTime frame_min{}, frame_median{}, frame_max{};
  SimTime busy{};                ///< time the medium carried a frame or a collision (overlaps once)
  double utilisation = 0.0;      ///< busy / the run's simulated time
  devices::BusCounters counters; ///< summed over the run
};

/// The bus's frames, shifted by the start of the running group trial as TraceRecorder shifts a
/// robot's: kept (for the trace), summed into a BusTiming, or both.
class BusRecorder final : public devices::TraceSink {
public:
  explicit BusRecorder(bool keep) : keep_(keep) {}
  void record(const devices::TraceEvent& e) override;
  void begin_trial(SimTime offset) { offset_ = offset; }
  /// The timing so far, over `sim_time` of simulated time.
  [[nodiscard]] BusTiming timing(SimTime sim_time) const;
  [[nodiscard]] const std::vector<devices::TraceEvent>& events() const { return events_; }

private:
  bool keep_;
  SimTime offset_{};
  std::vector<devices::TraceEvent> events_;
  DurationCounts frame_times_;
  std::int64_t busy_ns_ = 0, busy_until_ns_ = 0;
};

/// `dqlcs timing` of a group ([[robots]]): each robot's execution cycle analysed apart, all on
/// the group's clock (a robot's trials are those it ran; one that is down records nothing), and
/// the bus.
struct GroupTimingReport {
  std::string scenario;
  std::uint64_t seed = 0;
  std::uint64_t group_trials = 0;
  double sim_time_s = 0.0;           ///< all simulated time of the run, every group trial's length summed
  std::vector<std::string> robots;   ///< in [[robots]] order
  std::vector<TimingReport> reports; ///< per robot (its seed, its trials)
  std::string bus_access;            ///< "priority" or "collide"
  double bit_rate_bps = 0.0;
  BusTiming bus;
};
struct GroupTimingRun {
  GroupTimingReport report;
  std::vector<std::unique_ptr<TraceRecorder>> traces; ///< per robot
  BusRecorder bus_trace{false};
};
/// Runs the group's trials (stopping after the group trial in which some robot reaches
/// `max_cycles` action cycles, when given), analysing as run_timing does.
GroupTimingRun run_group_timing(const dsl::ScenarioModel& m, std::optional<std::uint64_t> max_cycles,
                                bool keep_trace = false);

std::string format_report(const TimingReport& r, Format f);
/// text: each robot's report under its name, then the bus. csv: format_report's columns after a
/// robot column, then a row for the bus's frames (robot "bus", phase "frame", cycles: the frames,
/// share: the utilisation). json: "dqlcs-group-timing/1", each robot's report as format_report's
/// json, and the bus.
std::string format_group_report(const GroupTimingReport& r, Format f);

} // namespace dqlcs::app
