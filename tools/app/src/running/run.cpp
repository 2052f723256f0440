#include "dqlcs/app/running/run.hpp"

#include "dqlcs/app/figures/charts.hpp"
#include "dqlcs/app/figures/learning_curve.hpp"
#include "dqlcs/app/output/provenance.hpp"
#include "dqlcs/app/output/sha256.hpp"
#include "dqlcs/app/output/text.hpp"
#include "dqlcs/app/running/rule_file.hpp"
#include "dqlcs/app/version.hpp"

#include "dqlcs/core/stats.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <unistd.h>

namespace dqlcs::app {
namespace {

/// "#3-5, #9" for sorted 1-based classifier numbers.
std::string ranges(const std::vector<std::size_t>& v) {
  std::string out;
  for (std::size_t i = 0; i < v.size();) {
    std::size_t j = i;
    while (j + 1 < v.size() && v[j + 1] == v[j] + 1) ++j;
    out += fmt::format("{}#{}", out.empty() ? "" : " ", v[i]);
    if (j > i) out += fmt::format("-{}", v[j]);
    i = j + 1;
  }
  return out;
}

namespace fs = std::filesystem;

/// The files a run writes as it goes (see RunSettings::stream_dir), in the set's order.
struct RunFiles {
  RowStream trials, trajectory, economy, path;
  bool bba = false; ///< the scenario has a bucket-brigade module: economy.csv goes with trajectory.csv

  /// The streams of `settings`' files, in the order a checkpoint marks them.
  std::vector<std::pair<std::string_view, RowStream*>> wanted(const RunSettings& settings) {
    std::vector<std::pair<std::string_view, RowStream*>> v{{"trials.csv", &trials}};
    if (settings.trajectory) v.emplace_back("trajectory.csv", &trajectory);
    if (settings.trajectory && bba) v.emplace_back("economy.csv", &economy);
    if (settings.path) v.emplace_back("path.csv", &path);
    return v;
  }
};

std::string stream_file(const RunSettings& settings, std::string_view name) {
  return (fs::path(settings.stream_dir) / (settings.stream_prefix + std::string(name))).string();
}

/// The run's state between two trials (see RunState).
RunState snapshot(const dsl::ScenarioModel& m, const RunSettings& settings, const NamedStreams& streams,
                  const DqlcsAgent& agent, const RunResult& r, RunFiles& files) {
  RunState s;
  s.done = static_cast<std::uint32_t>(r.trials.size());
  for (const auto& n : streams) s.streams.emplace_back(n.name, n.stream->state());
  s.rules = save_rules(m, agent);
  s.counters = r.counters;
  for (const auto& [name, rows] : files.wanted(settings)) {
    rows->sync();
    s.files.push_back({std::string(name), rows->bytes(), rows->sha256()});
  }
  s.drawn = r.path_points;
  return s;
}

/// Puts a checkpoint's state back: every stream by its name, the rule bases, the files so far
/// (cut back to the state's marks) and the trials' records read back from trials.csv.
void restore(const dsl::ScenarioModel& m, const RunSettings& settings, const RunState& s, const NamedStreams& streams,
             DqlcsAgent& agent, RunResult& r, RunFiles& files) {
  std::string names;
  for (const auto& n : streams) names += (names.empty() ? "" : ", ") + n.name;
  std::string saved;
  for (const auto& [name, st] : s.streams) saved += (saved.empty() ? "" : ", ") + name;
  if (names != saved)
    throw std::runtime_error(
        fmt::format("the checkpoint's random streams ({}) are not this scenario's ({})", saved, names));
  if (s.done > m.plan.trials())
    throw std::runtime_error(fmt::format("the checkpoint is after trial {}; this run has {}", s.done, m.plan.trials()));
  const auto wanted = files.wanted(settings);
  std::string want_names, marked;
  for (const auto& [name, rows] : wanted) want_names += (want_names.empty() ? "" : ", ") + std::string(name);
  for (const auto& f : s.files) marked += (marked.empty() ? "" : ", ") + f.name;
  if (want_names != marked)
    throw std::runtime_error(fmt::format("the checkpoint's files ({}) are not this run's ({})", marked, want_names));
  for (std::size_t i = 0; i < wanted.size(); ++i) {
    const FileMark& f = s.files[i];
    const std::string file = stream_file(settings, f.name);
    std::size_t line = 0;
    const auto read_trial = [&](std::string_view row) {
      if (line++ == 0) return; // the header
      const auto t = parse_trial_row(m, row);
      if (!t || t->trial != r.trials.size() + 1)
        throw std::runtime_error(fmt::format("{}:{}: not this run's trial {}", file, line, r.trials.size() + 1));
      r.trials.push_back(*t);
    };
    *wanted[i].second = RowStream::resume(file, f.bytes, f.sha256,
                                          i == 0 ? std::function<void(std::string_view)>(read_trial) : nullptr);
  }
  if (r.trials.size() != s.done)
    throw std::runtime_error(fmt::format("the checkpoint is after trial {}, but {} holds {} trials", s.done,
                                         stream_file(settings, "trials.csv"), r.trials.size()));
  for (std::size_t i = 0; i < streams.size(); ++i) streams[i].stream->restore(s.streams[i].second);
  auto rules = load_rules(s.rules, std::string(kCheckpointFile), m);
  if (!rules.ok()) throw std::runtime_error("the checkpoint's rule bases: " + rules.errors.front().to_string());
  install_rules(*rules.value, agent, true);
  r.counters = s.counters;
  r.path_points = s.drawn;
}

/// Hands each learner update to trajectory.csv, each change of a bucket brigade's strengths to economy.csv.
class TrajectoryRows final : public UpdateObserver {
public:
  TrajectoryRows(RowStream& rows, RowStream& economy) : rows_(rows), economy_(economy) {}
  void on_update(const UpdateRecord& r) override { rows_.append(trajectory_row(r)); }
  void on_economy(const EconomyRecord& r) override { economy_.append(economy_row(r)); }

private:
  RowStream& rows_;
  RowStream& economy_;
};

} // namespace

std::vector<bool> best_of_condition(const RuleBase& rb) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::size_t> best_of;
  for (std::size_t i = 0; i < rb.size(); ++i) {
    const auto key = std::make_pair(rb[i].condition.care, rb[i].condition.bits);
    auto [it, fresh] = best_of.try_emplace(key, i);
    if (!fresh && rb[i].q < rb[it->second].q) it->second = i;
  }
  std::vector<bool> best(rb.size(), false);
  for (const auto& [key, i] : best_of) best[i] = true;
  return best;
}

std::vector<bool> best_of_condition(const ModuleLearner& learner) {
  const RuleBase& rb = learner.rules();
  std::vector<bool> best = best_of_condition(rb);
  if (learner.kind() != LearnerKind::qlcs || learner.qlcs().params().ties != TieBreak::unused_string) return best;
  for (std::size_t i = 0; i < rb.size(); ++i) {
    const Condition& c = rb[i].condition;
    if (c.specificity() != c.length) continue; // a general condition takes no part (set_ties)
    const auto own = learner.qlcs().own_string(c.bits);
    if (!own) continue;
    best[i] = rb[i].action == *own; // this condition sends its own string, whatever its lowest Q
  }
  return best;
}

DqlcsAgent make_agent(const dsl::ScenarioModel& m, bool expert) {
  Architecture arch = m.arch;
  std::vector<ModuleLearner> learners;
  for (std::uint32_t u = 0; u < arch.modules.size(); ++u) {
    ModuleDef& md = arch.modules[u];
    const std::uint8_t cbits = arch.condition_bits(u);
    RngStream rng(m.seed, learner_stream_name(md.name));
    if (md.learner == LearnerKind::xcs && !(expert && u == 0)) {
      learners.emplace_back(XcsLearner(md.name, cbits, md.output_bits, md.xcs, rng));
      continue;
    }
    if (md.learner == LearnerKind::bba && !(expert && u == 0)) { // the expert is a fixed QLCS map
      learners.emplace_back(BbaLearner(
          md.name, cbits, md.output_bits,
          md.cover
              ? std::vector<BbaClassifier>{}
              : BbaLearner::enumerate_all(cbits, md.output_bits, md.bba.initial_strength, md.bba.economy.list_reads()),
          md.bba, rng));
      continue;
    }
    RuleBase rules = md.cover && !expert ? RuleBase(cbits, md.output_bits)
                                         : RuleBase::enumerate_all(cbits, md.output_bits, md.params.q_init);
    if (expert && u == 0) {
      md.params.learning = false;
      md.params.epsilon = 0.0;
      for (std::size_t i = 0; i < rules.size(); ++i) {
        Classifier& c = rules[i];
        for (const auto& rule : m.expert)
          if (rule.condition.matches(c.condition.bits)) {
            c.q = c.action == rule.actions.front() ? 0.0 : 1.0; // the first action the label matches
            break;
          }
      }
    }
    learners.emplace_back(Qlcs(md.name, std::move(rules), md.params, rng));
  }
  std::vector<SessionLearning> sessions = m.learning;
  for (std::size_t i = 0; i < sessions.size() && i < m.plan.sessions.size(); ++i)
    sessions[i].freeze_seed = stream_seed(m.seed, "freeze." + m.plan.sessions[i].name);
  return DqlcsAgent(std::move(arch), std::move(sessions), std::move(learners), RngStream(m.seed, "mediator"));
}

bool has_bba(const dsl::ScenarioModel& m) {
  return std::any_of(m.arch.modules.begin(), m.arch.modules.end(),
                     [](const ModuleDef& d) { return d.learner == LearnerKind::bba; });
}

std::string economy_row(const EconomyRecord& r, std::string_view robot) {
  static constexpr const char* kEvents[] = {"tick", "payoff", "born", "died"};
  return fmt::format("{}{},{},{},{},{},{},{},{},{},{},{}\n", trial_columns(r.trial, robot), r.cycle, *r.module,
                     kEvents[static_cast<std::size_t>(r.event)], r.classifier, r.won ? 1 : 0, r.before, r.after,
                     r.bid_paid, r.taxes, r.received, r.payoff);
}

std::string trajectory_row(const UpdateRecord& r, std::string_view robot) {
  return fmt::format("{}{},{},{},{},{},{},{},{},{},{},{}\n", trial_columns(r.trial, robot), r.cycle, *r.module,
                     r.condition, r.action, r.cost, r.next_condition.empty() ? "estop" : r.next_condition,
                     r.terminal ? 1 : 0, r.q_before, r.q_after, r.sensors, csv_field(r.inputs));
}

namespace {
/// The learners as an outside learner looks to the world: each decision awaited, then answered.
class AwaitingAgent final : public Agent {
public:
  explicit AwaitingAgent(Agent& inner) : inner_(inner) {}
  void begin_session(std::uint32_t index, const Session& session) override { inner_.begin_session(index, session); }
  void begin_trial(const TrialContext& ctx) override { inner_.begin_trial(ctx); }
  Decision on_percept(const Percept& p) override {
    percept_ = p;
    Decision d;
    d.kind = Decision::Kind::await;
    return d;
  }
  void on_estop() override { inner_.on_estop(); }
  [[nodiscard]] std::uint32_t cycles() const override { return inner_.cycles(); }
  [[nodiscard]] double trial_cost() const override { return inner_.trial_cost(); }
  /// The learners' answer to the awaited percept.
  Decision answer() { return inner_.on_percept(percept_); }

private:
  Agent& inner_;
  Percept percept_{};
};

/// The robot world stepped: each awaited decision handed in as it comes.
class SteppedWorld final : public World {
public:
  explicit SteppedWorld(devices::RobotWorld& world) : world_(world) {}
  TrialResult run_trial(const TrialContext& ctx, Agent& agent) override {
    auto& awaiting = dynamic_cast<AwaitingAgent&>(agent);
    world_.begin_trial(ctx, awaiting);
    while (!world_.advance()) world_.decide(awaiting.answer());
    return world_.end_trial();
  }

private:
  devices::RobotWorld& world_;
};
} // namespace

namespace {
/// Hands each trace event to both sinks that want it (either may be null).
class TraceTee final : public devices::TraceSink {
public:
  TraceTee(devices::TraceSink* a, devices::TraceSink* b) : a_(a), b_(b) {}
  void record(const devices::TraceEvent& e) override {
    if (a_ != nullptr) a_->record(e);
    if (b_ != nullptr) b_->record(e);
  }

private:
  devices::TraceSink* a_;
  devices::TraceSink* b_;
};
} // namespace

RunResult run_scenario(const dsl::ScenarioModel& m, const RunSettings& settings) {
  if (!m.robots.empty()) throw std::logic_error("run_scenario: a group of robots runs with run_group (group.hpp)");
  const bool in_memory = settings.stream_dir.empty();
  if (in_memory && (settings.resume != nullptr || (settings.on_checkpoint && settings.checkpoint_every > 0)))
    throw std::logic_error("run_scenario: checkpoints and resuming need RunSettings::stream_dir");
  RunResult r;
  r.trajectory = settings.trajectory;
  r.path = settings.path;
  r.agent = std::make_unique<DqlcsAgent>(make_agent(m, settings.expert));
  if (settings.start_from != nullptr && settings.resume == nullptr)
    install_rules(*settings.start_from, *r.agent, false);
  RunFiles files;
  files.bba = has_bba(m);
  TrajectoryRows trajectory(files.trajectory, files.economy);
  if (settings.trajectory)
    r.agent->set_observer(&trajectory);
  else if (settings.observer != nullptr)
    r.agent->set_observer(settings.observer);
  PathRecorder path(m);
  TraceTee tee(settings.path ? &path : nullptr, settings.trace);
  devices::RobotWorld world(m.world, settings.path || settings.trace != nullptr ? &tee : nullptr);
  // The world's streams, then the agent's: every one a run draws from.
  NamedStreams streams = world.random_streams();
  for (auto& s : r.agent->random_streams()) streams.push_back(std::move(s));
  if (settings.resume != nullptr) {
    restore(m, settings, *settings.resume, streams, *r.agent, r, files);
  } else {
    for (const auto& [name, rows] : files.wanted(settings)) {
      if (!in_memory) *rows = RowStream::create(stream_file(settings, name));
      rows->append(name == "trials.csv"        ? kTrialsCsvHeader
                       : name == "path.csv"    ? kPathCsvHeader
                       : name == "economy.csv" ? kEconomyCsvHeader
                                               : kTrajectoryCsvHeader);
    }
  }

  const std::uint32_t total = m.plan.trials();
  const std::uint32_t every = settings.on_checkpoint ? settings.checkpoint_every : 0;
  // The trials path.svg draws, when path.csv streams: the others' points are not kept.
  const auto drawn = [&](std::uint32_t trial) {
    for (const std::uint32_t t : settings.path_trials)
      if (t == trial || (t == 0 && trial == total)) return true;
    return false;
  };
  AwaitingAgent awaiting(*r.agent);
  SteppedWorld stepped(world);
  run_trials(
      settings.stepped ? static_cast<World&>(stepped) : world,
      settings.stepped ? static_cast<Agent&>(awaiting) : *r.agent, m.plan,
      [&](const TrialRecord& t) {
        r.trials.push_back(t);
        r.counters += world.last_counters();
        files.trials.append(trial_row(m, t, world.last_estop()));
        if (settings.path)
          for (auto& p : path.end_trial(t, world.last_pose(), world.last_estop())) {
            if (!in_memory) files.path.append(path_row(p)); // in memory, path_points is path.csv
            if (in_memory || drawn(t.trial)) r.path_points.push_back(std::move(p));
          }
        if (settings.on_trial) settings.on_trial(t);
        if (every > 0 && t.trial % every == 0 && t.trial < total)
          settings.on_checkpoint(snapshot(m, settings, streams, *r.agent, r, files));
      },
      [&] {
        return (settings.stop_after > 0 && !r.trials.empty() && r.trials.back().trial >= settings.stop_after) ||
            (settings.stop && settings.stop());
      },
      settings.resume != nullptr ? settings.resume->done : 0);
  r.agent->set_observer(nullptr);
  if (settings.path) r.path_trials = settings.path_trials;
  if (in_memory) {
    r.trials_csv = files.trials.text();
    r.trajectory_csv = files.trajectory.text();
    r.economy_csv = files.economy.text();
  } else {
    for (const auto& [name, rows] : files.wanted(settings)) {
      rows->close();
      r.streamed.emplace_back(std::string(name), rows->path());
    }
  }
  return r;
}

std::string trial_fields(const dsl::ScenarioModel& m, const TrialRecord& t,
                         const std::optional<devices::EstopContact>& estop) {
  const auto& start = m.world.starts[t.start_index];
  std::string s =
      fmt::format("{},{},{},{},{},{},{},", csv_field(m.plan.sessions[t.session].name),
                  csv_field(start.name.empty() ? std::to_string(t.start_index + 1) : start.name), t.result.cycles,
                  to_string(t.result.outcome), exact_seconds(t.result.duration), t.result.cost, m.seed);
  if (estop)
    return s +
        fmt::format("{},{:.3f},{:.3f},{:.1f}", csv_field(estop->object), estop->point.x(), estop->point.y(),
                    devices::to_deg(estop->robot.heading_rad) + 0.0);
  return s + ",,,";
}

std::string trial_row(const dsl::ScenarioModel& m, const TrialRecord& t,
                      const std::optional<devices::EstopContact>& estop) {
  return fmt::format("{}{}\n", trial_columns(t.trial, {}), trial_fields(m, t, estop));
}

std::optional<TrialRecord> parse_trial_row(const dsl::ScenarioModel& m, std::string_view row) {
  const std::vector<std::string> f = csv_split(row);
  if (f.size() != 12) return std::nullopt;
  const auto whole = [](const std::string& text, auto& v) {
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    return ec == std::errc{} && end == text.data() + text.size();
  };
  TrialRecord t;
  if (!whole(f[0], t.trial) || !whole(f[3], t.result.cycles) || !whole(f[6], t.result.cost)) return std::nullopt;
  const auto [session, in_session] = m.plan.locate(t.trial);
  t.session = session;
  if (t.trial == 0 || t.trial > m.plan.trials() || m.plan.sessions[session].name != f[1]) return std::nullopt;
  t.start_index = m.plan.sessions[session].start_for(in_session);
  const auto& start = m.world.starts[t.start_index];
  if (f[2] != (start.name.empty() ? std::to_string(t.start_index + 1) : start.name)) return std::nullopt;
  bool known = false;
  for (const Outcome o : {Outcome::goal, Outcome::timeout, Outcome::estop, Outcome::link_failure, Outcome::breakdown})
    if (f[4] == to_string(o)) {
      t.result.outcome = o;
      known = true;
    }
  // sim_time_s: whole seconds, a point, nine digits of nanoseconds (exact_seconds).
  const std::size_t point = f[5].find('.');
  std::int64_t seconds = 0, nanos = 0;
  if (!known || point == std::string::npos || f[5].size() != point + 10 || !whole(f[5].substr(0, point), seconds) ||
      !whole(f[5].substr(point + 1), nanos) || seconds < 0)
    return std::nullopt;
  t.result.duration = SimTime::from_ns(seconds * 1'000'000'000 + nanos);
  // What the record writes again must be the row (the seed column included): nothing is lost.
  std::string again = trial_row(m, t, std::nullopt);
  again.pop_back();
  const std::vector<std::string> g = csv_split(again);
  for (std::size_t i = 0; i < 8; ++i)
    if (g[i] != f[i]) return std::nullopt;
  return t;
}

std::string trials_csv(const RunResult& r) { return r.trials_csv; }

namespace {

/// A bucket-brigade module's rule table: strength, specificity (eq. 3.4), wins and birth tick;
/// `best` marks the strongest classifier of each condition (first on ties).
std::string bba_rules_csv(const dsl::ScenarioModel& m, const BbaLearner& l, std::uint32_t u) {
  const auto& list = l.economy().classifiers();
  std::map<std::string, std::size_t> best_of;
  for (std::size_t i = 0; i < list.size(); ++i) {
    auto [it, fresh] = best_of.try_emplace(bba_conditions(list[i]), i);
    if (!fresh && list[i].strength > list[it->second].strength) it->second = i;
  }
  std::vector<bool> best(list.size(), false);
  for (const auto& [key, i] : best_of) best[i] = true;
  const std::uint32_t cmask = (1U << l.condition_bits()) - 1U, amask = (1U << l.action_bits()) - 1U;
  std::string s = "classifier,condition,action,tag,strength,specificity,wins,born,best,interpretation\n";
  for (std::size_t i = 0; i < list.size(); ++i) {
    const BbaClassifier& c = list[i];
    const BbaCondition& first = c.conditions.front();
    // An exact condition on the detectors' message whose action the effectors decode reads as
    // Tables 6.3/6.4 do; anything else is spelled out.
    const bool plain = c.conditions.size() == 1 && c.external && first.reads != MessageTag::internal &&
        first.care == ((1U << first.length) - 1U) && (first.bits & ~cmask) == 0 && (c.action.care & amask) == amask;
    const std::string interp = plain ? m.interpretation(u, first.bits, c.action.bits & amask)
        : c.external ? "If " + bba_conditions(c) + ", post " + c.action.to_string() + " to the effectors"
                     : "If " + bba_conditions(c) + ", post " + c.action.to_string() + " to the board";
    s += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", i + 1, bba_conditions(c), c.action.to_string(),
                     c.external ? "external" : "internal", c.strength, specificity(c), c.wins, c.born, best[i] ? 1 : 0,
                     csv_field(interp));
  }
  return s;
}

/// An XCS module's population: each macroclassifier's prediction p, prediction error ε, fitness
/// F, numerosity n, experience, action-set size estimate and last GA time, in population order;
/// `best` marks the classifier of highest fitness among those with the same condition (first on ties).
std::string xcs_rules_csv(const dsl::ScenarioModel& m, const XcsLearner& l, std::uint32_t u) {
  const auto& pop = l.xcs().population();
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::size_t> best_of; // (care, bits) -> the fittest
  for (std::size_t i = 0; i < pop.size(); ++i) {
    auto [it, fresh] = best_of.try_emplace({pop[i]->condition.care, pop[i]->condition.bits}, i);
    if (!fresh && pop[i]->fitness > pop[it->second]->fitness) it->second = i;
  }
  std::vector<bool> best(pop.size(), false);
  for (const auto& [key, i] : best_of) best[i] = true;
  std::string s = "classifier,condition,action,prediction,error,fitness,numerosity,experience,action_set_size,"
                  "time_stamp,best,interpretation\n";
  for (std::size_t i = 0; i < pop.size(); ++i) {
    const XcsClassifier& c = *pop[i];
    const std::string interp = c.condition.care == ((1U << c.condition.length) - 1U)
        ? m.interpretation(u, c.condition.bits, c.action)
        : "If " + c.condition.to_string() + ", " + m.action_reading(u, c.action);
    s += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}\n", i + 1, c.condition.to_string(),
                     bit_string(c.action, l.action_bits()), c.prediction, c.error, c.fitness, c.numerosity,
                     c.experience, c.action_set_size, c.time_stamp, best[i] ? 1 : 0, csv_field(interp));
  }
  return s;
}

} // namespace

std::string rules_csv(const dsl::ScenarioModel& m, const DqlcsAgent& agent, std::uint32_t u) {
  if (agent.learners()[u].kind() == LearnerKind::bba) return bba_rules_csv(m, agent.learners()[u].bba(), u);
  if (agent.learners()[u].kind() == LearnerKind::xcs) return xcs_rules_csv(m, agent.learners()[u].xcs(), u);
  const RuleBase& rb = agent.learners()[u].rules();
  const std::vector<bool> best = best_of_condition(agent.learners()[u]);
  // For a module others read: which of their classifiers each output string feeds (§5.3.1).
  const auto consumers = m.consumers(u);
  // Which of the readers' classifiers a message of this module feeds (computed once a message).
  std::map<std::uint32_t, std::string> feeds;
  const auto feeds_of = [&](std::uint32_t message) -> const std::string& {
    auto [it, fresh] = feeds.try_emplace(message);
    if (!fresh) return it->second;
    for (const auto c : consumers) {
      const ModuleDef& cd = m.arch.modules[c];
      std::size_t pos = 0;
      while (!(cd.inputs[pos].from_module && cd.inputs[pos].module == u)) ++pos;
      std::vector<std::size_t> hit;
      const RuleBase* crb_ptr =
          agent.learners()[c].kind() == LearnerKind::qlcs ? &agent.learners()[c].rules() : nullptr;
      if (agent.learners()[c].kind() == LearnerKind::bba) {
        // A bucket-brigade reader: its classifiers whose (first) condition's exact part has this message.
        const auto& list = agent.learners()[c].bba().economy().classifiers();
        const std::uint32_t all = (1U << m.arch.condition_bits(c)) - 1U;
        for (std::size_t i = 0; i < list.size(); ++i) {
          const BbaCondition& k = list[i].conditions.front();
          if (k.reads != MessageTag::internal && (k.care & all) == all && m.field(c, k.bits & all, pos) == message)
            hit.push_back(i + 1);
        }
      } else if (agent.learners()[c].kind() == LearnerKind::xcs) {
        // An XCS reader: its classifiers whose condition admits this message in that field.
        const auto& pop = agent.learners()[c].xcs().xcs().population();
        for (std::size_t i = 0; i < pop.size(); ++i) {
          const Condition& k = pop[i]->condition;
          if (((m.field(c, k.bits, pos) ^ message) & m.field(c, k.care, pos)) == 0) hit.push_back(i + 1);
        }
      } else {
        const RuleBase& crb = *crb_ptr;
        for (std::size_t i = 0; i < crb.size(); ++i)
          if (m.field(c, crb[i].condition.bits, pos) == message) hit.push_back(i + 1);
      }
      it->second += fmt::format("{}{} {}", it->second.empty() ? "" : "; ", cd.name, hit.empty() ? "none" : ranges(hit));
    }
    return it->second;
  };
  std::string s = "classifier,condition,action,q,visits,best,interpretation";
  s += consumers.empty() ? "\n" : ",feeds\n";
  for (std::size_t i = 0; i < rb.size(); ++i) {
    const Classifier& c = rb[i];
    const std::string interp = c.condition.care == ((1U << c.condition.length) - 1U)
        ? m.interpretation(u, c.condition.bits, c.action)
        : "If " + c.condition.to_string() + ", " + m.action_reading(u, c.action);
    s += fmt::format("{},{},{},{},{},{},{}", i + 1, c.condition.to_string(), bit_string(c.action, rb.action_bits()),
                     c.q, c.visits, best[i] ? 1 : 0, csv_field(interp));
    if (!consumers.empty()) s += fmt::format(",{}", csv_field(feeds_of(m.arch.message(u, c.condition.bits, c.action))));
    s += '\n';
  }
  return s;
}

Json counters_json(const devices::LinkCounters& c) {
  return {{"chars_sent_up", c.modem_chars_up},
          {"chars_sent_down", c.modem_chars_down},
          {"chars_delivered", c.chars_delivered},
          {"chars_lost", c.chars_lost},
          {"chars_corrupted", c.chars_corrupted},
          {"chars_retransmitted", c.chars_retransmitted},
          {"cycles_abandoned", c.cycles_abandoned},
          {"packets_mismatched", c.packets_mismatched},
          {"base_commands", c.base_commands},
          {"base_errors", c.base_errors},
          {"sonar_pings", c.sonar_pings}};
}

double mean_cycles_last(const dsl::ScenarioModel& m, const std::vector<TrialRecord>& t, std::uint32_t s,
                        std::uint32_t n) {
  const auto [first, last] = m.plan.span(s);
  return mean_cycles(t, last + 1 > first + n ? last + 1 - n : first, last);
}

Json modules_json(const dsl::ScenarioModel& m, const DqlcsAgent& agent) {
  Json modules = Json::array();
  for (std::uint32_t u = 0; u < m.arch.modules.size(); ++u) {
    const ModuleLearner& l = agent.learners()[u];
    const bool bba = l.kind() == LearnerKind::bba;
    const std::size_t classifiers = bba ? l.bba().economy().classifiers().size()
        : l.kind() == LearnerKind::xcs  ? l.xcs().xcs().population().size()
                                        : l.rules().size();
    Json module = {{"name", m.arch.modules[u].name},
                   {"classifiers", classifiers},
                   {"condition_bits", m.arch.condition_bits(u)},
                   {"action_bits", m.arch.modules[u].output_bits}};
    if (l.kind() == LearnerKind::xcs) { // macroclassifiers in "classifiers"; microclassifiers and explore steps here
      module["learner"] = "xcs";
      module["population"] = {{"macroclassifiers", classifiers},
                              {"microclassifiers", l.xcs().xcs().size()},
                              {"explore_steps", l.xcs().xcs().time()}};
    }
    if (bba) {
      // The economy's books (§3.6): strength now = start + payoff − taxes − what was paid for
      // detector messages + births − deaths + what sharing brought in (the bucket brigade's
      // payments are transfers).
      const BucketBrigade& e = l.bba().economy();
      const auto g = e.ledger();
      module["learner"] = "bba";
      module["economy"] = {{"ticks", g.ticks},
                           {"strength_start", json_number(g.start)},
                           {"strength_end", json_number(e.total_strength())},
                           {"payoff", json_number(g.payoff)},
                           {"taxes", json_number(g.taxes)},
                           {"paid_for_detector_messages", json_number(g.to_detectors)},
                           {"born", json_number(g.born)},
                           {"died", json_number(g.died)},
                           {"shared", json_number(g.shared)},
                           {"births",
                            {{"cover_detector", g.births[0]},
                             {"cover_effector", g.births[1]},
                             {"genetic", g.births[2]},
                             {"chaining", g.births[3]}}},
                           {"deaths", g.deaths}};
    }
    modules.push_back(std::move(module));
  }
  return modules;
}

std::string summary_json(const dsl::ScenarioModel& m, const RunResult& r, bool expert, const Provenance& how) {
  std::uint32_t goal = 0, timeout = 0, estop = 0, link_failure = 0;
  SimTime total{};
  double cost = 0.0;
  for (const auto& t : r.trials) {
    goal += t.result.outcome == Outcome::goal;
    timeout += t.result.outcome == Outcome::timeout;
    estop += t.result.outcome == Outcome::estop;
    link_failure += t.result.outcome == Outcome::link_failure;
    total += t.result.duration;
    cost += t.result.cost;
  }
  const auto n = static_cast<std::uint32_t>(r.trials.size());
  const std::uint32_t k = std::min<std::uint32_t>(10, n);
  Json sessions = Json::array();
  Json starts = Json::array();
  for (std::uint32_t s = 0; s < m.plan.sessions.size(); ++s) {
    const auto [first, last] = m.plan.span(s);
    if (first > n) break;
    const std::uint32_t end = std::min(last, n);
    const std::uint32_t k10 = std::min<std::uint32_t>(10, end - first + 1);
    sessions.push_back({{"name", m.plan.sessions[s].name},
                        {"first", first},
                        {"last", end},
                        {"mean_cycles", json_number(mean_cycles(r.trials, first, end))},
                        {"mean_cycles_first_10", json_number(mean_cycles(r.trials, first, first + k10 - 1))},
                        {"mean_cycles_last_10", json_number(mean_cycles(r.trials, end + 1 - k10, end))},
                        {"mean_cycles_last_20", json_number(mean_cycles_last(m, r.trials, s, 20))}});
    for (const auto& b : m.plan.sessions[s].starts) {
      const auto& sp = m.world.starts[b.start_index];
      starts.push_back({{"name", sp.name},
                        {"first", first + b.first - 1},
                        {"last", first + b.last - 1},
                        {"mean_cycles", json_number(mean_cycles(r.trials, first + b.first - 1, first + b.last - 1))}});
    }
  }
  Json j = summary_head_json("dqlcs-summary/3", m);
  j["load_rules"] = how.load_rules_file.empty()
      ? Json(nullptr)
      : Json{{"file", how.load_rules_file}, {"sha256", how.load_rules_sha256}};
  j["command"] = how.command.empty() ? Json(nullptr) : Json(how.command);
  j["seed"] = m.seed;
  j["policy"] = expert ? "expert" : "qlcs";
  j["trials"] = n;
  j["outcomes"] = {{"goal", goal}, {"timeout", timeout}, {"estop", estop}, {"link_failure", link_failure}};
  j["mean_cycles"] = json_number(mean_cycles(r.trials, 1, n));
  j["mean_cycles_first_10"] = json_number(mean_cycles(r.trials, 1, k));
  j["mean_cycles_last_10"] = json_number(mean_cycles(r.trials, n - k + 1, n));
  j["sessions"] = std::move(sessions);
  j["starts"] = std::move(starts);
  j["total_cost"] = json_number(cost);
  j["sim_time_s"] = json_seconds(total);
  j["link"] = counters_json(r.counters);
  j["modules"] = modules_json(m, *r.agent);
  return json_text(j);
}

std::vector<std::pair<std::string, std::string>> output_files(const dsl::ScenarioModel& m, const RunResult& r,
                                                              bool expert, const Provenance& how) {
  const auto streamed = [&](std::string_view name) {
    return std::any_of(r.streamed.begin(), r.streamed.end(), [&](const auto& f) { return f.first == name; });
  };
  std::vector<std::pair<std::string, std::string>> files;
  if (!streamed("trials.csv")) files.emplace_back("trials.csv", r.trials_csv);
  for (std::uint32_t u = 0; u < m.arch.modules.size(); ++u)
    files.emplace_back("rules-" + m.arch.modules[u].name + ".csv", rules_csv(m, *r.agent, u));
  files.emplace_back("summary.json", summary_json(m, r, expert, how));
  files.emplace_back("learning-curve.svg", learning_curve_svg(m, r.trials));
  if (r.trajectory && !streamed("trajectory.csv")) files.emplace_back("trajectory.csv", r.trajectory_csv);
  if (r.trajectory && has_bba(m) && !streamed("economy.csv")) files.emplace_back("economy.csv", r.economy_csv);
  if (r.path) {
    if (!streamed("path.csv")) files.emplace_back("path.csv", path_csv(r.path_points));
    files.emplace_back("path.svg",
                       paths_figure(m, r.path_points, r.path_trials, static_cast<std::uint32_t>(r.trials.size())));
  }
  return files;
}

} // namespace dqlcs::app
