#include "dqlcs/devices/radio_modem.hpp"

#include <cassert>

namespace dqlcs::devices {

void RadioModem::send(Direction d, char c, const CharRole& role) {
  const SimTime start = idle_at();
  const SimTime end = start + char_time_;
  busy_until_ = end;
  (d == Direction::up ? counters_.modem_chars_up : counters_.modem_chars_down) += 1;
  if (role.retransmission) ++counters_.chars_retransmitted;
  assert(track_of(role.phase) == (d == Direction::up ? Track::modem_up : Track::modem_down));
  // A fault-free, untraced link (the common case) only queues the character: the draw and the
  // trace wait in a function of their own, so this one saves fewer registers a character (#32).
  if (faults_.enabled() || trace_.on()) return send_drawn_or_traced(d, c, role, start, end);
  sched_.schedule_at(end, *this, static_cast<std::uint32_t>(d), static_cast<std::uint8_t>(c));
}

[[gnu::noinline]] void RadioModem::send_drawn_or_traced(Direction d, char c, const CharRole& role, SimTime start,
                                                        SimTime end) {
  bool lost = false;
  bool corrupted = false;
  if (faults_.enabled()) { // one draw a character decides its fate
    const double u = rng_.uniform01();
    lost = u < faults_.loss_probability;
    corrupted = !lost && u < faults_.loss_probability + faults_.corruption_probability;
  }
  if (trace_.on())
    trace_.record({.phase = role.phase,
                   .start = start,
                   .end = end,
                   .command = role.command,
                   .index = role.index,
                   .character = c,
                   .retransmission = role.retransmission,
                   .lost = lost,
                   .corrupted = corrupted});
  if (lost) {
    ++counters_.chars_lost;
    return;
  }
  if (corrupted) {
    // One bit of the eight flips: even parity always catches a single-bit error.
    ++counters_.chars_corrupted;
    c = static_cast<char>(static_cast<unsigned char>(c) ^ (1U << rng_.below(8)));
  }
  sched_.schedule_at(end, *this, static_cast<std::uint32_t>(d),
                     static_cast<std::uint8_t>(c) | (corrupted ? 0x100U : 0U));
}

void RadioModem::on_event(std::uint32_t kind, std::uint64_t arg) {
  const char c = static_cast<char>(arg & 0xFF);
  const bool parity_ok = (arg & 0x100) == 0;
  ++counters_.chars_delivered;
  CharacterReceiver* to = static_cast<Direction>(kind) == Direction::down ? robot_end_ : host_end_;
  assert(to != nullptr && "the modem's ends are connected before the first character");
  to->receive(c, parity_ok);
}

} // namespace dqlcs::devices
