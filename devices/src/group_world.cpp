#include "dqlcs/devices/group_world.hpp"

#include "robot_rig.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace dqlcs::devices {
namespace {

/// A member's part in the exchange: between its host and its learner it counts the cycles and
/// broadcasts the learner's best classifiers when the sharing policy says; it merges what the
/// bus brings. The host still hands the learner decoded sensor bytes only.
class Sharer final : public Agent, public BusReceiver {
public:
  Sharer(Agent& learner, ClassifierExchange& exchange, const SharingDef& def, Bus& bus, std::size_t self,
         SharingCounters& counters, std::uint64_t& cycles)
      : learner_(learner), exchange_(exchange), def_(def), bus_(bus), self_(self), counters_(counters),
        cycles_(cycles) {}

  void begin_trial(const TrialContext& ctx) override { learner_.begin_trial(ctx); }
  Decision on_percept(const Percept& p) override {
    const Decision d = learner_.on_percept(p);
    if (d.kind == Decision::Kind::act && def_.every_cycles > 0 && ++cycles_ % def_.every_cycles == 0) broadcast();
    return d;
  }
  void on_estop() override { learner_.on_estop(); }
  [[nodiscard]] std::uint32_t cycles() const override { return learner_.cycles(); }
  [[nodiscard]] double trial_cost() const override { return learner_.trial_cost(); }

  void trial_ended() {
    if (def_.at_trial_end) broadcast();
  }
  void on_frame(std::size_t, const SharedClassifier& c) override {
    ++counters_.received;
    switch (exchange_.take(c, def_.merge)) {
    case MergeOutcome::merged: ++counters_.merged; break;
    case MergeOutcome::kept: ++counters_.kept; break;
    case MergeOutcome::unmatched: ++counters_.unmatched; break;
    }
  }

private:
  void broadcast() {
    for (const auto& c : exchange_.offer(def_.best)) {
      bus_.send(self_, c);
      ++counters_.offered;
    }
  }

  Agent& learner_;
  ClassifierExchange& exchange_;
  const SharingDef& def_;
  Bus& bus_;
  std::size_t self_;
  SharingCounters& counters_;
  std::uint64_t& cycles_;
};

/// The moment a member breaks down (GroupModel members' down_time, on the trial's clock).
class Breakdown final : public EventHandler {
public:
  explicit Breakdown(RobotRig& rig) : rig_(rig) {}
  void on_event(std::uint32_t, std::uint64_t) override { rig_.break_down(); }

private:
  RobotRig& rig_;
};

} // namespace

GroupWorld::GroupWorld(GroupModel model, std::vector<TraceSink*> traces, TraceSink* bus_trace)
    : model_(std::move(model)), bus_trace_(bus_trace),
      bus_rng_(model_.members.empty() ? 0 : model_.members.front().seed, "bus") {
  for (std::size_t i = 0; i < model_.members.size(); ++i) {
    MemberState s;
    s.trace = i < traces.size() ? traces[i] : nullptr;
    s.streams = std::make_unique<RobotStreams>(model_.members[i].seed, model_.world.robot.groups);
    members_.push_back(std::move(s));
  }
}

GroupWorld::~GroupWorld() = default;

NamedStreams GroupWorld::random_streams() {
  NamedStreams out;
  for (std::size_t i = 0; i < members_.size(); ++i)
    for (auto& s : members_[i].streams->named(model_.world.robot.groups, model_.members[i].name + "."))
      out.push_back(s);
  out.push_back({"bus", &bus_rng_});
  return out;
}

std::vector<std::optional<TrialResult>> GroupWorld::run_trial(const std::vector<MemberTurn>& turns) {
  const std::size_t n = model_.members.size();
  if (turns.size() != n) throw std::invalid_argument("group world: one turn a member");
  std::vector<RobotBody> bodies;
  for (const auto& m : model_.members) bodies.push_back({m.name, model_.world.robot.radius_m, m.beacon_frequency});
  // One arena for all, or one a member (shared_arena = false).
  std::vector<std::unique_ptr<Arena>> arenas;
  for (std::size_t k = 0; k < (model_.shared_arena ? 1 : n); ++k)
    arenas.push_back(std::make_unique<Arena>(model_.world.map, bodies));
  Scheduler sched;
  bus_counters_ = BusCounters{};
  for (auto& s : members_) s.sharing = SharingCounters{};
  Bus bus(sched, model_.bus, n, bus_rng_, bus_counters_, Tracer(bus_trace_));
  std::size_t running = 0;
  // The trial ends when the last member has ended its trial and the bus is idle.
  bus.on_idle([&] {
    if (running == 0) sched.stop();
  });
  std::vector<std::unique_ptr<Sharer>> sharers(n);
  std::vector<std::unique_ptr<RobotRig>> rigs(n);
  // Members are put in the arena in order, each drawing its start from its own stream.
  for (std::size_t i = 0; i < n; ++i) {
    const MemberTurn& turn = turns[i];
    if (turn.agent == nullptr) continue;
    const GroupMember& m = model_.members[i];
    MemberState& state = members_[i];
    if (turn.ctx.start_index >= m.starts.size())
      throw std::out_of_range(
          fmt::format("group world: robot {} has no start pose {}", m.name, turn.ctx.start_index + 1));
    const Pose start = state.streams->draw_start(m.starts[turn.ctx.start_index]);
    state.counters = LinkCounters{};
    Agent* learner = turn.agent;
    if (model_.sharing.on() && turn.exchange != nullptr) {
      sharers[i] =
          std::make_unique<Sharer>(*turn.agent, *turn.exchange, model_.sharing, bus, i, state.sharing, state.cycles);
      bus.attach(i, sharers[i].get());
      learner = sharers[i].get();
    }
    learner->begin_trial(turn.ctx);
    ++running;
    Sharer* sharer = sharers[i].get();
    rigs[i] = std::make_unique<RobotRig>(
        sched, model_.world, Tracer(state.trace), state.counters, *state.streams, *learner, start,
        [&running, &sched, &bus, &rigs, sharer, i] {
          if (rigs[i]->outcome == Outcome::breakdown)
            bus.detach(i); // its bus traffic stops
          else if (sharer != nullptr)
            sharer->trial_ended();
          if (--running == 0 && bus.idle()) sched.stop();
        },
        arenas[model_.shared_arena ? 0 : i].get(), i);
  }
  std::vector<std::unique_ptr<Breakdown>> faults;
  for (std::size_t i = 0; i < n; ++i)
    if (rigs[i] && turns[i].breakdown) {
      faults.push_back(std::make_unique<Breakdown>(*rigs[i]));
      sched.schedule_at(*turns[i].breakdown, *faults.back(), 0, 0, Priority::interrupt);
    }
  for (auto& rig : rigs)
    if (rig) rig->start();
  if (running > 0) sched.run_until(model_.world.timing.trial_limit);
  bus.drop_all(); // frames still waiting at trial_limit are cut off
  std::vector<std::optional<TrialResult>> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!rigs[i]) continue;
    if (!rigs[i]->finished)
      throw std::runtime_error(fmt::format("group world: robot {}'s trial {} did not end within {} s of simulated time",
                                           model_.members[i].name, turns[i].ctx.trial,
                                           model_.world.timing.trial_limit.seconds()));
    rigs[i]->close();
    members_[i].last_pose = rigs[i]->pose;
    members_[i].last_estop = rigs[i]->contact;
    out[i] = rigs[i]->result();
  }
  events_ = sched.executed();
  duration_ = sched.now();
  // The scheduler's events are the group's: counted once, with the first member that ran (so a
  // group of one counts as the robot world does).
  for (std::size_t i = 0; i < n; ++i)
    if (rigs[i]) {
      members_[i].counters.events = events_;
      break;
    }
  return out;
}

} // namespace dqlcs::devices
