#include "dqlcs/devices/robot_world.hpp"

#include "dqlcs/core/scheduler.hpp"
#include "dqlcs/devices/base_link.hpp"
#include "dqlcs/devices/command_computer.hpp"
#include "dqlcs/devices/host_computer.hpp"
#include "dqlcs/devices/radio_modem.hpp"
#include "dqlcs/devices/serial_switch.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace dqlcs::devices {
namespace {

std::string sonar_stream_name(const std::string& group) { return "sonar." + group; }

/// The devices of one trial, wired together on the trial's scheduler.
class Trial final : public TrialEnd {
public:
  Trial(const WorldModel& m, Tracer trace, LinkCounters& counters, RngStream& modem_rng,
        std::vector<RngStream>& sonar_rngs, Agent& agent, Pose start)
      : base(m.robot.base, start, SimTime{}), modem(sched, m.timing.modem, m.timing.faults, modem_rng, counters, trace),
        serial_switch(sched, m.timing.toggle_time, trace), base_link(sched, m.timing.base_link, base, counters, trace),
        command_computer(sched, m.timing, {m.map, m.robot.groups, sonar_rngs, base, modem, serial_switch, base_link},
                         counters, trace),
        host(sched, m.timing, m.robot.groups.size(), longest_echoes(m.robot.groups),
             {modem, agent, *this, command_computer.packet()}, counters, trace),
        estop(sched, m.map, m.robot.radius_m, m.robot.estop, base, command_computer, trace) {
    modem.connect(command_computer, host);
    serial_switch.connect(command_computer);
    base_link.connect(command_computer, estop);
  }

  void end_trial(Outcome o) override {
    outcome = o;
    finished = true;
    host.close_timeline();
    sched.stop();
  }

  Scheduler sched;
  B12Base base;
  RadioModem modem;
  SerialSwitch serial_switch;
  BaseLink base_link;
  CommandComputer command_computer;
  HostComputer host;
  EstopMonitor estop;
  Outcome outcome = Outcome::timeout;
  bool finished = false;
};

} // namespace

RobotWorld::RobotWorld(WorldModel model, TraceSink* trace)
    : model_(std::move(model)), trace_(trace), start_rng_(model_.seed, "start"), modem_rng_(model_.seed, "modem") {
  for (const auto& g : model_.robot.groups) sonar_rngs_.emplace_back(model_.seed, sonar_stream_name(g.name));
}

RobotWorld::~RobotWorld() = default;

NamedStreams RobotWorld::random_streams() {
  NamedStreams out{{"start", &start_rng_}, {"modem", &modem_rng_}};
  for (std::size_t i = 0; i < sonar_rngs_.size(); ++i)
    out.push_back({sonar_stream_name(model_.robot.groups[i].name), &sonar_rngs_[i]});
  return out;
}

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
  Trial trial(model_, Tracer(trace_), counters_, modem_rng_, sonar_rngs_, agent, start);
  trial.estop.arm();
  trial.host.start();
  trial.sched.run_until(model_.timing.trial_limit);
  if (!trial.finished)
    throw std::runtime_error(fmt::format("robot world: trial {} did not end within {} s of simulated time", ctx.trial,
                                         model_.timing.trial_limit.seconds()));
  trial.base.advance_to(trial.sched.now());
  trial.base_link.close_motion();
  last_pose_ = trial.base.pose();
  last_estop_ = trial.estop.contact();
  counters_.events = trial.sched.executed();

  TrialResult r;
  r.outcome = trial.outcome;
  r.cycles = agent.cycles();
  r.duration = trial.sched.now();
  r.cost = agent.trial_cost();
  return r;
}

} // namespace dqlcs::devices
