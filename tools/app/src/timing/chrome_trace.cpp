#include "dqlcs/app/timing/chrome_trace.hpp"

#include "dqlcs/app/output/text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <set>

namespace dqlcs::app {
namespace {

/// Microseconds with all three decimals of the nanosecond clock (trace-event timestamps).
std::string micros(std::int64_t ns) {
  return fmt::format("{}{}.{:03}", ns < 0 ? "-" : "", std::abs(ns) / 1000, std::abs(ns) % 1000);
}

} // namespace

namespace {

/// One process of a trace: its name, a thread a track, then its events ("X" spans, then "i"
/// instants, each in the order they happened). `robots`: the group's (they name a bus frame's
/// sender and the robot an E-stop came close to), none for a robot alone. The first
/// process (pid 1) opens the list, the others follow it with a comma.
void append_process(std::string& out, const std::vector<devices::TraceEvent>& events,
                    const std::vector<std::string>& groups, const dsl::ScenarioModel& m, int pid,
                    const std::string& process_name, const std::vector<std::string>& robots) {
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

  out += fmt::format(
      "{}{{\"name\": \"process_name\", \"ph\": \"M\", \"pid\": {}, \"tid\": 0, \"args\": {{\"name\": {}}}}}",
      pid == 1 ? "" : ",\n", pid, json_string(process_name));
  if (pid > 1)
    out += fmt::format(
        ",\n{{\"name\": \"process_sort_index\", \"ph\": \"M\", \"pid\": {0}, \"tid\": 0, \"args\": {{\"sort_index\": "
        "{0}}}}}",
        pid);
  for (std::size_t k = 0; k < order.size(); ++k) {
    out += fmt::format(
        ",\n{{\"name\": \"thread_name\", \"ph\": \"M\", \"pid\": {2}, \"tid\": {0}, \"args\": {{\"name\": {1}}}}}"
        ",\n{{\"name\": \"thread_sort_index\", \"ph\": \"M\", \"pid\": {2}, \"tid\": {0}, \"args\": "
        "{{\"sort_index\": {0}}}}}",
        k + 1, json_string(tracks[order[k]]), pid);
  }
  // Spans ("X"), then instants ("i"), each in the order they happened.
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t i = 0; i < events.size(); ++i) {
      const auto& e = events[i];
      const bool instant = devices::is_instant(e.phase);
      if (instant != (pass == 1)) continue;
      const std::string name =
          json_string(e.phase == Phase::bus_frame && e.index < robots.size() ? "frame from robot " + robots[e.index]
                                                                             : devices::phase_name(e, groups));
      const std::string cat = json_string(tracks[track_of_event[i]]);
      std::string detail = devices::detail(e);
      std::string decision;
      if (e.phase == Phase::decide) {
        const std::uint32_t u = e.module; // whose action moved the robot: the driver, a peer, a delegate
        const std::string condition = bit_string(e.state, m.arch.condition_bits(u));
        const std::string action = bit_string(e.action_bits, m.arch.modules[u].output_bits);
        detail = fmt::format("{} ({}) -> {} ({}), stall {}", condition, m.condition_reading(u, e.state), action,
                             m.action_reading(u, e.action_bits), e.stall_counter);
        decision = fmt::format(", \"module\": {}, \"condition\": {}, \"reads\": {}, \"action\": {}, \"does\": {}, "
                               "\"stall_counter\": {}",
                               json_string(m.arch.modules[u].name), json_string(condition),
                               json_string(m.condition_reading(u, e.state)), json_string(action),
                               json_string(m.action_reading(u, e.action_bits)), e.stall_counter);
      }
      if (e.phase == Phase::estop) { // what the robot came close to, by its scenario name
        const std::string object = devices::group_object_name(m.world.map, robots, e.object);
        detail = fmt::format("{} at ({:.3f}, {:.3f}) m, heading {:.1f}°", object, e.x_m, e.y_m,
                             devices::to_deg(e.heading_rad) + 0.0);
        decision = fmt::format(", \"object\": {}", json_string(object));
      }
      std::string args = fmt::format("\"detail\": {}{}", json_string(detail), decision);
      if (!instant) {
        out += fmt::format(
            ",\n{{\"name\": {}, \"cat\": {}, \"ph\": \"X\", \"ts\": {}, \"dur\": {}, \"pid\": {}, \"tid\": {}, "
            "\"args\": {{{}}}}}",
            name, cat, micros(e.start.ns()), micros(e.duration().ns()), pid, tid[track_of_event[i]], args);
        continue;
      }
      out += fmt::format(
          ",\n{{\"name\": {}, \"cat\": {}, \"ph\": \"i\", \"s\": \"t\", \"ts\": {}, \"pid\": {}, \"tid\": {}, "
          "\"args\": {{{}}}}}",
          name, cat, micros(e.start.ns()), pid, tid[track_of_event[i]], args);
    }
}

constexpr std::string_view kTraceHead =
    "{\"displayTimeUnit\": \"ms\", \"otherData\": {\"generator\": \"dqlcs timing\"}, \"traceEvents\": [\n";

} // namespace

std::string chrome_trace_json(const TraceRecorder& t, const dsl::ScenarioModel& m, const std::string& process_name) {
  std::string out(kTraceHead);
  append_process(out, t.events(), t.group_names(), m, 1, process_name, {});
  return out + "\n]}\n";
}

std::string chrome_trace_json(const GroupTimingRun& run, const dsl::ScenarioModel& m) {
  std::string out(kTraceHead);
  const auto& robots = run.report.robots;
  for (std::size_t i = 0; i < run.traces.size(); ++i)
    append_process(out, run.traces[i]->events(), run.traces[i]->group_names(), m, static_cast<int>(i + 1),
                   "robot " + robots[i], robots);
  append_process(out, run.bus_trace.events(), {}, m, static_cast<int>(run.traces.size() + 1), "bus", robots);
  return out + "\n]}\n";
}

} // namespace dqlcs::app
