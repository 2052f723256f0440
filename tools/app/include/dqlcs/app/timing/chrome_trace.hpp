#pragma once
// `dqlcs timing --trace FILE`: a recorded run as Chrome trace-event JSON, which opens in
// Perfetto (ui.perfetto.dev) and chrome://tracing.
#include "dqlcs/app/timing/cycle_timing.hpp"

#include <string>

namespace dqlcs::app {

/// The Chrome trace-event JSON of a recording (opens in Perfetto and chrome://tracing): one
/// track (thread) per device, "X" events for spans, "i" events for instants. A decision shows
/// the condition and action of the module that moved the robot as bit strings, with what they
/// read as (`m`'s labels); an E-stop, what the robot came close to.
std::string chrome_trace_json(const TraceRecorder& t, const dsl::ScenarioModel& m, const std::string& process_name);
/// A group's: a process per robot ("robot <name>", its device tracks as above), then one for the
/// bus (a frame names its sender).
std::string chrome_trace_json(const GroupTimingRun& run, const dsl::ScenarioModel& m);

} // namespace dqlcs::app
