#pragma once
// `dqlcs timing --vary KEY=V1,V2,...`: a what-if sweep of one scenario key over values and
// seeds, each a whole learning run timed as `dqlcs timing` times it.
#include "dqlcs/app/output/format.hpp"
#include "dqlcs/app/timing/cycle_timing.hpp"

#include "dqlcs/core/stats.hpp"
#include "dqlcs/dsl/scenario.hpp"

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dqlcs::app {

/// A measure of a what-if sweep: its column in csv and json, its heading in the text table.
struct WhatIfMeasure {
  std::string_view column;
  std::string_view heading;
  int decimals;
};
/// In order: cycle_time_ms (mean action-cycle time), modem_ms_per_cycle (critical-path time on
/// the modem), moving (fraction of cycle time the base moves), metres_per_cycle and
/// degrees_per_cycle (how far each action carried and turned the robot), mean_cycles and
/// mean_cycles_last10 (per trial: all, the last ten), goal_rate, seconds_to_goal and
/// seconds_to_goal_last10 (simulated seconds of the trials that reached the goal).
extern const std::array<WhatIfMeasure, 10> kWhatIfMeasures;

/// One value of a what-if sweep: each measure over the seeds.
struct WhatIfRow {
  std::string value;
  std::size_t seeds = 0;
  /// Per measure of kWhatIfMeasures: its summary over the seeds that have it (Summary::n says
  /// how many); nullopt when none has (seconds to the goal when no trial reached it).
  std::vector<std::optional<Summary>> measures;
};

struct WhatIfSettings {
  std::vector<dsl::Override> sets;         ///< --set, applied before the varied key
  std::vector<std::uint64_t> seeds;        ///< empty: the scenario's own seed
  std::optional<std::uint64_t> max_cycles; ///< per run, as `dqlcs timing --cycles`
  unsigned jobs = 1;                       ///< threads; no result depends on it
};

/// Runs `scenario` once per value of `key` and seed, each as a whole learning run. A value the
/// scenario rejects is an error naming the override; nothing is run then.
std::vector<WhatIfRow> what_if(const std::string& scenario_path, const std::string& key,
                               const std::vector<std::string>& values, const WhatIfSettings& settings,
                               std::vector<dsl::Diagnostic>& errors);
/// csv: the key's column, seeds, then <measure>, <measure>_q1, <measure>_q3 (the median and the
/// quartiles over seeds) and <measure>_n; a measure no seed has is left empty. json likewise,
/// with null. text: median [q1-q3], or "no goal".
std::string format_what_if(const std::string& key, const std::vector<WhatIfRow>& rows, Format f);
/// Whether the sweep's x axis is logarithmic: for a baud rate, or positive values spanning 16× or more.
bool what_if_log_axis(const std::string& key, const std::vector<WhatIfRow>& rows);
/// Two charts, one above the other: cycle time and modem time against the value; cycles and
/// seconds to the goal against the value; medians, with the IQR as a band over several seeds.
std::string what_if_svg(const std::string& scenario, const std::string& key, const std::vector<WhatIfRow>& rows);

} // namespace dqlcs::app
