#pragma once
// The link protocol between the host and Curly's command computer (§5.1.3, §5.1.5): the serial
// lines and their timing, the protocol characters, the command frames, and the closed-form time
// of one execution cycle that follows from them. A change to the framing and a change to the
// formula are made here, together.
#include "dqlcs/core/sim_time.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace dqlcs::devices {

/// One asynchronous serial character: bits_per_char / baud seconds, plus a fixed latency.
struct SerialDef {
  std::uint32_t baud = 9600;        ///< bits per second
  std::uint32_t bits_per_char = 10; ///< start + 8 data + stop
  SimTime latency{};                ///< added to every character (radio turnaround, buffering)
  [[nodiscard]] SimTime char_time() const {
    return SimTime::from_seconds(static_cast<double>(bits_per_char) / static_cast<double>(baud)) + latency;
  }
};

/// Faults of the radio link (ours: the thesis found the link the weak part of the robot). With
/// either probability above 0 the host runs stop-and-wait recovery: each sensor character is
/// polled by index, each command frame is validated by the command computer and answered, and a
/// missing or corrupted answer is asked for again after a timeout.
struct LinkFaultDef {
  double loss_probability = 0.0;              ///< a modem character vanishes (either direction), own RNG stream
  double corruption_probability = 0.0;        ///< one bit of a character flips; even parity (7E1) detects it
  SimTime ack_timeout = SimTime::from_ms(20); ///< wait beyond an answer's nominal time before asking again
  std::uint32_t max_retransmissions = 5;      ///< per character or command; then the cycle is abandoned
  std::uint32_t link_failure_after = 3;       ///< consecutive abandoned cycles that end the trial
  [[nodiscard]] bool enabled() const { return loss_probability > 0.0 || corruption_probability > 0.0; }
};

struct TimingDef {
  SerialDef modem{2400, 10, SimTime::from_ms(5)}; ///< host <-> command computer radio modems (§5.1.3; ours)
  SerialDef base_link{9600, 10, SimTime{}};       ///< command computer -> base computer serial line
  SimTime toggle_time = SimTime::from_ms(1);      ///< logic switching circuit toggle (§5.1.1; ours)
  SimTime package_time = SimTime::from_ms(1);     ///< packing the sensor bytes (ours)
  SimTime host_compute = SimTime::from_ms(20);    ///< host decode + one learner cycle (ours)
  SimTime hold = SimTime::from_ms(1000);          ///< action duration before the next request (§5.3.5; ours)
  double stall_factor = 1.0;                      ///< hold × max(1, stall_factor × stall counter) (§5.3.5)
  LinkFaultDef faults;                            ///< radio link faults and recovery (ours)
  /// Simulated time a trial may last ([timing] trial_limit_s). The compile step refuses a scenario
  /// whose worst-case trial could last longer, so a trial still running then is a stuck protocol:
  /// the run stops with an error.
  SimTime trial_limit = SimTime::from_s(7200);
  /// The hold the host keeps after a decision with this stall counter (§5.3.5: "the duration of
  /// the present clock cycle is extended by a factor of this error value").
  [[nodiscard]] SimTime stretched_hold(std::uint32_t stall_counter) const {
    return hold.scaled(std::max(1.0, stall_factor * static_cast<double>(stall_counter)));
  }
};

/// Protocol characters (ours: the thesis names their roles, not their codes).
namespace protocol {
inline constexpr char request = 'S';     ///< host: "send sensor data": poll for character 1 of a fresh packet (step 2)
inline constexpr char final_ack = 'K';   ///< host: acknowledges the last sensor character (§5.1.3)
inline constexpr char first_poll = 'a';  ///< host: 'a' + k - 1 acknowledges character k - 1 and asks for character k
inline constexpr char ready = '*';       ///< command computer: communication with the host established (steps 1, 7)
inline constexpr char nak = '?';         ///< command computer: a command frame arrived damaged; send it again
inline constexpr char estop = '!';       ///< command computer: sent instead of sensor data after an E-stop (§5.1.4)
inline constexpr char frame_begin = '<'; ///< command transmission delimiters (§5.1.5)
inline constexpr char frame_end = '>';
inline constexpr std::size_t frame_overhead = 2;  ///< modem characters of a frame beyond its command: '<' and '>'
inline constexpr std::size_t base_terminator = 1; ///< base-link characters beyond a command: its '\r'
inline constexpr std::size_t direction_chars = 2; ///< "T+", "R-", "KI" (Table 5.1)
inline constexpr std::size_t velocity_chars = 7;  ///< "TV hhhh", "RV hhhh" (Table 5.1)
} // namespace protocol

/// The poll character that acknowledges sensor character k - 1 and asks for character k (2..16).
[[nodiscard]] constexpr char poll_character(std::size_t k) { return static_cast<char>(protocol::first_poll + k - 1); }
/// Index k of a poll character for sensor character k (2..16), or 0.
[[nodiscard]] std::size_t poll_index(char c);

/// What a command frame asks of the base (Table 5.1).
enum class CommandKind : std::uint8_t {
  none,
  translation_direction, ///< T+ T-
  translation_velocity,  ///< TV hhhh
  rotation_direction,    ///< R+ R-
  rotation_velocity,     ///< RV hhhh
  kill,                  ///< KI
};
/// The kind of a command text ("T+", "RV 00C8", "KI"); unknown text reads as a rotation command.
[[nodiscard]] CommandKind command_kind(std::string_view command);
[[nodiscard]] constexpr bool is_direction(CommandKind k) {
  return k == CommandKind::translation_direction || k == CommandKind::rotation_direction;
}
/// "translation direction", "rotation velocity", "kill".
[[nodiscard]] std::string_view command_name(CommandKind k);
/// The command computer's check of a received frame: one of T+ T- R+ R- KI, TV hhhh, RV hhhh.
[[nodiscard]] bool valid_command(std::string_view command);

/// Longest time from the host's request to sensor character 1: every ping at its longest echo
/// (`longest_echoes`, summed over the groups), packing, and the character itself.
[[nodiscard]] SimTime request_answer_time(const TimingDef& t, SimTime longest_echoes);
/// Time from the end of a frame carrying `command_chars` characters to its answer: two toggles,
/// the command and its terminator on the base link, and the ready character.
[[nodiscard]] SimTime frame_answer_time(const TimingDef& t, std::size_t command_chars);

/// The closed form of one regular action cycle (§5.1.6; no retransmission, no E-stop) from the
/// timing parameters, the cycle's summed times of flight, the motor commands it sent (each a
/// direction and a velocity frame) and its stall counter.
[[nodiscard]] SimTime closed_form_cycle(const TimingDef& t, std::size_t groups, SimTime time_of_flight,
                                        std::size_t motor_commands, std::uint32_t stall_counter);

/// An upper bound, in seconds (a real number: it may exceed what SimTime holds), on the simulated
/// time of a trial of `max_cycles` cycles: every cycle at its longest (both motor commands, every
/// ping at its longest echo; with link faults, every character and frame retransmitted the most
/// times allowed) and the stall counter rising every cycle, so cycle k holds hold × max(1,
/// stall_factor × k). The compile step compares it with trial_limit.
[[nodiscard]] double worst_case_trial_seconds(const TimingDef& t, std::size_t groups, SimTime longest_echoes,
                                              std::uint32_t max_cycles);

} // namespace dqlcs::devices
