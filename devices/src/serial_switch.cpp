#include "dqlcs/devices/serial_switch.hpp"

namespace dqlcs::devices {

void SerialSwitch::toggle_to(Port p, CommandKind why) {
  const SimTime now = sched_.now();
  if (trace_.on())
    trace_.record({.phase = p == Port::base ? Phase::toggle_to_base : Phase::toggle_to_host,
                   .start = now,
                   .end = now + toggle_time_,
                   .command = why});
  sched_.schedule_in(toggle_time_, *this, static_cast<std::uint32_t>(p));
}

void SerialSwitch::on_event(std::uint32_t kind, std::uint64_t) {
  position_ = static_cast<Port>(kind);
  if (listener_) listener_->on_switched();
}

} // namespace dqlcs::devices
