#include "dqlcs/devices/robot_world.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <optional>
#include <stdexcept>

namespace dqlcs::devices {
namespace {

// Protocol characters (ours: the thesis names their roles, not their codes).
constexpr char kRequest = 'S';    ///< host: "send sensor data" (step 2)
constexpr char kAck = 'K';        ///< host: acknowledges each sensor character (§5.1.3)
constexpr char kReady = '*';      ///< command computer: communication with the host established (steps 1, 7)
constexpr char kEstopChar = '!';  ///< command computer: sent instead of sensor data after an E-stop (§5.1.4)
constexpr char kFrameBegin = '<'; ///< command transmission delimiters (§5.1.5)
constexpr char kFrameEnd = '>';
constexpr char kBaseTerminator = '\r';

enum class Dir : std::uint32_t { down = 0, up = 1 }; ///< down: host -> robot; up: robot -> host
enum class Port : std::uint8_t { host, base };

std::string describe(char c) {
  switch (c) {
  case kRequest: return "request";
  case kAck: return "ack";
  case kReady: return "ready";
  case kEstopChar: return "estop";
  default: return std::string(1, c);
  }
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

// ---------------------------------------------------------------------------------------------
// The devices of one trial. Each is an EventHandler on the trial's scheduler.

class RadioModem;
class SerialSwitch;
class BaseLink;
class CommandComputer;
class HostComputer;
class EstopMonitor;

struct RobotWorld::Trial {
  Trial(const WorldModel& m, TraceSink* tr, LinkCounters& c, std::vector<RngStream>& rngs, Agent& a,
        TrialContext cx, Pose start);
  ~Trial();

  void span(std::string_view track, std::string_view name, SimTime s, SimTime e, std::string_view d = {}) {
    if (trace) trace->span(track, name, s, e, d);
  }
  void instant(std::string_view track, std::string_view name, std::string_view d = {}) {
    if (trace) trace->instant(track, name, sched.now(), d);
  }
  void finish(Outcome o) {
    outcome = o;
    finished = true;
    sched.stop();
  }

  Scheduler sched;
  const WorldModel& model;
  TraceSink* trace;
  LinkCounters& counters;
  std::vector<RngStream>& sonar_rngs;
  Agent& agent;
  TrialContext ctx;
  B12Base base;
  std::unique_ptr<RadioModem> modem;
  std::unique_ptr<SerialSwitch> serial_switch;
  std::unique_ptr<BaseLink> base_link;
  std::unique_ptr<CommandComputer> cc;
  std::unique_ptr<HostComputer> host;
  std::unique_ptr<EstopMonitor> estop;
  Outcome outcome = Outcome::timeout;
  bool finished = false;
};

/// The pair of radio modems: one half-duplex channel, characters sent in FIFO order.
class RadioModem final : public EventHandler {
public:
  explicit RadioModem(RobotWorld::Trial& t) : t_(t) {}
  void send(Dir d, char c);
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
  void toggle_to(Port p) {
    const SimTime now = t_.sched.now();
    t_.span("switch", p == Port::base ? "toggle to base" : "toggle to host", now, now + t_.model.timing.toggle_time);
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
    t_.span("base_link", command, now, end);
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
  void receive(char c);
  void on_switched();
  void on_base_sent();
  void estop_interrupt();
  void on_event(std::uint32_t kind, std::uint64_t arg) override;

private:
  enum Event : std::uint32_t { echo = 0, packaged = 1, kill = 2 };
  enum class State : std::uint8_t { idle, sensing, packaging, sending, framing, to_base, transmitting, to_host };
  void poll_group();
  void send_next_hex();

  RobotWorld::Trial& t_;
  State state_ = State::idle;
  bool estop_latched_ = false;
  std::size_t group_ = 0;
  std::array<GroupReading, kMaxSensorGroups> readings_{};
  std::string hex_;
  std::size_t hex_sent_ = 0;
  std::string buffer_;
  SimTime phase_start_{};
};

/// The off-board host computer: requests data, acknowledges, decodes, runs the learner, commands.
class HostComputer final : public EventHandler {
public:
  explicit HostComputer(RobotWorld::Trial& t) : t_(t) {}
  void start() { request(); }
  void receive(char c);
  void on_event(std::uint32_t kind, std::uint64_t arg) override;

private:
  enum Event : std::uint32_t { computed = 0, hold_over = 1 };
  enum class State : std::uint8_t { receiving, computing, commanding, ending };
  void request();
  void send_frame(const std::string& body);
  Percept decode() const;

  RobotWorld::Trial& t_;
  State state_ = State::receiving;
  std::string received_;
  std::vector<std::string> frames_;
  std::size_t next_frame_ = 0;
  SimTime hold_{};
  Outcome ending_ = Outcome::timeout;
  SimTime compute_start_{};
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

RobotWorld::Trial::Trial(const WorldModel& m, TraceSink* tr, LinkCounters& c, std::vector<RngStream>& rngs, Agent& a,
                         TrialContext cx, Pose start)
    : model(m), trace(tr), counters(c), sonar_rngs(rngs), agent(a), ctx(cx), base(m.robot.base, start, SimTime{}) {
  modem = std::make_unique<RadioModem>(*this);
  serial_switch = std::make_unique<SerialSwitch>(*this);
  base_link = std::make_unique<BaseLink>(*this);
  cc = std::make_unique<CommandComputer>(*this);
  host = std::make_unique<HostComputer>(*this);
  estop = std::make_unique<EstopMonitor>(*this);
}

RobotWorld::Trial::~Trial() = default;

void RadioModem::send(Dir d, char c) {
  const SimTime start = std::max(t_.sched.now(), busy_until_);
  const SimTime end = start + t_.model.timing.modem.char_time();
  busy_until_ = end;
  if (d == Dir::up)
    ++t_.counters.modem_chars_up;
  else
    ++t_.counters.modem_chars_down;
  t_.span(d == Dir::up ? "modem.up" : "modem.down", describe(c), start, end);
  t_.sched.schedule_at(end, *this, static_cast<std::uint32_t>(d), static_cast<std::uint8_t>(c));
}

void RadioModem::on_event(std::uint32_t kind, std::uint64_t arg) {
  const char c = static_cast<char>(arg);
  if (static_cast<Dir>(kind) == Dir::down)
    t_.cc->receive(c);
  else
    t_.host->receive(c);
}

void SerialSwitch::on_event(std::uint32_t kind, std::uint64_t) {
  position_ = static_cast<Port>(kind);
  t_.cc->on_switched();
}

void BaseLink::on_event(std::uint32_t, std::uint64_t) {
  ++t_.counters.base_commands;
  if (t_.base.execute(pending_, t_.sched.now()) != B12Base::Result::ok) ++t_.counters.base_errors;
  t_.cc->on_base_sent();
}

void CommandComputer::receive(char c) {
  if (t_.serial_switch->position() != Port::host) return; // the port listens to the base: lost
  switch (state_) {
  case State::idle:
    if (c == kRequest) {
      if (estop_latched_) {
        t_.modem->send(Dir::up, kEstopChar); // step 3, E-stop branch
      } else {
        state_ = State::sensing;
        group_ = 0;
        phase_start_ = t_.sched.now();
        poll_group();
      }
    } else if (c == kFrameBegin) {
      buffer_.clear();
      state_ = State::framing; // step 4 / 8: receive a command into the buffer
    }
    break;
  case State::framing:
    if (c == kFrameEnd) {
      if (estop_latched_) { // drive commands are discarded once the E-stop has killed the motors
        t_.modem->send(Dir::up, kReady);
        state_ = State::idle;
      } else {
        state_ = State::to_base;
        t_.serial_switch->toggle_to(Port::base); // step 5 / 9
      }
    } else {
      buffer_ += c;
    }
    break;
  case State::sending:
    if (c == kAck) send_next_hex();
    break;
  default: break;
  }
}

void CommandComputer::poll_group() {
  const auto& g = t_.model.robot.groups[group_];
  t_.base.advance_to(t_.sched.now());
  const bool missed = t_.sonar_rngs[group_].bernoulli(g.sonar.miss_probability);
  const GroupSample s = sample_group(t_.model.map, t_.base.pose(), g, missed);
  readings_[group_] = s.reading;
  ++t_.counters.sonar_pings;
  const SimTime tof = SimTime::from_seconds(echo_time_s(s.distance, g.sonar));
  t_.span("sonar." + g.name, "ping", t_.sched.now(), t_.sched.now() + tof,
          s.distance ? fmt::format("{:.3f} m", *s.distance) : std::string("no echo"));
  t_.sched.schedule_in(tof, *this, echo);
}

void CommandComputer::send_next_hex() {
  if (hex_sent_ == hex_.size()) {
    state_ = State::idle; // wait for the host's direction command (step 4)
    return;
  }
  t_.modem->send(Dir::up, hex_[hex_sent_++]);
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
    hex_sent_ = 0;
    state_ = State::sending;
    send_next_hex();
    break;
  }
  case kill:
    ++t_.counters.base_commands;
    t_.base.execute("KI", t_.sched.now());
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
    t_.modem->send(Dir::up, kReady); // step 7 / 11 -> 1: communication with the host re-established
  }
}

void CommandComputer::on_base_sent() {
  state_ = State::to_host;
  t_.serial_switch->toggle_to(Port::host);
}

void CommandComputer::estop_interrupt() {
  if (estop_latched_) return;
  estop_latched_ = true;
  // The interrupt service routine switches to the base and sends KI (§5.1.4).
  const SimTime delay = t_.model.timing.toggle_time + t_.model.timing.base_link.char_time() * 3;
  t_.span("base_link", "KI (E-stop)", t_.sched.now(), t_.sched.now() + delay);
  t_.sched.schedule_in(delay, *this, kill, 0, Priority::interrupt);
}

void HostComputer::request() {
  state_ = State::receiving;
  received_.clear();
  t_.modem->send(Dir::down, kRequest);
}

void HostComputer::send_frame(const std::string& body) {
  t_.modem->send(Dir::down, kFrameBegin);
  for (const char c : body) t_.modem->send(Dir::down, c);
  t_.modem->send(Dir::down, kFrameEnd);
}

Percept HostComputer::decode() const {
  Percept p;
  p.group_count = static_cast<std::uint8_t>(t_.model.robot.groups.size());
  for (std::size_t i = 0; i < p.group_count; ++i) {
    const auto hi = hex_value(received_[2 * i]);
    const auto lo = hex_value(received_[2 * i + 1]);
    if (!hi || !lo) throw std::runtime_error("host: sensor packet is not hex: '" + received_ + "'");
    p.groups[i] = unpack_group(static_cast<std::uint8_t>((*hi << 4) | *lo));
  }
  return p;
}

void HostComputer::receive(char c) {
  switch (state_) {
  case State::receiving:
    if (c == kEstopChar) {
      t_.agent.on_estop();
      t_.finish(Outcome::estop);
      return;
    }
    received_ += c;
    t_.modem->send(Dir::down, kAck);
    if (received_.size() == 2 * t_.model.robot.groups.size()) {
      state_ = State::computing;
      compute_start_ = t_.sched.now();
      t_.sched.schedule_in(t_.model.timing.host_compute, *this, computed);
    }
    break;
  case State::commanding:
  case State::ending:
    if (c != kReady) break;
    if (next_frame_ < frames_.size()) {
      send_frame(frames_[next_frame_++]);
    } else if (state_ == State::ending) {
      t_.finish(ending_);
    } else {
      t_.span("host", "hold", t_.sched.now(), t_.sched.now() + hold_);
      t_.sched.schedule_in(hold_, *this, hold_over);
    }
    break;
  default: break;
  }
}

void HostComputer::on_event(std::uint32_t kind, std::uint64_t) {
  if (kind == hold_over) {
    request();
    return;
  }
  const Percept p = decode();
  const Decision d = t_.agent.on_percept(p);
  t_.span("host", "compute", compute_start_, t_.sched.now(), received_);
  frames_.clear();
  next_frame_ = 0;
  if (d.kind == Decision::Kind::act) {
    for (std::uint8_t i = 0; i < d.action.count; ++i) {
      frames_.push_back(direction_command(d.action.commands[i]));
      frames_.push_back(velocity_command(d.action.commands[i]));
    }
    // §5.3.5: "the duration of the present clock cycle is extended by a factor of this error value".
    const double factor = std::max(1.0, t_.model.timing.stall_factor * static_cast<double>(d.stall_counter));
    hold_ = t_.model.timing.hold.scaled(factor);
    state_ = State::commanding;
    t_.instant("host", "decide", fmt::format("state {} action {} stall {}", d.state, d.action_bits, d.stall_counter));
  } else {
    frames_.push_back("KI");
    ending_ = d.kind == Decision::Kind::goal ? Outcome::goal : Outcome::timeout;
    state_ = State::ending;
    t_.instant("host", d.kind == Decision::Kind::goal ? "goal" : "timeout");
  }
  send_frame(frames_[next_frame_++]);
}

// ---------------------------------------------------------------------------------------------

RobotWorld::RobotWorld(WorldModel model, TraceSink* trace)
    : model_(std::move(model)), trace_(trace), start_rng_(model_.seed, "start") {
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
  Trial trial(model_, trace_, counters_, sonar_rngs_, agent, ctx, start);
  trial.estop->arm();
  trial.host->start();
  trial.sched.run_until(model_.trial_time_limit);
  if (!trial.finished)
    throw std::runtime_error(fmt::format("robot world: trial {} did not end within {} s of simulated time", ctx.trial,
                                         model_.trial_time_limit.seconds()));
  trial.base.advance_to(trial.sched.now());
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
