#include "dqlcs/devices/robot_world.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <optional>
#include <stdexcept>

namespace dqlcs::devices {
namespace {

// Protocol characters (ours: the thesis names their roles, not their codes).
constexpr char kRequest = 'S';    ///< host: "send sensor data" — poll for character 1 of a fresh packet (step 2)
constexpr char kFinalAck = 'K';   ///< host: acknowledges the last sensor character (§5.1.3)
constexpr char kFirstPoll = 'a';  ///< host: 'a' + k - 1 acknowledges character k - 1 and asks for character k
constexpr char kReady = '*';      ///< command computer: communication with the host established (steps 1, 7)
constexpr char kNak = '?';        ///< command computer: a command frame arrived damaged; send it again
constexpr char kEstopChar = '!';  ///< command computer: sent instead of sensor data after an E-stop (§5.1.4)
constexpr char kFrameBegin = '<'; ///< command transmission delimiters (§5.1.5)
constexpr char kFrameEnd = '>';

enum class Dir : std::uint32_t { down = 0, up = 1 }; ///< down: host -> robot; up: robot -> host
enum class Port : std::uint8_t { host, base };

/// Index k of a poll character for sensor character k (2..16), or 0.
std::size_t poll_index(char c) {
  return (c >= kFirstPoll + 1 && c <= kFirstPoll + 15) ? static_cast<std::size_t>(c - kFirstPoll) + 1 : 0;
}

/// The phase a command belongs to: "translation direction", "rotation velocity", "kill".
std::string command_phase(std::string_view command) {
  if (command == "KI") return "kill";
  const std::string axis = !command.empty() && command[0] == 'T' ? "translation" : "rotation";
  return axis + (command.size() > 2 ? " velocity" : " direction");
}

/// The command computer's check of a received frame: one of T+ T- R+ R- KI, TV hhhh, RV hhhh.
bool valid_command(std::string_view c) {
  if (c == "T+" || c == "T-" || c == "R+" || c == "R-" || c == "KI") return true;
  return c.size() == 7 && (c.substr(0, 3) == "TV " || c.substr(0, 3) == "RV ") && hex4_value(c.substr(3));
}

struct GroupSample {
  GroupReading reading;
  std::optional<double> distance; ///< what the ping answered (nullopt: no echo)
};

GroupSample sample_group(const WorldMap& map, const Pose& robot, const SensorGroupDef& g, bool missed) {
  const Pose at = mount_pose(robot, g);
  GroupSample s;
  s.distance = missed ? std::nullopt : sonar_distance(map, at, g.sonar);
  s.reading.range = scale_range(s.distance, g.sonar);
  s.reading.goal1 = ir_detects(map, at, g.goal1);
  s.reading.goal2 = ir_detects(map, at, g.goal2);
  s.reading.obstacle = bumper_detects(map, at, g.bumper);
  return s;
}

} // namespace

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

// ---------------------------------------------------------------------------------------------
// The devices of one trial. Each is an EventHandler on the trial's scheduler.

class RadioModem;
class SerialSwitch;
class BaseLink;
class CommandComputer;
class HostComputer;
class EstopMonitor;

struct RobotWorld::Trial {
  Trial(const WorldModel& m, TraceSink* tr, LinkCounters& c, RngStream& modem_rng, std::vector<RngStream>& rngs,
        Agent& a, TrialContext cx, Pose start);
  ~Trial();

  void span(std::string_view track, std::string_view name, SimTime s, SimTime e, std::string_view d = {}) {
    if (trace) trace->span(track, name, s, e, d);
  }
  void instant(std::string_view track, std::string_view name, std::string_view d = {}) {
    if (trace) trace->instant(track, name, sched.now(), d);
  }
  /// Call after anything that may change the base's velocities: the base track gets one "moving"
  /// span per stretch of constant non-zero velocities, its detail "<v> m/s <w> deg/s".
  void note_motion() {
    const double v = base.translation_velocity();
    const double w = base.rotation_velocity();
    if (v == segment_v && w == segment_w) return;
    close_motion();
    segment_v = v;
    segment_w = w;
  }
  void close_motion() {
    if ((segment_v != 0.0 || segment_w != 0.0) && sched.now() > moving_since)
      span("base", "moving", moving_since, sched.now(), fmt::format("{} m/s {} deg/s", segment_v, to_deg(segment_w)));
    moving_since = sched.now();
  }
  void finish(Outcome o);

  Scheduler sched;
  const WorldModel& model;
  TraceSink* trace;
  LinkCounters& counters;
  RngStream& modem_rng;
  std::vector<RngStream>& sonar_rngs;
  Agent& agent;
  TrialContext ctx;
  B12Base base;
  double segment_v = 0.0; ///< the base's velocities since moving_since (m/s, rad/s CCW)
  double segment_w = 0.0;
  SimTime moving_since{};
  std::unique_ptr<RadioModem> modem;
  std::unique_ptr<SerialSwitch> serial_switch;
  std::unique_ptr<BaseLink> base_link;
  std::unique_ptr<CommandComputer> cc;
  std::unique_ptr<HostComputer> host;
  std::unique_ptr<EstopMonitor> estop;
  Outcome outcome = Outcome::timeout;
  bool finished = false;
};

/// The pair of radio modems: one half-duplex channel, characters sent in FIFO order. With link
/// faults, a character may vanish or arrive with one bit flipped (caught by its parity bit).
class RadioModem final : public EventHandler {
public:
  explicit RadioModem(RobotWorld::Trial& t) : t_(t) {}
  void send(Dir d, char c, std::string_view phase, bool retransmission = false);
  /// When the last character queued so far will have been sent.
  [[nodiscard]] SimTime idle_at() const { return std::max(t_.sched.now(), busy_until_); }
  void on_event(std::uint32_t kind, std::uint64_t arg) override;

private:
  RobotWorld::Trial& t_;
  SimTime busy_until_{};
};

/// The logic switching circuit between the command computer's one serial port and host or base.
class SerialSwitch final : public EventHandler {
public:
  explicit SerialSwitch(RobotWorld::Trial& t) : t_(t) {}
  [[nodiscard]] Port position() const { return position_; }
  void toggle_to(Port p, const std::string& phase) {
    const SimTime now = t_.sched.now();
    t_.span("switch", (p == Port::base ? "toggle to base (" : "toggle to host (") + phase + ")", now,
            now + t_.model.timing.toggle_time);
    t_.sched.schedule_in(t_.model.timing.toggle_time, *this, static_cast<std::uint32_t>(p));
  }
  void on_event(std::uint32_t kind, std::uint64_t arg) override;

private:
  RobotWorld::Trial& t_;
  Port position_ = Port::host;
};

/// The wired serial line from the command computer to the base computer.
class BaseLink final : public EventHandler {
public:
  explicit BaseLink(RobotWorld::Trial& t) : t_(t) {}
  void transmit(std::string command) {
    const SimTime now = t_.sched.now();
    const SimTime end = now + t_.model.timing.base_link.char_time() * static_cast<std::int64_t>(command.size() + 1);
    t_.span("base_link", command_phase(command) + " to base", now, end, command);
    pending_ = std::move(command);
    t_.sched.schedule_at(end, *this, 0);
  }
  void on_event(std::uint32_t kind, std::uint64_t arg) override;

private:
  RobotWorld::Trial& t_;
  std::string pending_;
};

/// The command computer's execution cycle (§5.1.6).
class CommandComputer final : public EventHandler {
public:
  explicit CommandComputer(RobotWorld::Trial& t) : t_(t) {}
  void receive(char c, bool parity_ok);
  void on_switched();
  void on_base_sent();
  void estop_interrupt();
  void on_event(std::uint32_t kind, std::uint64_t arg) override;
  /// The hex characters of the last packet packed (for the integrity check, never for learning).
  [[nodiscard]] const std::string& packet() const { return hex_; }

private:
  enum Event : std::uint32_t { echo = 0, packaged = 1, kill = 2 };
  enum class State : std::uint8_t { idle, sensing, packaging, serving, framing, to_base, transmitting, to_host };
  void start_sensing();
  void poll_group();
  void send_hex(std::size_t index, bool again);

  RobotWorld::Trial& t_;
  State state_ = State::idle;
  bool estop_latched_ = false;
  std::size_t group_ = 0;
  std::array<GroupReading, kMaxSensorGroups> readings_{};
  std::string hex_;
  std::size_t last_sent_ = 0; ///< 1-based index of the last sensor character sent
  std::string buffer_;
  bool frame_damaged_ = false;
  std::string phase_;         ///< the phase of the frame being executed
};

/// The off-board host computer: requests data, acknowledges, decodes, runs the learner, commands.
/// Its track in a trace is a timeline: sense, compute, command, hold, stall extension, kill, recover.
class HostComputer final : public EventHandler {
public:
  explicit HostComputer(RobotWorld::Trial& t) : t_(t) {}
  void start() { request(); }
  void receive(char c, bool parity_ok);
  void on_event(std::uint32_t kind, std::uint64_t arg) override;
  void close_timeline() { phase(""); }

private:
  enum Event : std::uint32_t { computed = 0, hold_over = 1, timeout = 2 };
  enum class State : std::uint8_t { sensing, computing, commanding, ending, holding, done };
  void request();
  void poll(std::size_t index, bool again);
  void send_frame(bool again);
  void arm_timeout(SimTime nominal);
  void disarm() { ++token_; }
  void retry();
  void abandon_cycle();
  void hold(SimTime base, SimTime total);
  void phase(std::string_view next);
  Percept decode() const;

  RobotWorld::Trial& t_;
  State state_ = State::sensing;
  std::string received_;
  std::vector<std::string> frames_;
  std::size_t next_frame_ = 0;
  SimTime hold_{};
  SimTime base_hold_{};
  Outcome ending_ = Outcome::timeout;
  std::uint64_t token_ = 0;        ///< a timeout fires only if no answer came since it was armed
  std::uint32_t retries_ = 0;      ///< retransmissions of the item now awaited
  std::uint32_t abandoned_in_a_row_ = 0;
  std::string phase_;              ///< current timeline phase
  SimTime phase_since_{};
};

/// The E-stop: a watcher that trips on an imminent collision and interrupts the command computer.
class EstopMonitor final : public EventHandler {
public:
  explicit EstopMonitor(RobotWorld::Trial& t) : t_(t) {}
  void arm() { t_.sched.schedule_in(SimTime{}, *this, 0, 0, Priority::interrupt); }
  void on_event(std::uint32_t, std::uint64_t) override {
    if (t_.finished) return;
    t_.base.advance_to(t_.sched.now());
    if (clearance(t_.model.map, t_.base.pose().position, t_.model.robot.radius_m) <= t_.model.robot.estop.clearance_m) {
      t_.instant("estop", "E-stop");
      t_.cc->estop_interrupt();
      return;
    }
    t_.sched.schedule_in(t_.model.robot.estop.poll, *this, 0, 0, Priority::interrupt);
  }

private:
  RobotWorld::Trial& t_;
};

// ---------------------------------------------------------------------------------------------

RobotWorld::Trial::Trial(const WorldModel& m, TraceSink* tr, LinkCounters& c, RngStream& mr, std::vector<RngStream>& rngs,
                         Agent& a, TrialContext cx, Pose start)
    : model(m), trace(tr), counters(c), modem_rng(mr), sonar_rngs(rngs), agent(a), ctx(cx), base(m.robot.base, start, SimTime{}) {
  modem = std::make_unique<RadioModem>(*this);
  serial_switch = std::make_unique<SerialSwitch>(*this);
  base_link = std::make_unique<BaseLink>(*this);
  cc = std::make_unique<CommandComputer>(*this);
  host = std::make_unique<HostComputer>(*this);
  estop = std::make_unique<EstopMonitor>(*this);
}

RobotWorld::Trial::~Trial() = default;

void RobotWorld::Trial::finish(Outcome o) {
  outcome = o;
  finished = true;
  host->close_timeline();
  sched.stop();
}

void RadioModem::send(Dir d, char c, std::string_view phase, bool retransmission) {
  const SimTime start = idle_at();
  const SimTime end = start + t_.model.timing.modem.char_time();
  busy_until_ = end;
  (d == Dir::up ? t_.counters.modem_chars_up : t_.counters.modem_chars_down) += 1;
  if (retransmission) ++t_.counters.chars_retransmitted;
  const LinkFaultDef& f = t_.model.timing.faults;
  bool lost = false;
  bool corrupted = false;
  if (f.enabled()) {
    const double u = t_.modem_rng.uniform01();
    lost = u < f.loss_probability;
    corrupted = !lost && u < f.loss_probability + f.corruption_probability;
  }
  std::string detail(1, c);
  if (retransmission) detail += " again";
  if (lost) detail += " (lost)";
  if (corrupted) detail += " (corrupted)";
  t_.span(d == Dir::up ? "modem.up" : "modem.down", phase, start, end, detail);
  if (lost) {
    ++t_.counters.chars_lost;
    return;
  }
  if (corrupted) {
    // One bit of the eight flips: even parity always catches a single-bit error.
    ++t_.counters.chars_corrupted;
    c = static_cast<char>(static_cast<unsigned char>(c) ^ (1U << t_.modem_rng.below(8)));
  }
  t_.sched.schedule_at(end, *this, static_cast<std::uint32_t>(d),
                       static_cast<std::uint8_t>(c) | (corrupted ? 0x100U : 0U));
}

void RadioModem::on_event(std::uint32_t kind, std::uint64_t arg) {
  const char c = static_cast<char>(arg & 0xFF);
  const bool parity_ok = (arg & 0x100) == 0;
  ++t_.counters.chars_delivered;
  if (static_cast<Dir>(kind) == Dir::down)
    t_.cc->receive(c, parity_ok);
  else
    t_.host->receive(c, parity_ok);
}

void SerialSwitch::on_event(std::uint32_t kind, std::uint64_t) {
  position_ = static_cast<Port>(kind);
  t_.cc->on_switched();
}

void BaseLink::on_event(std::uint32_t, std::uint64_t) {
  ++t_.counters.base_commands;
  if (t_.base.execute(pending_, t_.sched.now()) != B12Base::Result::ok) ++t_.counters.base_errors;
  t_.note_motion();
  t_.cc->on_base_sent();
}

void CommandComputer::receive(char c, bool parity_ok) {
  if (t_.serial_switch->position() != Port::host) return; // the port listens to the base: lost
  if (!parity_ok) {
    if (state_ == State::framing) frame_damaged_ = true; // the frame will be refused at its end
    return;                                              // anything else: as if it never came
  }
  if (c == kRequest) {
    if (state_ == State::idle || state_ == State::serving || state_ == State::framing) {
      if (estop_latched_)
        t_.modem->send(Dir::up, kEstopChar, "E-stop char"); // step 3, E-stop branch
      else
        start_sensing();
    }
    return;
  }
  if (c == kFrameBegin && (state_ == State::idle || state_ == State::serving || state_ == State::framing)) {
    buffer_.clear();
    frame_damaged_ = false;
    state_ = State::framing; // step 4 / 8: receive a command into the buffer
    return;
  }
  switch (state_) {
  case State::serving:
    if (const std::size_t k = poll_index(c); k != 0 && k <= hex_.size()) send_hex(k, k <= last_sent_);
    break; // the final acknowledgement needs no answer
  case State::framing:
    if (c != kFrameEnd) {
      buffer_ += c;
      break;
    }
    if (frame_damaged_ || !valid_command(buffer_)) {
      state_ = State::idle;
      t_.modem->send(Dir::up, kNak, "NAK");
    } else if (estop_latched_) { // drive commands are discarded once the E-stop has killed the motors
      state_ = State::idle;
      t_.modem->send(Dir::up, kReady, "ready after " + command_phase(buffer_));
    } else {
      phase_ = command_phase(buffer_);
      state_ = State::to_base;
      t_.serial_switch->toggle_to(Port::base, phase_); // step 5 / 9
    }
    break;
  default: break;
  }
}

void CommandComputer::start_sensing() {
  state_ = State::sensing;
  group_ = 0;
  poll_group();
}

void CommandComputer::poll_group() {
  const auto& g = t_.model.robot.groups[group_];
  t_.base.advance_to(t_.sched.now());
  const bool missed = t_.sonar_rngs[group_].bernoulli(g.sonar.miss_probability);
  const GroupSample s = sample_group(t_.model.map, t_.base.pose(), g, missed);
  readings_[group_] = s.reading;
  ++t_.counters.sonar_pings;
  const SimTime tof = SimTime::from_seconds(echo_time_s(s.distance, g.sonar));
  t_.span("sonar." + g.name, "sonar " + g.name + " time of flight", t_.sched.now(), t_.sched.now() + tof,
          s.distance ? fmt::format("{:.3f} m", *s.distance) : std::string("no echo"));
  t_.sched.schedule_in(tof, *this, echo);
}

void CommandComputer::send_hex(std::size_t index, bool again) {
  last_sent_ = std::max(last_sent_, index);
  t_.modem->send(Dir::up, hex_[index - 1], fmt::format("sensor char {}", index), again);
}

void CommandComputer::on_event(std::uint32_t kind, std::uint64_t) {
  switch (kind) {
  case echo:
    if (++group_ < t_.model.robot.groups.size()) {
      poll_group();
    } else {
      state_ = State::packaging;
      t_.span("command_computer", "package", t_.sched.now(), t_.sched.now() + t_.model.timing.package_time);
      t_.sched.schedule_in(t_.model.timing.package_time, *this, packaged);
    }
    break;
  case packaged: {
    hex_.clear();
    for (std::size_t i = 0; i < t_.model.robot.groups.size(); ++i) {
      const auto h = byte_to_hex(pack_group(readings_[i]));
      hex_ += h[0];
      hex_ += h[1];
    }
    state_ = State::serving;
    last_sent_ = 0;
    send_hex(1, false); // the request itself asked for character 1
    break;
  }
  case kill:
    ++t_.counters.base_commands;
    t_.base.execute("KI", t_.sched.now());
    t_.note_motion();
    break;
  default: break;
  }
}

void CommandComputer::on_switched() {
  if (state_ == State::to_base) {
    state_ = State::transmitting;
    t_.base_link->transmit(buffer_); // step 6 / 10
  } else if (state_ == State::to_host) {
    state_ = State::idle;
    t_.modem->send(Dir::up, kReady, "ready after " + phase_); // step 7 / 11 -> 1: host link re-established
  }
}

void CommandComputer::on_base_sent() {
  state_ = State::to_host;
  t_.serial_switch->toggle_to(Port::host, phase_);
}

void CommandComputer::estop_interrupt() {
  if (estop_latched_) return;
  estop_latched_ = true;
  // The interrupt service routine switches to the base and sends KI (§5.1.4).
  const SimTime delay = t_.model.timing.toggle_time + t_.model.timing.base_link.char_time() * 3;
  t_.span("base_link", "kill to base (E-stop)", t_.sched.now(), t_.sched.now() + delay, "KI");
  t_.sched.schedule_in(delay, *this, kill, 0, Priority::interrupt);
}

void HostComputer::phase(std::string_view next) {
  const SimTime now = t_.sched.now();
  if (!phase_.empty() && now > phase_since_) t_.span("host", phase_, phase_since_, now);
  phase_ = std::string(next);
  phase_since_ = std::max(now, phase_since_);
}

void HostComputer::arm_timeout(SimTime nominal) {
  if (!t_.model.timing.faults.enabled()) return; // a perfect link needs no timers
  const SimTime at = t_.modem->idle_at() + nominal + t_.model.timing.faults.ack_timeout;
  t_.sched.schedule_at(at, *this, timeout, ++token_);
}

void HostComputer::request() {
  state_ = State::sensing;
  received_.clear();
  retries_ = 0;
  phase("sense");
  poll(1, false);
}

void HostComputer::poll(std::size_t index, bool again) {
  if (index == 1) { // the request; its nominal answer: every ping at its longest, packing, character 1
    t_.modem->send(Dir::down, kRequest, "request", again);
    SimTime sensing = t_.model.timing.package_time + t_.model.timing.modem.char_time();
    for (const auto& g : t_.model.robot.groups) sensing += SimTime::from_seconds(echo_time_s(std::nullopt, g.sonar));
    arm_timeout(sensing);
    return;
  }
  t_.modem->send(Dir::down, static_cast<char>(kFirstPoll + index - 1), fmt::format("ack {}", index - 1), again);
  arm_timeout(t_.model.timing.modem.char_time());
}

void HostComputer::send_frame(bool again) {
  const std::string& body = frames_[next_frame_];
  const std::string phase_name = command_phase(body) + " command";
  t_.modem->send(Dir::down, kFrameBegin, phase_name, again);
  for (const char c : body) t_.modem->send(Dir::down, c, phase_name, again);
  t_.modem->send(Dir::down, kFrameEnd, phase_name, again);
  const auto& tm = t_.model.timing;
  arm_timeout(tm.toggle_time * 2 + tm.base_link.char_time() * static_cast<std::int64_t>(body.size() + 1) +
              tm.modem.char_time());
}

void HostComputer::retry() {
  if (retries_ >= t_.model.timing.faults.max_retransmissions) {
    abandon_cycle();
    return;
  }
  ++retries_;
  if (state_ == State::sensing)
    poll(received_.size() + 1, true);
  else if (state_ == State::commanding || state_ == State::ending)
    send_frame(true);
}

void HostComputer::abandon_cycle() {
  disarm();
  ++t_.counters.cycles_abandoned;
  t_.instant("host", "cycle abandoned");
  if (++abandoned_in_a_row_ >= t_.model.timing.faults.link_failure_after) {
    t_.finish(Outcome::link_failure);
    return;
  }
  // Give the link a hold's time, then ask for fresh sensor data.
  phase("recover");
  state_ = State::holding;
  t_.sched.schedule_in(t_.model.timing.hold, *this, hold_over);
}

Percept HostComputer::decode() const {
  Percept p;
  p.group_count = static_cast<std::uint8_t>(t_.model.robot.groups.size());
  for (std::size_t i = 0; i < p.group_count; ++i) {
    const auto hi = hex_value(received_[2 * i]);
    const auto lo = hex_value(received_[2 * i + 1]);
    p.groups[i] = unpack_group(static_cast<std::uint8_t>((*hi << 4) | *lo));
  }
  return p;
}

void HostComputer::receive(char c, bool parity_ok) {
  if (state_ == State::done || state_ == State::holding || state_ == State::computing) return;
  if (!parity_ok) { // a damaged character: ask again at once (a repeated command is harmless)
    disarm();
    retry();
    return;
  }
  if (state_ == State::sensing) {
    if (c == kEstopChar) {
      disarm();
      state_ = State::done;
      t_.agent.on_estop();
      t_.finish(Outcome::estop);
      return;
    }
    if (!hex_value(c)) return; // not sensor data (a late answer to something else)
    disarm();
    retries_ = 0;
    received_ += c;
    const std::size_t n = 2 * t_.model.robot.groups.size();
    if (received_.size() < n) {
      poll(received_.size() + 1, false); // acknowledges this character, asks for the next
      return;
    }
    t_.modem->send(Dir::down, kFinalAck, fmt::format("ack {}", n));
    state_ = State::computing;
    phase("compute");
    t_.sched.schedule_in(t_.model.timing.host_compute, *this, computed);
    return;
  }
  // Commanding or ending: each frame is answered by ready, or by NAK when it arrived damaged.
  if (c == kNak) {
    disarm();
    retry();
    return;
  }
  if (c != kReady) return;
  disarm();
  retries_ = 0;
  if (++next_frame_ < frames_.size()) {
    send_frame(false);
  } else if (state_ == State::ending) {
    state_ = State::done;
    t_.finish(ending_);
  } else {
    hold(base_hold_, hold_);
  }
}

void HostComputer::hold(SimTime base, SimTime total) {
  phase("");
  const SimTime now = t_.sched.now();
  t_.span("host", "hold", now, now + std::min(base, total));
  if (total > base) t_.span("host", "stall extension", now + base, now + total);
  phase_since_ = now + total;
  state_ = State::holding;
  t_.sched.schedule_in(total, *this, hold_over);
}

void HostComputer::on_event(std::uint32_t kind, std::uint64_t arg) {
  if (state_ == State::done) return;
  if (kind == timeout) {
    if (arg == token_) retry();
    return;
  }
  if (kind == hold_over) {
    request();
    return;
  }
  // computed: the learner cycle on the decoded message.
  abandoned_in_a_row_ = 0;
  ++t_.counters.cycles;
  if (received_ != t_.cc->packet()) ++t_.counters.packets_mismatched;
  const Percept p = decode();
  const Decision d = t_.agent.on_percept(p);
  frames_.clear();
  next_frame_ = 0;
  if (d.kind == Decision::Kind::act) {
    for (std::uint8_t i = 0; i < d.action.count; ++i) {
      frames_.push_back(direction_command(d.action.commands[i]));
      frames_.push_back(velocity_command(d.action.commands[i]));
    }
    // §5.3.5: "the duration of the present clock cycle is extended by a factor of this error value".
    const double factor = std::max(1.0, t_.model.timing.stall_factor * static_cast<double>(d.stall_counter));
    base_hold_ = t_.model.timing.hold;
    hold_ = t_.model.timing.hold.scaled(factor);
    state_ = State::commanding;
    phase("command");
    t_.instant("host", "decide", fmt::format("state {} action {} stall {}", d.state, d.action_bits, d.stall_counter));
  } else {
    frames_.push_back("KI");
    ending_ = d.kind == Decision::Kind::goal ? Outcome::goal : Outcome::timeout;
    state_ = State::ending;
    phase("kill");
    t_.instant("host", d.kind == Decision::Kind::goal ? "goal" : "timeout");
  }
  send_frame(false);
}

// ---------------------------------------------------------------------------------------------

RobotWorld::RobotWorld(WorldModel model, TraceSink* trace)
    : model_(std::move(model)), trace_(trace), start_rng_(model_.seed, "start"), modem_rng_(model_.seed, "modem") {
  for (const auto& g : model_.robot.groups) sonar_rngs_.emplace_back(model_.seed, "sonar." + g.name);
}

RobotWorld::~RobotWorld() = default;

Percept RobotWorld::sense_at(const Pose& pose) const {
  Percept p;
  p.group_count = static_cast<std::uint8_t>(model_.robot.groups.size());
  for (std::size_t i = 0; i < p.group_count; ++i)
    p.groups[i] = sample_group(model_.map, pose, model_.robot.groups[i], false).reading;
  return p;
}

TrialResult RobotWorld::run_trial(const TrialContext& ctx, Agent& agent) {
  if (ctx.start_index >= model_.starts.size()) throw std::out_of_range("robot world: no such start pose");
  const StartPose& sp = model_.starts[ctx.start_index];
  Pose start = sp.pose;
  // Always three draws, so a jitter of zero leaves the stream where a non-zero one would.
  start.position.x() += sp.jitter_m * (2.0 * start_rng_.uniform01() - 1.0);
  start.position.y() += sp.jitter_m * (2.0 * start_rng_.uniform01() - 1.0);
  start.heading_rad = wrap_angle(start.heading_rad + sp.jitter_rad * (2.0 * start_rng_.uniform01() - 1.0));

  counters_ = LinkCounters{};
  agent.begin_trial(ctx);
  Trial trial(model_, trace_, counters_, modem_rng_, sonar_rngs_, agent, ctx, start);
  trial.estop->arm();
  trial.host->start();
  trial.sched.run_until(model_.trial_time_limit);
  if (!trial.finished)
    throw std::runtime_error(fmt::format("robot world: trial {} did not end within {} s of simulated time", ctx.trial,
                                         model_.trial_time_limit.seconds()));
  trial.base.advance_to(trial.sched.now());
  trial.close_motion();
  last_pose_ = trial.base.pose();
  counters_.events = trial.sched.executed();

  TrialResult r;
  r.outcome = trial.outcome;
  r.cycles = agent.cycles();
  r.duration = trial.sched.now();
  r.cost = agent.trial_cost();
  return r;
}

} // namespace dqlcs::devices
