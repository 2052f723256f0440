#include "dqlcs/devices/protocol.hpp"

#include <algorithm>

#include "dqlcs/core/sensor_packet.hpp"

namespace dqlcs::devices {

std::size_t poll_index(char c) {
  return (c >= protocol::first_poll + 1 && c <= protocol::first_poll + 15)
      ? static_cast<std::size_t>(c - protocol::first_poll) + 1
      : 0;
}

CommandKind command_kind(std::string_view command) {
  if (command == "KI") return CommandKind::kill;
  const bool translation = !command.empty() && command[0] == 'T';
  if (command.size() > protocol::direction_chars)
    return translation ? CommandKind::translation_velocity : CommandKind::rotation_velocity;
  return translation ? CommandKind::translation_direction : CommandKind::rotation_direction;
}

std::string_view command_name(CommandKind k) {
  switch (k) {
  case CommandKind::translation_direction: return "translation direction";
  case CommandKind::translation_velocity: return "translation velocity";
  case CommandKind::rotation_direction: return "rotation direction";
  case CommandKind::rotation_velocity: return "rotation velocity";
  case CommandKind::kill: return "kill";
  case CommandKind::none: break;
  }
  return "";
}

bool valid_command(std::string_view c) {
  if (c == "T+" || c == "T-" || c == "R+" || c == "R-" || c == "KI") return true;
  return c.size() == protocol::velocity_chars && (c.substr(0, 3) == "TV " || c.substr(0, 3) == "RV ") &&
      hex4_value(c.substr(3));
}

SimTime request_answer_time(const TimingDef& t, SimTime longest_echoes) {
  return t.package_time + t.modem.char_time() + longest_echoes;
}

SimTime frame_answer_time(const TimingDef& t, std::size_t command_chars) {
  return t.toggle_time * 2 +
      t.base_link.char_time() * static_cast<std::int64_t>(command_chars + protocol::base_terminator) +
      t.modem.char_time();
}

SimTime closed_form_cycle(const TimingDef& t, std::size_t groups, SimTime time_of_flight, std::size_t motor_commands,
                          std::uint32_t stall_counter) {
  const SimTime cm = t.modem.char_time();
  const auto n = static_cast<std::int64_t>(2 * groups); // sensor characters (two hex digits a group)
  SimTime total = cm;                                   // step 2: the request
  total += time_of_flight + t.package_time;             // step 3: the pings, then packing
  total += cm * n + cm * (n - 1);                       // the characters, and the acks that poll the next
  total += std::max(t.host_compute, cm);                // the final ack runs alongside the compute
  // Steps 4-11 per motor command: a direction frame and a velocity frame, each sent on the
  // modem, switched to the base, sent on the base link, switched back and answered by ready.
  const auto frame = [&](std::size_t chars) {
    return cm * static_cast<std::int64_t>(chars + protocol::frame_overhead) + frame_answer_time(t, chars);
  };
  total +=
      (frame(protocol::direction_chars) + frame(protocol::velocity_chars)) * static_cast<std::int64_t>(motor_commands);
  total += t.stretched_hold(stall_counter); // step 12: the hold and its stall extension
  return total;
}

double worst_case_trial_seconds(const TimingDef& t, std::size_t groups, SimTime longest_echoes,
                                std::uint32_t max_cycles) {
  constexpr std::size_t motor_commands = 2; // a rotation and a translation
  const double protocol = (closed_form_cycle(t, groups, longest_echoes, motor_commands, 0) - t.hold).seconds();
  double retries = 0.0;
  if (t.faults.enabled()) {
    const SimTime cm = t.modem.char_time();
    const double items = static_cast<double>(1 + 2 * groups + 2 * motor_commands); // request, characters, frames
    const SimTime longest_item = cm * static_cast<std::int64_t>(protocol::velocity_chars + protocol::frame_overhead) +
        frame_answer_time(t, protocol::velocity_chars);
    retries =
        items * static_cast<double>(t.faults.max_retransmissions) * (t.faults.ack_timeout + longest_item).seconds();
  }
  double holds = 0.0;
  for (std::uint32_t k = 0; k < max_cycles; ++k)
    holds += t.hold.seconds() * std::max(1.0, t.stall_factor * static_cast<double>(k));
  return static_cast<double>(max_cycles) * (protocol + retries) + holds;
}

} // namespace dqlcs::devices
