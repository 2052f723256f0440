#pragma once
// What the devices report: a typed trace of the execution cycle (one event per transmission,
// toggle, ping, phase and decision, with its payload) and the link counters. Display names are
// derived from the events for trace viewers and tables; nothing downstream parses text.
#include "dqlcs/core/sim_time.hpp"
#include "dqlcs/devices/protocol.hpp"

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace dqlcs::devices {

/// The device an event happened on: one track in a trace viewer.
enum class Track : std::uint8_t {
  host,
  modem_down,
  modem_up,
  command_computer,
  serial_switch,
  base_link,
  base,
  sonar,
  estop,
  bus ///< the group's classifier bus (bus.hpp)
};

/// What happened. Spans unless marked as an instant.
enum class Phase : std::uint8_t {
  // The host's timeline: the phases tile its time (§5.1.6 from the host's side).
  sense,           ///< from the request to the last sensor character
  compute,         ///< decoding and one learner cycle
  command,         ///< sending the motor command frames
  kill,            ///< sending the final KI frame
  recover,         ///< waiting out an abandoned cycle
  hold,            ///< the action's hold (step 12, ours)
  stall_extension, ///< the hold beyond one hold (§5.3.5)
  decide,          ///< instant: the learner's decision (state, action bits, stall counter)
  goal,            ///< instant: the learner saw the goal
  timeout,         ///< instant: the trial ran out of cycles
  cycle_abandoned, ///< instant: retransmissions exhausted
  // Modem characters, host -> robot.
  request,    ///< step 2
  ack,        ///< acknowledgement k (index), which also polls character k + 1
  frame_char, ///< a character of a command frame (command)
  // Modem characters, robot -> host.
  sensor_char, ///< sensor character k (index), step 3
  ready,       ///< steps 1, 7: after the command (command)
  nak,         ///< a damaged frame is refused
  estop_char,  ///< step 3, E-stop branch
  // Inside the robot.
  package,         ///< packing the sensor bytes (command computer)
  time_of_flight,  ///< a sonar ping to its echo (group index; echo distance)
  toggle_to_base,  ///< steps 5, 9 (command)
  toggle_to_host,  ///< steps 7, 11 (command)
  command_to_base, ///< steps 6, 10: the command on the base link (command, text)
  estop_kill,      ///< §5.1.4: the interrupt's KI on the base link
  moving,          ///< the base at constant non-zero velocities (translation, rotation)
  estop,           ///< instant: the E-stop tripped
  // The group's bus (bus.hpp).
  bus_frame,     ///< a classifier frame on the medium (index: the sender; lost: it vanished)
  bus_collision, ///< frames sent at once garbled each other (collide access)
};

/// One event. Fields beyond phase, start and end carry the payload of the phases that have one.
struct TraceEvent {
  Phase phase = Phase::sense;
  SimTime start{}; ///< an instant has start == end
  SimTime end{};
  CommandKind command = CommandKind::none; ///< frame_char, ready, toggles, command_to_base
  std::uint8_t index = 0;                  ///< ack and sensor_char: k (1-based); time_of_flight: the group
  char character = 0;                      ///< modem characters: the character as sent
  bool retransmission = false;             ///< modem characters: sent again by the recovery protocol
  bool lost = false;                       ///< modem characters: vanished on the link
  bool corrupted = false;                  ///< modem characters: arrived with a parity error
  std::array<char, 8> text{};              ///< command_to_base, estop_kill: the command, NUL-terminated
  double translation_mps = 0.0;            ///< moving: signed translation velocity
  double rotation_radps = 0.0;             ///< moving: signed rotation velocity, CCW positive
  double echo_m = std::numeric_limits<double>::quiet_NaN(); ///< time_of_flight: distance answered; NaN: no echo
  double x_m = 0.0; ///< time_of_flight, estop: the robot's pose then (ground truth,
  double y_m = 0.0; ///< for paths and figures; the host never sees it)
  double heading_rad = 0.0;
  std::uint32_t object = 0; ///< estop: what it came close to (nearest_object's index; in a group Arena::trace_object's)
  std::uint32_t module = 0; ///< decide: the module whose action moves the robot
  std::uint32_t state = 0;  ///< decide: the decoded state (that module's condition)
  std::uint32_t action_bits = 0;   ///< decide: the action
  std::uint32_t stall_counter = 0; ///< decide: the stall counter (§5.3.5)

  [[nodiscard]] SimTime duration() const { return end - start; }
  [[nodiscard]] std::string_view command_text() const { return {text.data()}; }
  void set_text(std::string_view s);
};

[[nodiscard]] Track track_of(Phase p);
[[nodiscard]] bool is_instant(Phase p);

/// Names for viewers and tables. Sonar tracks and phases name their group (`group_names`).
[[nodiscard]] std::string track_name(const TraceEvent& e, const std::vector<std::string>& group_names);
[[nodiscard]] std::string phase_name(const TraceEvent& e, const std::vector<std::string>& group_names);
/// A short free-form argument: the character and its fate, the command, the velocities, the echo.
[[nodiscard]] std::string detail(const TraceEvent& e);

class TraceSink {
public:
  virtual void record(const TraceEvent& e) = 0;

protected:
  ~TraceSink() = default;
};

/// A device's handle on the trial's sink (which may be absent: then nothing is recorded).
class Tracer {
public:
  explicit Tracer(TraceSink* sink = nullptr) : sink_(sink) {}
  [[nodiscard]] bool on() const { return sink_ != nullptr; }
  void record(const TraceEvent& e) const {
    if (sink_) sink_->record(e);
  }
  void span(Phase p, SimTime start, SimTime end) const { record(TraceEvent{.phase = p, .start = start, .end = end}); }
  void instant(Phase p, SimTime at) const { span(p, at, at); }

private:
  TraceSink* sink_;
};

/// Link and device counters of one trial (or, summed, of a run).
struct LinkCounters {
  std::uint64_t modem_chars_up = 0;      ///< command computer -> host, retransmissions included
  std::uint64_t modem_chars_down = 0;    ///< host -> command computer, retransmissions included
  std::uint64_t chars_delivered = 0;     ///< arrived at the other end (intact or not)
  std::uint64_t chars_lost = 0;          ///< vanished on the modem (sent = delivered + lost)
  std::uint64_t chars_corrupted = 0;     ///< arrived with a parity error (and were discarded)
  std::uint64_t chars_retransmitted = 0; ///< characters sent again by the recovery protocol
  std::uint64_t cycles_abandoned = 0;    ///< execution cycles given up after max_retransmissions
  std::uint64_t packets_mismatched = 0;  ///< decoded packets that differ from what was packed: must stay 0
  std::uint64_t base_commands = 0;
  std::uint64_t base_errors = 0;
  std::uint64_t sonar_pings = 0;
  std::uint64_t cycles = 0; ///< sensor packets decoded by the host
  std::uint64_t events = 0;
  LinkCounters& operator+=(const LinkCounters& o);
};

} // namespace dqlcs::devices
