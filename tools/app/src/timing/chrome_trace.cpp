#include "dqlcs/app/timing/chrome_trace.hpp"

#include "dqlcs/app/output/json.hpp"
#include "dqlcs/app/output/text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <set>

namespace dqlcs::app {
namespace {

/// Microseconds (trace-event timestamps): the double nearest ns / 1000, one correctly rounded
/// division, so that the nanosecond clock's three decimals read back.
Json micros(std::int64_t ns) { return json_number(static_cast<double>(ns) / 1000.0); }

} // namespace

namespace {

/// One process of a trace: its name, a thread a track, then its events ("X" spans, then "i"
/// instants, each in the order they happened). `robots`: the group's (they name a bus frame's
/// sender and the robot an E-stop came close to), none for a robot alone. The first
/// process (pid 1) comes first.
void append_process(Json& out, const std::vector<devices::TraceEvent>& events, const std::vector<std::string>& groups,
                    const dsl::ScenarioModel& m, int pid, const std::string& process_name,
                    const std::vector<std::string>& robots) {
  using devices::Phase;
  // Tracks in order of first appearance; then the device tracks in a fixed order before the rest.
  std::vector<std::string> tracks;
  std::vector<std::size_t> track_of_event;
  track_of_event.reserve(events.size());
  for (const auto& e : events) {
    const std::string name = devices::track_name(e, groups);
    auto it = std::find(tracks.begin(), tracks.end(), name);
    if (it == tracks.end()) it = tracks.insert(tracks.end(), name);
    track_of_event.push_back(static_cast<std::size_t>(it - tracks.begin()));
  }
  const std::vector<std::string> preferred = {"host",   "modem.down", "modem.up", "command_computer",
                                              "switch", "base_link",  "base"};
  std::vector<std::size_t> order;
  for (const auto& p : preferred)
    for (std::size_t i = 0; i < tracks.size(); ++i)
      if (tracks[i] == p) order.push_back(i);
  for (std::size_t i = 0; i < tracks.size(); ++i)
    if (std::find(order.begin(), order.end(), i) == order.end()) order.push_back(i);
  std::vector<std::size_t> tid(tracks.size());
  for (std::size_t k = 0; k < order.size(); ++k) tid[order[k]] = k + 1;

  const auto metadata = [&](const char* name, std::size_t tid_of, Json args) {
    out.push_back({{"name", name}, {"ph", "M"}, {"pid", pid}, {"tid", tid_of}, {"args", std::move(args)}});
  };
  metadata("process_name", 0, {{"name", process_name}});
  if (pid > 1) metadata("process_sort_index", 0, {{"sort_index", pid}});
  for (std::size_t k = 0; k < order.size(); ++k) {
    metadata("thread_name", k + 1, {{"name", tracks[order[k]]}});
    metadata("thread_sort_index", k + 1, {{"sort_index", k + 1}});
  }
  // Spans ("X"), then instants ("i"), each in the order they happened.
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t i = 0; i < events.size(); ++i) {
      const auto& e = events[i];
      const bool instant = devices::is_instant(e.phase);
      if (instant != (pass == 1)) continue;
      const std::string name = e.phase == Phase::bus_frame && e.index < robots.size()
          ? "frame from robot " + robots[e.index]
          : devices::phase_name(e, groups);
      std::string detail = devices::detail(e);
      Json args = Json::object();
      args["detail"] = nullptr; // first, filled below
      if (e.phase == Phase::decide) {
        const std::uint32_t u = e.module; // whose action moved the robot: the driver, a peer, a delegate
        const std::string condition = bit_string(e.state, m.arch.condition_bits(u));
        const std::string action = bit_string(e.action_bits, m.arch.modules[u].output_bits);
        detail = fmt::format("{} ({}) -> {} ({}), stall {}", condition, m.condition_reading(u, e.state), action,
                             m.action_reading(u, e.action_bits), e.stall_counter);
        args["module"] = m.arch.modules[u].name;
        args["condition"] = condition;
        args["reads"] = m.condition_reading(u, e.state);
        args["action"] = action;
        args["does"] = m.action_reading(u, e.action_bits);
        args["stall_counter"] = e.stall_counter;
      }
      if (e.phase == Phase::estop) { // what the robot came close to, by its scenario name
        const std::string object = devices::group_object_name(m.world.map, robots, e.object);
        detail = fmt::format("{} at ({:.3f}, {:.3f}) m, heading {:.1f}°", object, e.x_m, e.y_m,
                             devices::to_deg(e.heading_rad) + 0.0);
        args["object"] = object;
      }
      args["detail"] = detail;
      Json event = {{"name", name}, {"cat", tracks[track_of_event[i]]}, {"ph", instant ? "i" : "X"}};
      if (instant) event["s"] = "t";
      event["ts"] = micros(e.start.ns());
      if (!instant) event["dur"] = micros(e.duration().ns());
      event["pid"] = pid;
      event["tid"] = tid[track_of_event[i]];
      event["args"] = std::move(args);
      out.push_back(std::move(event));
    }
}

/// The trace file: its head, then one event a line.
std::string trace_text(Json events) {
  const Json trace = {
      {"displayTimeUnit", "ms"}, {"otherData", {{"generator", "dqlcs timing"}}}, {"traceEvents", std::move(events)}};
  return json_text(trace, 1, {"traceEvents"});
}

} // namespace

std::string chrome_trace_json(const TraceRecorder& t, const dsl::ScenarioModel& m, const std::string& process_name) {
  Json events = Json::array();
  append_process(events, t.events(), t.group_names(), m, 1, process_name, {});
  return trace_text(std::move(events));
}

std::string chrome_trace_json(const GroupTimingRun& run, const dsl::ScenarioModel& m) {
  Json events = Json::array();
  const auto& robots = run.report.robots;
  for (std::size_t i = 0; i < run.traces.size(); ++i)
    append_process(events, run.traces[i]->events(), run.traces[i]->group_names(), m, static_cast<int>(i + 1),
                   "robot " + robots[i], robots);
  append_process(events, run.bus_trace.events(), {}, m, static_cast<int>(run.traces.size() + 1), "bus", robots);
  return trace_text(std::move(events));
}

} // namespace dqlcs::app
