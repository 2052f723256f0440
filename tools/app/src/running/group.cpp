#include "dqlcs/app/running/group.hpp"

#include "dqlcs/app/figures/charts.hpp"
#include "dqlcs/app/figures/learning_curve.hpp"
#include "dqlcs/app/output/provenance.hpp"
#include "dqlcs/app/output/text.hpp"
#include "dqlcs/app/running/run.hpp"
#include "dqlcs/app/version.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <limits>

namespace dqlcs::app {

devices::GroupModel group_model(const dsl::ScenarioModel& m) {
  devices::GroupModel g;
  g.world = m.world;
  for (std::size_t i = 0; i < m.robots.size(); ++i) {
    const auto& r = m.robots[i];
    g.members.push_back({r.name, r.starts, m.member_seed(i), r.beacon_frequency,
                         r.own ? std::optional<devices::RobotDef>(r.own->world.robot) : std::nullopt});
  }
  g.sharing = m.sharing;
  g.bus = m.bus;
  g.shared_arena = m.shared_arena;
  return g;
}

devices::MemberTurn member_turn(const dsl::RobotMember& robot, const TrialContext& ctx, SimTime clock, Agent* agent,
                                ClassifierExchange* exchange) {
  devices::MemberTurn turn{ctx, nullptr, exchange, std::nullopt};
  if (robot.up_in(ctx.trial) && robot.up_at(clock)) {
    turn.agent = agent;
    if (robot.down_time && robot.down_time->first > clock) turn.breakdown = robot.down_time->first - clock;
  }
  return turn;
}

class BusModules::Renumbered final : public ClassifierExchange {
public:
  Renumbered(DqlcsAgent& agent, const std::vector<std::uint32_t>& to_bus) : agent_(agent), to_bus_(to_bus) {}
  [[nodiscard]] std::vector<SharedClassifier> offer(std::uint32_t m) const override {
    std::vector<SharedClassifier> v = agent_.offer(m);
    for (auto& c : v) c.module = to_bus_[c.module];
    return v;
  }
  MergeOutcome take(const SharedClassifier& c, MergeRule rule) override {
    const auto it = std::find(to_bus_.begin(), to_bus_.end(), c.module);
    if (it == to_bus_.end()) return MergeOutcome::unmatched;
    SharedClassifier own = c;
    own.module = static_cast<std::uint32_t>(it - to_bus_.begin());
    return agent_.take(own, rule);
  }

private:
  DqlcsAgent& agent_;
  const std::vector<std::uint32_t>& to_bus_;
};

BusModules::BusModules(const dsl::ScenarioModel& m) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < m.robots.size(); ++i) {
    std::vector<std::uint32_t> map;
    for (const auto& md : m.member(i).arch.modules) {
      auto it = std::find(names.begin(), names.end(), md.name);
      if (it == names.end()) it = names.insert(names.end(), md.name);
      map.push_back(static_cast<std::uint32_t>(it - names.begin()));
    }
    bool same = true; // numbered as the bus numbers: it shares as itself
    for (std::uint32_t u = 0; u < map.size(); ++u) same = same && map[u] == u;
    renumbers_.push_back(!same);
    to_bus_.push_back(std::move(map));
  }
  renumbered_.resize(to_bus_.size());
}

BusModules::~BusModules() = default;

ClassifierExchange* BusModules::exchange(std::size_t i, DqlcsAgent& agent) {
  if (!renumbers_.at(i)) return &agent;
  if (!renumbered_[i]) renumbered_[i] = std::make_unique<Renumbered>(agent, to_bus_[i]);
  return renumbered_[i].get();
}

GroupRun run_group(const dsl::ScenarioModel& m,
                   const std::function<void(const MemberRun&, const MemberTrial&)>& on_trial) {
  GroupHooks hooks;
  hooks.on_trial = on_trial;
  return run_group(m, hooks);
}

GroupRun run_group(const dsl::ScenarioModel& m, const GroupHooks& hooks) {
  GroupRun group;
  std::vector<MemberRun>& runs = group.members;
  for (std::size_t i = 0; i < m.robots.size(); ++i) {
    dsl::ScenarioModel own = m.member(i);
    own.set_seed(m.member_seed(i));
    runs.push_back({m.robots[i].name, own.seed, std::make_unique<DqlcsAgent>(make_agent(own)), {}, {}, {}});
    if (i < hooks.observers.size() && hooks.observers[i] != nullptr)
      runs.back().agent->set_observer(hooks.observers[i]);
  }
  BusModules bus_modules(m);
  devices::GroupWorld world(group_model(m), hooks.traces, hooks.bus_trace);
  SimTime clock{}; // the group's: every group trial's length summed
  std::uint32_t session = 0;
  for (std::uint32_t g = 1; g <= m.plan.trials(); ++g) {
    const auto [s, k] = m.plan.locate(g);
    if (g == 1 || s != session)
      for (auto& r : runs) r.agent->begin_session(s, m.plan.sessions[s]);
    session = s;
    const TrialContext ctx{g, m.plan.sessions[s].start_for(k), s};
    std::vector<devices::MemberTurn> turns;
    for (std::size_t i = 0; i < runs.size(); ++i)
      turns.push_back(
          member_turn(m.robots[i], ctx, clock, runs[i].agent.get(), bus_modules.exchange(i, *runs[i].agent)));
    const auto results = world.run_trial(turns);
    clock += world.last_duration();
    group.lengths.push_back(world.last_duration());
    group.bus += world.last_bus();
    for (std::size_t i = 0; i < runs.size(); ++i) {
      if (!results[i]) continue;
      MemberTrial t{g,
                    static_cast<std::uint32_t>(runs[i].trials.size() + 1),
                    TrialRecord{g, ctx.start_index, s, *results[i]},
                    world.last_estop(i),
                    world.last_sharing(i),
                    world.last_pose(i)};
      runs[i].counters += world.last_counters(i);
      runs[i].sharing += t.sharing;
      runs[i].trials.push_back(t);
      if (hooks.on_trial) hooks.on_trial(runs[i], runs[i].trials.back());
    }
    if (hooks.on_group_trial) hooks.on_group_trial(g, world.last_duration());
    if (hooks.stop && hooks.stop()) break;
  }
  return group;
}

namespace {

/// A robot's breakdown in summary.json: its span of group trials or of the group's clock, or null.
Json down_json(const dsl::RobotMember& r) {
  if (r.down) return {{"from_trial", r.down->first}, {"to_trial", r.down->second}};
  if (r.down_time)
    return {{"from_s", json_number(r.down_time->first.seconds())},
            {"to_s", json_number(r.down_time->second.seconds())}};
  return nullptr;
}

/// A group's or a robot's outcomes, in Outcome's order.
Json outcomes_json(const std::array<std::uint32_t, 5>& o) {
  return {{"goal", o[0]}, {"timeout", o[1]}, {"estop", o[2]}, {"link_failure", o[3]}, {"breakdown", o[4]}};
}

/// The member trials of every robot in file order: by group trial, then robot.
std::vector<std::pair<const MemberRun*, const MemberTrial*>> in_order(const std::vector<MemberRun>& runs) {
  std::vector<std::pair<const MemberRun*, const MemberTrial*>> all;
  for (const auto& r : runs)
    for (const auto& t : r.trials) all.emplace_back(&r, &t);
  std::stable_sort(all.begin(), all.end(),
                   [](const auto& a, const auto& b) { return a.second->group_trial < b.second->group_trial; });
  return all;
}

std::vector<TrialRecord> records(const MemberRun& r) {
  std::vector<TrialRecord> v;
  for (const auto& t : r.trials) v.push_back(t.record);
  return v;
}

} // namespace

std::string with_robot_column(std::string_view header) {
  const std::size_t comma = header.find(',');
  return std::string(header.substr(0, comma)) + ",robot" + std::string(header.substr(comma));
}

std::string group_trials_csv(const dsl::ScenarioModel& m, const GroupRun& group) {
  std::string s(kGroupTrialsCsvHeader);
  for (const auto& [run, t] : in_order(group.members)) {
    s += fmt::format("{}{},{},{},{},{}\n", trial_columns(t->record.trial, run->name), t->robot_trial,
                     trial_fields(m, t->record, t->estop), t->sharing.offered, t->sharing.received, t->sharing.merged);
  }
  return s;
}

std::string group_summary_json(const dsl::ScenarioModel& m, const GroupRun& group, const Provenance& how) {
  const std::vector<MemberRun>& runs = group.members;
  Json robots = Json::array();
  std::array<std::uint32_t, 5> all{};
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const MemberRun& r = runs[i];
    std::array<std::uint32_t, 5> o{};
    for (const auto& t : r.trials) ++o[static_cast<std::size_t>(t.record.result.outcome)];
    for (std::size_t k = 0; k < o.size(); ++k) all[k] += o[k];
    const std::vector<TrialRecord> rec = records(r);
    // Mean cycles over the robot's own first and last ten trials (by its trial count).
    const auto mean_of = [&](std::size_t first, std::size_t last) {
      double sum = 0.0;
      for (std::size_t k = first; k < last; ++k) sum += rec[k].result.cycles;
      // No trials, no mean (null in the JSON), not 0.
      return last > first ? sum / static_cast<double>(last - first) : std::numeric_limits<double>::quiet_NaN();
    };
    const std::size_t n = rec.size(), k10 = std::min<std::size_t>(10, n);
    robots.push_back({{"name", r.name},
                      {"seed", r.seed},
                      {"down", down_json(m.robots[i])},
                      {"trials", n},
                      {"outcomes", outcomes_json(o)},
                      {"mean_cycles", json_number(mean_of(0, n))},
                      {"mean_cycles_first_10", json_number(mean_of(0, k10))},
                      {"mean_cycles_last_10", json_number(mean_of(n - k10, n))},
                      {"sharing",
                       {{"offered", r.sharing.offered},
                        {"received", r.sharing.received},
                        {"merged", r.sharing.merged},
                        {"kept", r.sharing.kept},
                        {"unmatched", r.sharing.unmatched}}},
                      {"modules", modules_json(m.member(i), *r.agent)},
                      {"link", counters_json(r.counters)}});
  }
  const auto& sh = m.sharing;
  const auto& b = group.bus;
  Json j = summary_head_json("dqlcs-group-summary/1", m);
  j["command"] = how.command.empty() ? Json(nullptr) : Json(how.command);
  j["seed"] = m.seed;
  j["group_trials"] = m.plan.trials();
  j["outcomes"] = outcomes_json(all);
  j["arena"] = m.shared_arena ? "shared" : "separate";
  j["sharing"] = sh.on() ? Json{{"at_trial_end", sh.at_trial_end},
                                {"every_cycles", sh.every_cycles},
                                {"best", sh.best},
                                {"merge", merge_rule_name(sh.merge)}}
                         : Json(nullptr);
  j["bus"] = {{"access", devices::access_name(m.bus.access)},
              {"bit_rate_bps", json_number(m.bus.bit_rate_bps)},
              {"frames", b.frames},
              {"bytes", b.bytes},
              {"collisions", b.collisions},
              {"lost", b.lost},
              {"delivered", b.delivered}};
  j["robots"] = std::move(robots);
  return json_text(j, 1, {"robots"}); // one robot a line
}

std::string group_learning_curve_svg(const dsl::ScenarioModel& m, const GroupRun& group) {
  std::vector<RobotCurve> robots;
  for (const auto& r : group.members) robots.push_back({r.name, records(r)});
  return learning_curves_svg(m, robots);
}

std::vector<std::pair<std::string, std::string>> group_output_files(const dsl::ScenarioModel& m, const GroupRun& group,
                                                                    const Provenance& how) {
  std::vector<std::pair<std::string, std::string>> files;
  files.emplace_back("trials.csv", group_trials_csv(m, group));
  for (std::size_t i = 0; i < group.members.size(); ++i) {
    const dsl::ScenarioModel& own = m.member(i);
    for (std::uint32_t u = 0; u < own.arch.modules.size(); ++u)
      files.emplace_back("rules-" + group.members[i].name + "-" + own.arch.modules[u].name + ".csv",
                         rules_csv(own, *group.members[i].agent, u));
  }
  files.emplace_back("summary.json", group_summary_json(m, group, how));
  files.emplace_back("learning-curve.svg", group_learning_curve_svg(m, group));
  return files;
}

} // namespace dqlcs::app
