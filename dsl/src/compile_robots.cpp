// The compile step's robots (§4.2.1): [[robots]] and their own tables, unlike modules, the
// classifier bus's sharing and the peer group.
#include "compiler.hpp"

#include "dqlcs/core/sensor_packet.hpp"
#include "dqlcs/devices/protocol.hpp"
#include "dqlcs/devices/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dqlcs::dsl::compiling {

namespace {

/// "learner and robot": the tables robot `rs` gives of its own.
std::string own_key_list(const RobotSpec& rs) {
  std::string s;
  for (std::size_t i = 0; i < rs.own_keys.size(); ++i)
    s += (i == 0 ? "" : i + 1 == rs.own_keys.size() ? " and " : ", ") + rs.own_keys[i].value;
  return s;
}

} // namespace

/// A robot's own scenario (RobotSpec::own), compiled alone: its errors but those said already
/// join the scenario's, its warnings the scenario's once it has them.
std::shared_ptr<const ScenarioModel> Compiler::own_model(const RobotSpec& rs) {
  auto r = compile_scenario(*rs.own);
  // An error outside the robot's own tables (a session driving a module it has not) names it.
  for (auto& e : r.errors)
    if (e.message.find("robots." + rs.name.value) == std::string::npos)
      e.message += fmt::format(" (for robot '{}', which has its own {})", rs.name.value, own_key_list(rs));
  add_unsaid(out_, std::move(r.errors));
  if (!r.value) return nullptr;
  own_warnings_.insert(own_warnings_.end(), r.value->warnings.begin(), r.value->warnings.end());
  return std::make_shared<const ScenarioModel>(std::move(*r.value));
}

/// [[robots]] (§4.2.1): names, each robot's starts over the scenario's, beacons, breakdowns,
/// and no two robots overlapping at a start. A group of one becomes the one robot.
void Compiler::robots(ScenarioModel& m) {
  if (s_.robots.empty()) return;
  std::vector<RobotMember> members;
  for (std::size_t i = 0; i < s_.robots.size(); ++i) {
    const RobotSpec& rs = s_.robots[i];
    check_file_name(rs.name, fmt::format("robots[{}].name", i + 1));
    for (std::size_t j = 0; j < i; ++j)
      if (s_.robots[j].name.value == rs.name.value)
        d_.error(rs.name.loc, fmt::format("two robots are named '{}'", rs.name.value));
    RobotMember r{rs.name.value, m.world.starts, std::nullopt, std::nullopt};
    if (rs.seed) r.seed = static_cast<std::uint64_t>(rs.seed->value);
    if (rs.own) r.own = own_model(rs);
    const devices::RobotDef& body = r.own ? r.own->world.robot : s_.robot;
    for (std::size_t k = 0; k < rs.starts.size(); ++k) {
      const StartSpec& st = rs.starts[k];
      bool found = false;
      for (auto& pose : r.starts)
        if (pose.name == st.name) {
          found = true;
          pose.pose = st.pose.pose;
          if (rs.start_jitter[k]) {
            pose.jitter_m = st.pose.jitter_m;
            pose.jitter_rad = st.pose.jitter_rad;
          }
          check_start(pose, st.loc, fmt::format("robot '{}': start", rs.name.value), body);
        }
      if (!found) {
        std::string names;
        for (const auto& pose : m.world.starts)
          if (names.find("'" + pose.name + "'") == std::string::npos)
            names += (names.empty() ? "" : ", ") + ("'" + pose.name + "'");
        d_.error(st.loc,
                 fmt::format("robot '{}': no start is named '{}' (the scenario's starts: {})", rs.name.value, st.name,
                             names));
      }
    }
    if (rs.beacon) r.beacon_frequency = static_cast<int>(rs.beacon->value);
    if (rs.down) {
      const auto [from, to] = rs.down->value;
      if (to > static_cast<std::int64_t>(m.plan.trials()))
        d_.error(rs.down->loc,
                 fmt::format("robot '{}' is down up to trial {}, but the scenario has {} trials", rs.name.value, to,
                             m.plan.trials()));
      if (s_.robots.size() == 1)
        d_.error(rs.down->loc,
                 fmt::format("robot '{}' is the only robot: down needs others to carry on", rs.name.value));
      r.down =
          std::pair<std::uint32_t, std::uint32_t>{static_cast<std::uint32_t>(from), static_cast<std::uint32_t>(to)};
    }
    if (rs.down_time) {
      if (s_.robots.size() == 1)
        d_.error(rs.down_time->loc,
                 fmt::format("robot '{}' is the only robot: down needs others to carry on", rs.name.value));
      r.down_time = std::pair<SimTime, SimTime>{SimTime::from_seconds(rs.down_time->value.first),
                                                SimTime::from_seconds(rs.down_time->value.second)};
    }
    members.push_back(std::move(r));
  }
  // A group whose every robot is down for every trial measures nothing and runs nothing.
  const auto down_throughout = [&](const RobotMember& r) {
    const SimTime longest = SimTime::from_ns(m.world.timing.trial_limit.ns() * std::int64_t{m.plan.trials()});
    return (r.down && r.down->first <= 1 && r.down->second >= m.plan.trials()) ||
        (r.down_time && r.down_time->first.ns() == 0 && r.down_time->second >= longest);
  };
  if (members.size() >= 2 && std::all_of(members.begin(), members.end(), down_throughout))
    d_.error(s_.robots.back().loc,
             fmt::format("every robot of the group is down for every one of its {} trials: nothing would run; "
                         "keep one up for some of them",
                         m.plan.trials()));
  // No two robots may overlap at a start, wherever their jitter puts them: in a shared arena,
  // for in separate ones they never meet.
  const auto body = [&](const RobotMember& r) -> const devices::RobotDef& {
    return r.own ? r.own->world.robot : m.world.robot;
  };
  const bool separate = s_.arena && s_.arena->value == "separate";
  for (std::size_t k = 0; !separate && k < m.world.starts.size(); ++k)
    for (std::size_t i = 0; i < members.size(); ++i)
      for (std::size_t j = 0; j < i; ++j) {
        const auto& a = members[i].starts[k];
        const auto& b = members[j].starts[k];
        const devices::RobotDef &ra = body(members[i]), &rb = body(members[j]);
        const double reach = ra.radius_m + rb.radius_m + std::max(ra.estop.clearance_m, rb.estop.clearance_m);
        const double spread = std::sqrt(2.0) * (a.jitter_m + b.jitter_m);
        const double apart = (a.pose.position - b.pose.position).norm();
        // At the robot's own entry for this start, if it has one.
        SourceLoc at = s_.robots[i].loc;
        for (const auto& st : s_.robots[i].starts)
          if (st.name == a.name) at = st.loc;
        if (apart - spread <= reach)
          d_.error(at,
                   fmt::format("robots '{}' and '{}' can start within each other's E-stop clearance at start '{}': "
                               "{:.3f} m apart, ±{:.3f} m of jitter, {:.3f} m needed",
                               members[i].name, members[j].name, a.name, apart, spread, reach));
      }
  if (members.size() == 1) { // a group of one is the robot alone
    m.world.starts = members.front().starts;
    if (const auto& own = members.front().own) {
      m.world.robot = own->world.robot;
      m.arch = own->arch;
      m.info = own->info;
      m.learning = own->learning;
      m.expert = own->expert;
      m.expert_module = own->expert_module;
    }
    if (s_.robots.front().seed)
      d_.error(s_.robots.front().seed->loc,
               fmt::format("robot '{}' is the only robot: its seed is the scenario's ([scenario] seed)",
                           s_.robots.front().name.value));
  } else {
    m.robots = std::move(members);
  }
}

/// With sharing on, robots whose modules of one name differ (in learner kind, inputs or action
/// width) would hand each other classifiers that cannot merge: refused, unless [sharing] declares
/// unlike_modules = "ignore" (each then merges only what fits its own and counts the rest unmatched).
void Compiler::unlike_modules(const ScenarioModel& m) {
  if (s_.unlike_modules && s_.unlike_modules->value == "ignore") return;
  const auto where = [&](std::size_t i) {
    const RobotSpec& rs = s_.robots[i];
    for (const auto& k : rs.own_keys)
      if (k.value == "learner" || k.value == "modules" || k.value == "robot") return k.loc;
    return rs.loc;
  };
  for (std::size_t i = 1; i < m.robots.size(); ++i) {
    const ScenarioModel& b = m.member(i);
    for (std::size_t j = 0; j < i; ++j) {
      const ScenarioModel& a = m.member(j);
      if (&a == &b) continue;
      for (std::size_t u = 0; u < b.arch.modules.size(); ++u)
        for (std::size_t v = 0; v < a.arch.modules.size(); ++v) {
          const ModuleDef &mb = b.arch.modules[u], &ma = a.arch.modules[v];
          if (ma.name != mb.name) continue;
          std::string differ;
          if (ma.learner != mb.learner)
            differ =
                fmt::format("learner \"{}\" and \"{}\"", learner_kind_name(ma.learner), learner_kind_name(mb.learner));
          else if (a.info[v].input_names != b.info[u].input_names)
            differ = fmt::format("inputs [{}] and [{}]", fmt::join(a.info[v].input_names, ", "),
                                 fmt::join(b.info[u].input_names, ", "));
          else if (ma.output_bits != mb.output_bits)
            differ = fmt::format("{} and {} action bits", ma.output_bits, mb.output_bits);
          if (differ.empty()) continue;
          d_.error(where(i),
                   fmt::format("robots '{}' and '{}' share classifiers ([sharing]), but their modules '{}' differ "
                               "({}): one's classifiers cannot merge into the other's; declare [sharing] "
                               "unlike_modules = \"ignore\" to let each merge only what fits its own, or give "
                               "them modules of other names",
                               m.robots[j].name, m.robots[i].name, mb.name, differ));
          return;
        }
    }
  }
}

/// [sharing] and [bus] (§4.2.1) go with a group, and sharing with Q-learning modules.
void Compiler::sharing(ScenarioModel& m) {
  m.sharing = s_.sharing;
  m.bus = s_.bus;
  const bool group = s_.robots.size() >= 2;
  if (s_.measured) {
    bool found = false;
    std::string names;
    for (std::uint32_t i = 0; i < s_.robots.size(); ++i) {
      names += (names.empty() ? "'" : ", '") + s_.robots[i].name.value + "'";
      if (s_.robots[i].name.value == s_.measured->value) {
        m.measured = group ? i : 0;
        found = true;
      }
    }
    if (!found)
      d_.error(s_.measured->loc,
               fmt::format("[measure] robot = '{}' is not one of [[robots]]{}", s_.measured->value,
                           names.empty() ? std::string(" (there are none)") : " (" + names + ")"));
  }
  if (s_.arena) {
    m.shared_arena = s_.arena->value == "shared";
    if (!group) d_.error(s_.arena->loc, "[group] arena is the robots': it needs [[robots]] of two or more");
  }
  if (s_.bus_loc && !group) d_.error(*s_.bus_loc, "[bus] connects a group: it needs [[robots]] of two or more");
  if (!s_.sharing_loc) return;
  if (!group) d_.error(*s_.sharing_loc, "[sharing] is between robots: it needs [[robots]] of two or more");
  for (std::size_t i = 0; i < std::max<std::size_t>(1, m.robots.size()); ++i) {
    const ScenarioModel& own = m.member(i);
    for (const auto& md : own.arch.modules)
      if (md.learner == LearnerKind::xcs) {
        d_.error(*s_.sharing_loc,
                 fmt::format("[sharing] carries Q-learning and bucket-brigade classifiers; module '{}'{} has "
                             "learner = \"xcs\" (macroclassifiers are not shared yet)",
                             md.name, &own == &m ? std::string() : " of robot '" + m.robots[i].name + "'"));
        return;
      }
  }
  if (group) unlike_modules(m);
}

void Compiler::check_groups() {
  const auto& gs = s_.robot.groups;
  for (std::size_t i = 0; i < gs.size(); ++i) {
    const SourceLoc at = i < s_.group_locs.size() ? s_.group_locs[i] : s_.groups_loc;
    for (std::size_t j = 0; j < i; ++j)
      if (gs[j].name == gs[i].name) d_.error(at, fmt::format("two sensor groups are named '{}'", gs[i].name));
    if (gs[i].name.find('.') != std::string::npos)
      d_.error(at, fmt::format("sensor group name '{}' must not contain '.'", gs[i].name));
    if (gs[i].sonar.min_range_m >= gs[i].sonar.max_range_m)
      d_.error(at, fmt::format("sensor group '{}': sonar min_range_m must be below max_range_m", gs[i].name));
    if (gs[i].sonar.range_bits != gs.front().sonar.range_bits)
      d_.error(at,
               fmt::format("sensor group '{}': every group must use the same sonar range_bits (the host "
                           "decodes one resolution)",
                           gs[i].name));
  }
}

/// architecture.kind = "peer" (§7): two or more members that move the robot, share one action
/// table and learn alike, for the Peer mediator to choose among.
void Compiler::peer_group(ScenarioModel& m) {
  const auto& mods = m.arch.modules;
  if (s_.architecture.value == "peer") {
    PeerGroup g;
    g.epsilon = s_.mediator_epsilon;
    for (const auto& n : s_.peer_members.value) {
      const auto mi = m.module_index(n.value);
      if (!mi) {
        no_module(n, "architecture.members");
        continue;
      }
      const ModuleDef& md = mods[*mi];
      if (!md.actions) d_.error(n.loc, fmt::format("peer '{}' must drive the robot: give it actions = [...]", n.value));
      if (!g.members.empty() && md.output_bits != mods[g.members.front()].output_bits)
        d_.error(n.loc,
                 fmt::format("peer '{}' has a {}-bit action; the peers must share their action tables", n.value,
                             md.output_bits));
      // The mediator compares nominations by one measure: the lowest Q, or the highest bid.
      if (!g.members.empty() && md.learner != mods[g.members.front()].learner)
        d_.error(n.loc,
                 fmt::format("peer '{}' has learner = \"{}\" and peer '{}' learner = \"{}\": the "
                             "mediator compares the peers' nominations by Q or by bid, so the peers "
                             "learn alike",
                             n.value, learner_kind_name(md.learner), mods[g.members.front()].name,
                             learner_kind_name(mods[g.members.front()].learner)));
      g.members.push_back(*mi);
    }
    if (g.members.size() < 2) // at the list, or where the kind is when there is none
      d_.error(s_.peer_members.loc.line > 0 ? s_.peer_members.loc : s_.architecture.loc,
               s_.peer_members.loc.line > 0
                   ? "architecture.members must name at least two peer modules"
                   : "kind = \"peer\" needs architecture.members, the peer modules (at least two)");
    m.arch.peer = g;
  } else if (!s_.peer_members.value.empty()) {
    d_.error(s_.peer_members.loc, "architecture.members goes with kind = \"peer\"");
  }
}

} // namespace dqlcs::dsl::compiling
