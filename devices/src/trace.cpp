#include "dqlcs/devices/trace.hpp"

#include "dqlcs/devices/geometry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace dqlcs::devices {

void TraceEvent::set_text(std::string_view s) {
  text.fill('\0');
  std::copy_n(s.begin(), std::min(s.size(), text.size() - 1), text.begin());
}

Track track_of(Phase p) {
  switch (p) {
  case Phase::request:
  case Phase::ack:
  case Phase::frame_char: return Track::modem_down;
  case Phase::sensor_char:
  case Phase::ready:
  case Phase::nak:
  case Phase::estop_char: return Track::modem_up;
  case Phase::package: return Track::command_computer;
  case Phase::time_of_flight: return Track::sonar;
  case Phase::toggle_to_base:
  case Phase::toggle_to_host: return Track::serial_switch;
  case Phase::command_to_base:
  case Phase::estop_kill: return Track::base_link;
  case Phase::moving: return Track::base;
  case Phase::estop: return Track::estop;
  case Phase::bus_frame:
  case Phase::bus_collision: return Track::bus;
  default: return Track::host;
  }
}

bool is_instant(Phase p) {
  return p == Phase::decide || p == Phase::goal || p == Phase::timeout || p == Phase::cycle_abandoned ||
      p == Phase::estop;
}

std::string track_name(const TraceEvent& e, const std::vector<std::string>& group_names) {
  switch (track_of(e.phase)) {
  case Track::host: return "host";
  case Track::modem_down: return "modem.down";
  case Track::modem_up: return "modem.up";
  case Track::command_computer: return "command_computer";
  case Track::serial_switch: return "switch";
  case Track::base_link: return "base_link";
  case Track::base: return "base";
  case Track::sonar: return "sonar." + group_names.at(e.index);
  case Track::estop: return "estop";
  case Track::bus: return "bus";
  }
  return "";
}

std::string phase_name(const TraceEvent& e, const std::vector<std::string>& group_names) {
  const std::string_view command = command_name(e.command);
  switch (e.phase) {
  case Phase::sense: return "sense";
  case Phase::compute: return "compute";
  case Phase::command: return "command";
  case Phase::kill: return "kill";
  case Phase::recover: return "recover";
  case Phase::hold: return "hold";
  case Phase::stall_extension: return "stall extension";
  case Phase::decide: return "decide";
  case Phase::goal: return "goal";
  case Phase::timeout: return "timeout";
  case Phase::cycle_abandoned: return "cycle abandoned";
  case Phase::request: return "request";
  case Phase::ack: return fmt::format("ack {}", e.index);
  case Phase::frame_char: return fmt::format("{} command", command);
  case Phase::sensor_char: return fmt::format("sensor char {}", e.index);
  case Phase::ready: return fmt::format("ready after {}", command);
  case Phase::nak: return "NAK";
  case Phase::estop_char: return "E-stop char";
  case Phase::package: return "package";
  case Phase::time_of_flight: return fmt::format("sonar {} time of flight", group_names.at(e.index));
  case Phase::toggle_to_base: return fmt::format("toggle to base ({})", command);
  case Phase::toggle_to_host: return fmt::format("toggle to host ({})", command);
  case Phase::command_to_base: return fmt::format("{} to base", command);
  case Phase::estop_kill: return "kill to base (E-stop)";
  case Phase::moving: return "moving";
  case Phase::estop: return "E-stop";
  case Phase::bus_frame: return fmt::format("frame from robot {}", e.index + 1);
  case Phase::bus_collision: return "collision";
  }
  return "";
}

std::string detail(const TraceEvent& e) {
  switch (track_of(e.phase)) {
  case Track::modem_down:
  case Track::modem_up: {
    std::string d(1, e.character);
    if (e.retransmission) d += " again";
    if (e.lost) d += " (lost)";
    if (e.corrupted) d += " (corrupted)";
    return d;
  }
  case Track::base_link: return std::string(e.command_text());
  case Track::base: // + 0.0: a velocity of -0 reads as 0
    return fmt::format("{} m/s {} deg/s", e.translation_mps + 0.0, to_deg(e.rotation_radps) + 0.0);
  case Track::sonar: return std::isnan(e.echo_m) ? std::string("no echo") : fmt::format("{:.3f} m", e.echo_m);
  case Track::bus: return e.lost ? std::string("lost") : std::string();
  default: break;
  }
  if (e.phase == Phase::decide)
    return fmt::format("state {} action {} stall {}", e.state, e.action_bits, e.stall_counter);
  return "";
}

LinkCounters& LinkCounters::operator+=(const LinkCounters& o) {
  modem_chars_up += o.modem_chars_up;
  modem_chars_down += o.modem_chars_down;
  chars_delivered += o.chars_delivered;
  chars_lost += o.chars_lost;
  chars_corrupted += o.chars_corrupted;
  chars_retransmitted += o.chars_retransmitted;
  cycles_abandoned += o.cycles_abandoned;
  packets_mismatched += o.packets_mismatched;
  base_commands += o.base_commands;
  base_errors += o.base_errors;
  sonar_pings += o.sonar_pings;
  cycles += o.cycles;
  events += o.events;
  return *this;
}

} // namespace dqlcs::devices
