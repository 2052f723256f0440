// The compile step's sessions (§6.2): which module drives, which learn, delegation, start blocks.
#include "compiler.hpp"

#include "dqlcs/core/sensor_packet.hpp"
#include "dqlcs/devices/protocol.hpp"
#include "dqlcs/devices/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dqlcs::dsl::compiling {

/// One [[sessions]] entry (or [trials]): the plan's session, and what the learners do in it.
void Compiler::session(const SessionSpec& ss, const std::string& name, ScenarioModel& m) {
  Session def;         // the plan: its trials and their starts
  SessionLearning how; // what the learners do in it
  def.name = name;
  how.max_cycles = ss.max_cycles;
  how.frozen_greedy = ss.frozen.value == "greedy";
  const std::string ties = ss.frozen_ties ? ss.frozen_ties->value : how.frozen_greedy ? "first" : "random";
  how.frozen_ties = ties == "first" ? TieBreak::first
      : ties == "fixed_random"      ? TieBreak::fixed_random
      : ties == "unused"            ? TieBreak::unused_string
                                    : TieBreak::random;
  how.credit = ss.credit.value == "routed" ? Credit::routed : Credit::holistic;
  def.driver = driving_module(ss, m);
  const std::vector<bool> active = active_modules(def.driver, m);
  how.learns = learners(ss, active, m);
  delegation(ss, def.driver, active, how, m);
  const auto& mods = m.arch.modules;
  // An own string for each never-updated condition needs the conditions known at the freeze.
  if (how.frozen_ties == TieBreak::unused_string)
    for (std::size_t u = 0; u < mods.size(); ++u)
      if (active[u] && !how.learns[u] && mods[u].cover)
        d_.error(ss.frozen_ties->loc,
                 fmt::format("frozen_ties = \"unused\" needs every frozen module to keep all its rules, but "
                             "module '{}' has rules = \"cover\"",
                             mods[u].name));
  const std::optional<CostsSpec>& cs = ss.costs ? ss.costs : s_.costs;
  if (cs)
    how.costs = costs(*cs, m);
  else
    d_.error(ss.loc, fmt::format("session '{}' has no costs: give [costs] or the session's costs = {{...}}", name));
  const auto& gs = ss.goal ? ss.goal : s_.goal;
  if (gs)
    how.goal = goal(*gs);
  else
    d_.error(ss.loc,
             fmt::format("session '{}' has no goal: give [goal] or the session's goal = {{ all = [...] }}", name));
  if (how.credit == Credit::routed) {
    bool any = false;
    for (const auto& t : how.costs.terms) any = any || !t.modules.empty();
    if (!any) d_.error(ss.credit.loc, "credit = \"routed\" needs cost terms that name their modules (modules = [...])");
  }
  def.trials = static_cast<std::uint32_t>(ss.trials.value);
  def.starts = start_blocks(ss, def.trials, m);
  m.plan.sessions.push_back(std::move(def));
  m.learning.push_back(std::move(how));
}

/// The module whose actions move the robot: `drive`, or the one module no other reads;
/// nullopt for the peers (drive = "peer").
std::optional<std::uint32_t> Compiler::driving_module(const SessionSpec& ss, const ScenarioModel& m) {
  const auto& mods = m.arch.modules;
  std::optional<std::uint32_t> driver;
  if (ss.drive) {
    if (m.arch.peer && ss.drive->value == "peer") {
      driver.reset();
    } else if (auto mi = m.module_index(ss.drive->value)) {
      driver = *mi;
      if (!mods[*mi].actions)
        d_.error(ss.drive->loc,
                 fmt::format("module '{}' cannot drive the robot: it has no actions = [...]", ss.drive->value));
    } else {
      no_module(*ss.drive, "drive");
    }
  } else if (!m.arch.peer) {
    driver = root(m);
    if (!driver)
      d_.error(ss.loc, "several modules are read by no other: say which drives the robot with drive = \"<module>\"");
    else if (!mods[*driver].actions)
      d_.error(ss.loc, fmt::format("module '{}' drives the robot but has no actions = [...]", mods[*driver].name));
  }
  return driver;
}

/// The modules that take part in a session: the driver and everything it reads (the peers and theirs).
std::vector<bool> Compiler::active_modules(std::optional<std::uint32_t> driver, const ScenarioModel& m) const {
  const auto& mods = m.arch.modules;
  std::vector<bool> active(mods.size(), false);
  if (driver) {
    for (const auto u : m.arch.closure(*driver)) active[u] = true;
  } else if (m.arch.peer) {
    for (const auto p : m.arch.peer->members)
      for (const auto u : m.arch.closure(p)) active[u] = true;
  }
  return active;
}

/// Which modules learn: every active one, or those `learn` names (each must be active).
std::vector<bool> Compiler::learners(const SessionSpec& ss, const std::vector<bool>& active, const ScenarioModel& m) {
  const auto& mods = m.arch.modules;
  std::vector<bool> learns = active;
  if (ss.learn) {
    learns.assign(mods.size(), false);
    for (const auto& n : ss.learn->value) {
      const auto mi = m.module_index(n.value);
      if (!mi)
        no_module(n, "learn");
      else if (!active[*mi])
        d_.error(n.loc,
                 fmt::format("learn: module '{}' takes no part in this session (the driving module does not "
                             "read it)",
                             n.value));
      else
        learns[*mi] = true;
    }
  }
  return learns;
}

/// Delegation: with `delegate` above 0, the modules the driver reads that can move the robot.
void Compiler::delegation(const SessionSpec& ss, std::optional<std::uint32_t> driver, const std::vector<bool>& active,
                          SessionLearning& how, const ScenarioModel& m) {
  const auto& mods = m.arch.modules;
  if (ss.delegate && ss.delegate->value > 0.0) {
    how.delegate = ss.delegate->value;
    if (!driver) {
      d_.error(ss.delegate->loc, "delegate needs a driving module, not drive = \"peer\"");
    } else if (ss.delegates) {
      for (const auto& n : ss.delegates->value) {
        const auto mi = m.module_index(n.value);
        if (!mi)
          no_module(n, "delegates");
        else if (*mi == *driver || !active[*mi])
          d_.error(n.loc, fmt::format("delegates: module '{}' is not one the driving module reads", n.value));
        else if (!mods[*mi].actions)
          d_.error(n.loc, fmt::format("delegates: module '{}' has no actions = [...] to move the robot with", n.value));
        else
          how.delegates.push_back(*mi);
      }
    } else {
      for (const auto u : m.arch.closure(*driver))
        if (u != *driver && mods[u].actions) how.delegates.push_back(u);
      if (how.delegates.empty())
        d_.error(ss.delegate->loc, "delegate: no module the driving module reads has actions = [...] to delegate to");
    }
  } else if (ss.delegates) {
    d_.error(ss.delegates->loc, "delegates goes with delegate = <probability above 0>");
  }
}

/// The session's start blocks: each `starts` entry's trials, which must cover 1..n once each;
/// its pose goes to the world's list of start poses.
std::vector<StartBlock> Compiler::start_blocks(const SessionSpec& ss, std::uint32_t n, ScenarioModel& m) {
  std::vector<StartBlock> blocks;
  std::vector<int> owner(n + 1, -1);
  for (std::size_t i = 0; i < ss.starts.value.size(); ++i) {
    const auto& st = ss.starts.value[i];
    const auto [first, last] = st.trials.value;
    if (first < 1 || last < first || last > static_cast<std::int64_t>(n)) {
      d_.error(
          st.trials.loc,
          fmt::format("trials [{}, {}] must satisfy 1 <= first <= last <= the session's trials ({})", first, last, n));
      continue;
    }
    for (auto t = first; t <= last; ++t) {
      if (owner[t] >= 0) {
        d_.error(st.trials.loc, fmt::format("trial {} already starts from starts[{}]", t, owner[t] + 1));
        break;
      }
      owner[t] = static_cast<int>(i);
    }
    blocks.push_back(StartBlock{static_cast<std::uint32_t>(first), static_cast<std::uint32_t>(last),
                                static_cast<std::uint32_t>(m.world.starts.size())});
    check_start(st.pose, st.loc, "start");
    m.world.starts.push_back(st.pose);
  }
  for (std::uint32_t t = 1; t <= n; ++t)
    if (owner[t] < 0) {
      d_.error(ss.starts.loc, fmt::format("trial {} has no start pose: starts must cover trials 1..{}", t, n));
      break;
    }
  return blocks;
}

void Compiler::sessions(ScenarioModel& m) {
  if (s_.has_trials) {
    session(s_.implicit, "main", m);
    return;
  }
  if (s_.sessions.empty()) {
    d_.error(s_.sessions_loc, "[[sessions]] is empty: a scenario needs at least one session");
    return;
  }
  for (std::size_t i = 0; i < s_.sessions.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j)
      if (s_.sessions[j].name == s_.sessions[i].name)
        d_.error(s_.sessions[i].loc, fmt::format("two sessions are named '{}'", s_.sessions[i].name));
    session(s_.sessions[i], s_.sessions[i].name, m);
  }
}

} // namespace dqlcs::dsl::compiling
