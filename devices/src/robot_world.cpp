#include "dqlcs/devices/robot_world.hpp"

#include "robot_rig.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace dqlcs::devices {

RobotStreams::RobotStreams(std::uint64_t seed, const std::vector<SensorGroupDef>& groups)
    : start(seed, "start"), modem(seed, "modem") {
  for (const auto& g : groups) sonar.emplace_back(seed, "sonar." + g.name);
}

NamedStreams RobotStreams::named(const std::vector<SensorGroupDef>& groups, const std::string& prefix) {
  NamedStreams out{{prefix + "start", &start}, {prefix + "modem", &modem}};
  for (std::size_t i = 0; i < sonar.size(); ++i) out.push_back({prefix + "sonar." + groups[i].name, &sonar[i]});
  return out;
}

Pose RobotStreams::draw_start(const StartPose& sp) {
  Pose p = sp.pose;
  p.position.x() += sp.jitter_m * (2.0 * start.uniform01() - 1.0);
  p.position.y() += sp.jitter_m * (2.0 * start.uniform01() - 1.0);
  p.heading_rad = wrap_angle(p.heading_rad + sp.jitter_rad * (2.0 * start.uniform01() - 1.0));
  return p;
}

RobotWorld::RobotWorld(WorldModel model, TraceSink* trace)
    : model_(std::move(model)), trace_(trace),
      streams_(std::make_unique<RobotStreams>(model_.seed, model_.robot.groups)) {}

RobotWorld::~RobotWorld() = default;

NamedStreams RobotWorld::random_streams() { return streams_->named(model_.robot.groups); }

Percept RobotWorld::sense_at(const Pose& pose) const {
  Percept p;
  p.group_count = static_cast<std::uint8_t>(model_.robot.groups.size());
  for (std::size_t i = 0; i < p.group_count; ++i)
    p.groups[i] = sample_group(model_.map, pose, model_.robot.groups[i], false).reading;
  return p;
}

TrialResult RobotWorld::run_trial(const TrialContext& ctx, Agent& agent) {
  if (ctx.start_index >= model_.starts.size()) throw std::out_of_range("robot world: no such start pose");
  const Pose start = streams_->draw_start(model_.starts[ctx.start_index]);
  counters_ = LinkCounters{};
  agent.begin_trial(ctx);
  Scheduler sched;
  RobotRig rig(sched, model_, Tracer(trace_), counters_, *streams_, agent, start, [&sched] { sched.stop(); });
  rig.start();
  sched.run_until(model_.timing.trial_limit);
  if (!rig.finished)
    throw std::runtime_error(fmt::format("robot world: trial {} did not end within {} s of simulated time", ctx.trial,
                                         model_.timing.trial_limit.seconds()));
  rig.close();
  last_pose_ = rig.pose;
  last_estop_ = rig.contact;
  counters_.events = sched.executed();
  return rig.result();
}

} // namespace dqlcs::devices
