#include "dqlcs/devices/group_world.hpp"

#include "robot_rig.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace dqlcs::devices {

GroupWorld::GroupWorld(GroupModel model, std::vector<TraceSink*> traces)
    : model_(std::move(model)), traces_(std::move(traces)), counters_(model_.members.size()),
      last_pose_(model_.members.size()), last_estop_(model_.members.size()) {
  traces_.resize(model_.members.size(), nullptr);
  for (const auto& m : model_.members)
    streams_.push_back(std::make_unique<RobotStreams>(m.seed, model_.world.robot.groups));
}

GroupWorld::~GroupWorld() = default;

NamedStreams GroupWorld::random_streams() {
  NamedStreams out;
  for (std::size_t i = 0; i < streams_.size(); ++i)
    for (auto& s : streams_[i]->named(model_.world.robot.groups, model_.members[i].name + ".")) out.push_back(s);
  return out;
}

std::vector<std::optional<TrialResult>> GroupWorld::run_trial(const std::vector<TrialContext>& ctx,
                                                              const std::vector<Agent*>& agents) {
  const std::size_t n = model_.members.size();
  if (ctx.size() != n || agents.size() != n) throw std::invalid_argument("group world: one context and agent a member");
  std::vector<RobotBody> bodies;
  for (const auto& m : model_.members) bodies.push_back({m.name, model_.world.robot.radius_m, m.beacon_frequency});
  Arena arena(model_.world.map, std::move(bodies));
  Scheduler sched;
  std::size_t running = 0;
  std::vector<std::unique_ptr<RobotRig>> rigs(n);
  // Members are put in the arena in order, each drawing its start from its own stream.
  for (std::size_t i = 0; i < n; ++i) {
    if (agents[i] == nullptr) continue;
    const GroupMember& m = model_.members[i];
    if (ctx[i].start_index >= m.starts.size())
      throw std::out_of_range(
          fmt::format("group world: robot {} has no start pose {}", m.name, ctx[i].start_index + 1));
    const Pose start = streams_[i]->draw_start(m.starts[ctx[i].start_index]);
    counters_[i] = LinkCounters{};
    agents[i]->begin_trial(ctx[i]);
    ++running;
    rigs[i] = std::make_unique<RobotRig>(
        sched, model_.world, Tracer(traces_[i]), counters_[i], *streams_[i], *agents[i], start,
        [&] {
          if (--running == 0) sched.stop();
        },
        &arena, i);
  }
  for (auto& rig : rigs)
    if (rig) rig->start();
  if (running > 0) sched.run_until(model_.world.timing.trial_limit);
  std::vector<std::optional<TrialResult>> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!rigs[i]) continue;
    if (!rigs[i]->finished)
      throw std::runtime_error(fmt::format("group world: robot {}'s trial {} did not end within {} s of simulated time",
                                           model_.members[i].name, ctx[i].trial,
                                           model_.world.timing.trial_limit.seconds()));
    rigs[i]->close();
    last_pose_[i] = rigs[i]->pose;
    last_estop_[i] = rigs[i]->contact;
    out[i] = rigs[i]->result();
  }
  events_ = sched.executed();
  // The scheduler's events are the group's: counted once, with the first member that ran (so a
  // group of one counts as the robot world does).
  for (std::size_t i = 0; i < n; ++i)
    if (rigs[i]) {
      counters_[i].events = events_;
      break;
    }
  return out;
}

} // namespace dqlcs::devices
