#include "dqlcs/devices/command_computer.hpp"

#include <algorithm>
#include <limits>

namespace dqlcs::devices {

CommandComputer::CommandComputer(Scheduler& sched, const TimingDef& timing, CommandComputerPorts ports,
                                 LinkCounters& counters, Tracer trace)
    : sched_(sched), timing_(timing), ports_(ports), counters_(counters), trace_(trace) {
  optics_.reserve(ports_.groups.size());
  for (const auto& g : ports_.groups) optics_.emplace_back(g);
}

void CommandComputer::receive(char c, bool parity_ok) {
  if (ports_.serial_switch.position() != Port::host) return; // the port listens to the base: lost
  if (!parity_ok) {
    if (state_ == State::framing) frame_damaged_ = true; // the frame will be refused at its end
    return;                                              // anything else: as if it never came
  }
  if (c == protocol::request) { // step 2
    if (!listening()) return;
    if (estop_latched_)
      ports_.modem.send(Direction::up, protocol::estop, {.phase = Phase::estop_char}); // step 3, E-stop branch
    else
      start_sensing();
    return;
  }
  if (c == protocol::frame_begin && listening()) { // step 4 / 8: receive a command into the buffer
    buffer_.clear();
    frame_damaged_ = false;
    state_ = State::framing;
    return;
  }
  if (state_ == State::serving) {
    // Each poll acknowledges a character and asks for the next; the final ack needs no answer.
    if (const std::size_t k = poll_index(c); k != 0 && k <= hex_.size()) send_hex(k, k <= last_sent_);
  } else if (state_ == State::framing) {
    if (c == protocol::frame_end)
      end_frame();
    else
      buffer_ += c;
  }
}

void CommandComputer::end_frame() {
  const CommandKind kind = command_kind(buffer_);
  if (frame_damaged_ || !valid_command(buffer_)) {
    state_ = State::idle;
    ports_.modem.send(Direction::up, protocol::nak, {.phase = Phase::nak});
  } else if (estop_latched_) { // drive commands are discarded once the E-stop has killed the motors
    state_ = State::idle;
    ports_.modem.send(Direction::up, protocol::ready, {.phase = Phase::ready, .command = kind});
  } else {
    executing_ = kind;
    state_ = State::to_base;
    ports_.serial_switch.toggle_to(Port::base, executing_); // step 5 / 9
  }
}

void CommandComputer::start_sensing() { // step 3: read the sensors, a group at a time
  state_ = State::sensing;
  group_ = 0;
  poll_group();
}

void CommandComputer::poll_group() {
  const SensorGroupDef& g = ports_.groups[group_];
  ports_.base.advance_to(sched_.now());
  const bool missed = ports_.sonar_rngs[group_].bernoulli(g.sonar.miss_probability);
  const Pose& robot = ports_.base.pose();
  const Pose mount = mount_pose(robot, g, ports_.base.heading_trig());
  // In an arena, the map holds the other robots that could matter to the reading.
  const WorldMap& seen =
      ports_.arena != nullptr ? ports_.arena->view(ports_.self, sched_.now(), sensed_sectors(mount, g)) : ports_.map;
  const GroupSample s = sample_mount(seen, mount, g, optics_[group_], missed);
  readings_[group_] = s.reading;
  ++counters_.sonar_pings;
  const SimTime tof = SimTime::from_seconds(echo_time_s(s.distance, g.sonar));
  if (trace_.on())
    trace_.record({.phase = Phase::time_of_flight,
                   .start = sched_.now(),
                   .end = sched_.now() + tof,
                   .index = static_cast<std::uint8_t>(group_),
                   .echo_m = s.distance.value_or(std::numeric_limits<double>::quiet_NaN()),
                   .x_m = robot.position.x(),
                   .y_m = robot.position.y(),
                   .heading_rad = robot.heading_rad});
  sched_.schedule_in(tof, *this, echo);
}

void CommandComputer::send_hex(std::size_t index, bool again) {
  last_sent_ = std::max(last_sent_, index);
  ports_.modem.send(Direction::up, hex_[index - 1],
                    {.phase = Phase::sensor_char, .index = static_cast<std::uint8_t>(index), .retransmission = again});
}

void CommandComputer::on_event(std::uint32_t kind, std::uint64_t) {
  switch (kind) {
  case echo:
    if (++group_ < ports_.groups.size()) {
      poll_group();
    } else { // step 3: package
      state_ = State::packaging;
      trace_.span(Phase::package, sched_.now(), sched_.now() + timing_.package_time);
      sched_.schedule_in(timing_.package_time, *this, packaged);
    }
    break;
  case packaged:
    hex_.clear();
    for (std::size_t i = 0; i < ports_.groups.size(); ++i) {
      const auto h = byte_to_hex(pack_group(readings_[i]));
      hex_ += h[0];
      hex_ += h[1];
    }
    state_ = State::serving;
    last_sent_ = 0;
    send_hex(1, false); // step 3: transmit; the request itself asked for character 1
    break;
  case kill: ports_.base_link.kill_now(); break;
  default: break;
  }
}

void CommandComputer::on_switched() {
  if (state_ == State::to_base) {
    state_ = State::transmitting;
    ports_.base_link.transmit(buffer_); // step 6 / 10
  } else if (state_ == State::to_host) {
    state_ = State::idle; // step 7 / 11 -> 1: host link re-established
    ports_.modem.send(Direction::up, protocol::ready, {.phase = Phase::ready, .command = executing_});
  }
}

void CommandComputer::on_base_sent() {
  state_ = State::to_host;
  ports_.serial_switch.toggle_to(Port::host, executing_); // step 7 / 11
}

void CommandComputer::estop_interrupt() {
  if (estop_latched_) return;
  estop_latched_ = true;
  // The interrupt service routine switches to the base and sends KI and its terminator (§5.1.4).
  const SimTime delay =
      timing_.toggle_time + ports_.base_link.time_of(protocol::direction_chars + protocol::base_terminator);
  TraceEvent e{
      .phase = Phase::estop_kill, .start = sched_.now(), .end = sched_.now() + delay, .command = CommandKind::kill};
  e.set_text("KI");
  trace_.record(e);
  sched_.schedule_in(delay, *this, kill, 0, Priority::interrupt);
}

} // namespace dqlcs::devices
