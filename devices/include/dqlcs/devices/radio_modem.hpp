#pragma once
// The pair of radio modems between the host and the command computer (§5.1.3): one half-duplex
// channel, characters sent in FIFO order, each a timed event. With link faults a character may
// vanish or arrive with one bit flipped, which its parity bit reveals.
#include "dqlcs/core/rng.hpp"
#include "dqlcs/core/scheduler.hpp"
#include "dqlcs/devices/protocol.hpp"
#include "dqlcs/devices/trace.hpp"

#include <cstdint>

namespace dqlcs::devices {

/// An end of the link: the command computer (down) or the host (up).
class CharacterReceiver {
public:
  /// `c` arrived; `parity_ok` is false when the link corrupted it.
  virtual void receive(char c, bool parity_ok) = 0;

protected:
  ~CharacterReceiver() = default;
};

enum class Direction : std::uint8_t { down = 0, up = 1 }; ///< down: host -> robot; up: robot -> host

/// What a character is for, as its trace event names it (the modem fills in the times, the
/// character and its fate, and builds the event only when a trace is recorded).
struct CharRole {
  Phase phase = Phase::request;
  CommandKind command = CommandKind::none; ///< frame_char, ready
  std::uint8_t index = 0;                  ///< ack and sensor_char: k (1-based)
  bool retransmission = false;             ///< sent again by the recovery protocol
};

class RadioModem final : public EventHandler {
public:
  RadioModem(Scheduler& sched, const SerialDef& line, const LinkFaultDef& faults, RngStream& rng,
             LinkCounters& counters, Tracer trace)
      : sched_(sched), char_time_(line.char_time()), faults_(faults), rng_(rng), counters_(counters), trace_(trace) {}
  /// Wires the two ends (before the first character).
  void connect(CharacterReceiver& robot_end, CharacterReceiver& host_end) {
    robot_end_ = &robot_end;
    host_end_ = &host_end;
  }

  /// Queues `c` behind the characters already queued. `role` names it in the trace.
  void send(Direction d, char c, const CharRole& role);
  /// When the last character queued so far will have been sent.
  [[nodiscard]] SimTime idle_at() const { return std::max(sched_.now(), busy_until_); }
  /// One character's time on the link.
  [[nodiscard]] SimTime char_time() const { return char_time_; }

  void on_event(std::uint32_t kind, std::uint64_t arg) override;

private:
  /// The rest of send() for a character that draws its fate or is traced, out of the common path.
  void send_drawn_or_traced(Direction d, char c, const CharRole& role, SimTime start, SimTime end);

  Scheduler& sched_;
  SimTime char_time_; ///< the line's character time, worked out once (#32)
  const LinkFaultDef& faults_;
  RngStream& rng_;
  LinkCounters& counters_;
  Tracer trace_;
  CharacterReceiver* robot_end_ = nullptr;
  CharacterReceiver* host_end_ = nullptr;
  SimTime busy_until_{};
};

} // namespace dqlcs::devices
