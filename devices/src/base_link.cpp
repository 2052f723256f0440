#include "dqlcs/devices/base_link.hpp"

namespace dqlcs::devices {

void BaseLink::transmit(std::string_view command) {
  const SimTime now = sched_.now();
  const SimTime end = now + time_of(command.size() + protocol::base_terminator);
  if (trace_.on()) {
    TraceEvent e{.phase = Phase::command_to_base, .start = now, .end = end, .command = command_kind(command)};
    e.set_text(command);
    trace_.record(e);
  }
  pending_.assign(command); // into the line's buffer: no allocation once it has grown
  sched_.schedule_at(end, *this, 0);
}

void BaseLink::on_event(std::uint32_t, std::uint64_t) {
  execute(pending_);
  if (listener_) listener_->on_base_sent();
}

void BaseLink::kill_now() { execute("KI"); }

void BaseLink::power_off() {
  close_motion();
  base_.power_off(sched_.now());
  segment_v_ = 0.0;
  segment_w_ = 0.0;
}

void BaseLink::execute(std::string_view command) {
  ++counters_.base_commands;
  if (base_.execute(command, sched_.now()) != B12Base::Result::ok) ++counters_.base_errors;
  const double v = base_.translation_velocity();
  const double w = base_.rotation_velocity();
  if (v == segment_v_ && w == segment_w_) return;
  close_motion();
  segment_v_ = v;
  segment_w_ = w;
  if (motion_) motion_->on_motion_changed();
}

void BaseLink::close_motion() {
  const SimTime now = sched_.now();
  if (trace_.on() && (segment_v_ != 0.0 || segment_w_ != 0.0) && now > moving_since_)
    trace_.record({.phase = Phase::moving,
                   .start = moving_since_,
                   .end = now,
                   .translation_mps = segment_v_,
                   .rotation_radps = segment_w_});
  moving_since_ = now;
}

} // namespace dqlcs::devices
