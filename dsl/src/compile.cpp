// Compile step: ScenarioSpec -> ScenarioModel. Resolves sensor and module names and action
// labels, checks sizes (action tables fill their bits, conditions fit), the module graph (no
// cycles, one robot-driving root), sessions and trial coverage.
#include "reader.hpp"

#include "dqlcs/core/sensor_packet.hpp"
#include "dqlcs/devices/protocol.hpp"
#include "dqlcs/devices/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dqlcs::dsl {
namespace {

std::optional<SensorKind> kind_of(std::string_view k) {
  if (k == "range") return SensorKind::range;
  if (k == "goal1") return SensorKind::goal1;
  if (k == "goal2") return SensorKind::goal2;
  if (k == "obstacle") return SensorKind::obstacle;
  return std::nullopt;
}

std::string group_names(const devices::RobotDef& robot) {
  std::string s;
  for (const auto& g : robot.groups) s += (s.empty() ? "" : ", ") + g.name;
  return s;
}

std::vector<std::string> module_names(const ScenarioModel& m) {
  std::vector<std::string> names;
  for (const auto& md : m.arch.modules) names.push_back(md.name);
  return names;
}

/// "learner and robot": the tables robot `rs` gives of its own.
std::string own_key_list(const RobotSpec& rs) {
  std::string s;
  for (std::size_t i = 0; i < rs.own_keys.size(); ++i)
    s += (i == 0 ? "" : i + 1 == rs.own_keys.size() ? " and " : ", ") + rs.own_keys[i].value;
  return s;
}

class Compiler {
public:
  Compiler(const ScenarioSpec& s, std::vector<Diagnostic>& out) : s_(s), out_(out), d_(s.file, out, &s.includes) {}

  /// A name that becomes part of a file name (out/<scenario>/, rules-<module>.csv) must stay one.
  void check_file_name(const Located<std::string>& name, std::string_view what) {
    const std::string& n = name.value;
    const bool ok =
        !n.empty() && n.size() <= 64 && n[0] != '.' && n[0] != '-' && std::all_of(n.begin(), n.end(), [](char c) {
          return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
              c == '.';
        });
    if (!ok)
      d_.error(name.loc,
               fmt::format("{} '{}' names output files: use 1-64 letters, digits, '_', '-' or '.', "
                           "not starting with '.' or '-'",
                           what, n));
  }

  ScenarioModel run() {
    ScenarioModel m;
    m.file = s_.file;
    m.includes = s_.includes;
    m.source = s_.source;
    m.overrides = s_.overrides;
    m.effective = s_.effective;
    check_file_name(s_.name, "scenario.name");
    m.name = s_.name.value;
    m.description = s_.description;
    m.seed = s_.seed;
    m.world.map = s_.map;
    m.world.robot = s_.robot;
    m.world.timing = s_.timing;
    m.world.seed = s_.seed;
    check_world();
    check_groups();
    range_bits_ = s_.robot.groups.empty() ? 3 : s_.robot.groups.front().sonar.range_bits;
    tables_.rotation = table(s_.rotation, Axis::rotation, "rotation");
    tables_.translation = table(s_.translation, Axis::translation, "translation");
    modules(m);
    if (d_.count() == 0) graph(m);
    if (d_.count() == 0) sessions(m);
    if (d_.count() == 0) trial_duration(m);
    if (d_.count() == 0) labels(m);
    if (d_.count() == 0) expert(m);
    if (d_.count() == 0) robots(m);
    if (d_.count() == 0) sharing(m);
    if (d_.count() == 0) motion_per_cycle(m);
    add_unsaid(m.warnings, std::move(own_warnings_));
    return m;
  }

  /// A robot's own scenario (RobotSpec::own), compiled alone: its errors but those said already
  /// join the scenario's, its warnings the scenario's once it has them.
  std::shared_ptr<const ScenarioModel> own_model(const RobotSpec& rs) {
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
  void robots(ScenarioModel& m) {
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
  void unlike_modules(const ScenarioModel& m) {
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
              differ = fmt::format("learner \"{}\" and \"{}\"", learner_kind_name(ma.learner),
                                   learner_kind_name(mb.learner));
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
  void sharing(ScenarioModel& m) {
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

  /// A translation that carries the robot, in one execution cycle, more than this fraction of
  /// the way from a start pose to the nearest object is worth a warning (ours): the learner sees
  /// the world once a cycle, and such a step can run into what it has not yet seen.
  static constexpr double kStepWarning = 0.5;

  /// Motion per cycle is velocity × cycle time, and the cycle is the whole execution cycle of
  /// §5.1.6 (closed form, at the longest pings, one motor command), not hold_s alone.
  void motion_per_cycle(ScenarioModel& m) {
    if (!s_.translation || m.world.starts.empty()) return;
    const SimTime cycle = devices::closed_form_cycle(m.world.timing, m.world.robot.groups.size(),
                                                     devices::longest_echoes(m.world.robot.groups), 1, 0);
    double nearest = std::numeric_limits<double>::infinity();
    std::string start_name;
    for (std::size_t i = 0; i < m.world.starts.size(); ++i) {
      const auto& st = m.world.starts[i];
      const double gap = devices::clearance(m.world.map, st.pose.position, m.world.robot.radius_m);
      if (gap < nearest) {
        nearest = gap;
        start_name = st.name.empty() ? fmt::format("start {}", i + 1) : fmt::format("start '{}'", st.name);
      }
    }
    if (!std::isfinite(nearest) || nearest <= 0.0) return;
    for (const auto& a : s_.translation->value) {
      const auto counts = hex4_value(a.velocity.value);
      if (!counts) continue;
      const double v = *counts * m.world.robot.base.translation_mps_per_count;
      const double step = v * cycle.seconds();
      if (step > kStepWarning * nearest)
        d_.warning(a.velocity.loc,
                   fmt::format("translation '{}' carries the robot {:.2f} m a cycle ({:.3f} m/s × {:.2f} s, the whole "
                               "execution cycle, not hold_s alone): more than half the {:.2f} m from {} to "
                               "the nearest object, so the E-stop may end many trials",
                               a.label.value, step, v, cycle.seconds(), nearest, start_name),
                   m.warnings);
    }
    // A turn wider, in one cycle, than the goal detectors' joint field of view can carry a beacon
    // from one side of it to the other between two looks.
    if (!s_.rotation) return;
    double view = std::numeric_limits<double>::infinity();
    for (const auto& b : m.world.map.beacons) view = std::min(view, detector_view(m, b.frequency));
    if (!std::isfinite(view)) return;
    for (const auto& a : s_.rotation->value) {
      const auto counts = hex4_value(a.velocity.value);
      if (!counts) continue;
      const double w = *counts * m.world.robot.base.rotation_radps_per_count;
      const double turn = w * cycle.seconds();
      if (turn > view)
        d_.warning(a.velocity.loc,
                   fmt::format("rotation '{}' turns the robot {:.0f}° a cycle ({:.1f}°/s × {:.2f} s, the whole "
                               "execution cycle): more than the {:.0f}° the goal detectors see together, so a "
                               "beacon can pass from one side to the other between two looks",
                               a.label.value, devices::to_deg(turn), devices::to_deg(w), cycle.seconds(),
                               devices::to_deg(view)),
                   m.warnings);
    }
  }

  /// The widest angle, about the robot, that the goal detectors tuned to `frequency` see without
  /// a gap (their cones merged); infinity when no detector is tuned to it.
  static double detector_view(const ScenarioModel& m, int frequency) {
    std::vector<std::pair<double, double>> cones;
    for (const auto& g : m.world.robot.groups)
      for (const auto* d : {&g.goal1, &g.goal2})
        if (d->frequency == frequency) cones.emplace_back(g.angle_rad - d->fov_rad / 2, g.angle_rad + d->fov_rad / 2);
    if (cones.empty()) return std::numeric_limits<double>::infinity();
    std::sort(cones.begin(), cones.end());
    double widest = 0.0;
    auto [lo, hi] = cones.front();
    for (const auto& [a, b] : cones) {
      if (a > hi) {
        widest = std::max(widest, hi - lo);
        lo = a;
      }
      hi = std::max(hi, b);
    }
    return std::max(widest, hi - lo);
  }

private:
  // ---------------------------------------------------------------- world and robot
  void check_world() {
    std::vector<std::string> names;
    for (const auto& b : s_.map.beacons) names.push_back(b.name);
    std::sort(names.begin(), names.end());
    if (auto it = std::adjacent_find(names.begin(), names.end()); it != names.end())
      d_.error(s_.name.loc, fmt::format("two beacons are named '{}'", *it));
    // A beacon's housing cut by a wall: its light would come from inside the wall.
    for (std::size_t i = 0; i < s_.map.beacons.size(); ++i) {
      const auto& b = s_.map.beacons[i];
      for (const auto& w : s_.map.walls) {
        const double d = devices::distance_to_segment(b.position, w.from, w.to);
        if (d < b.radius_m)
          d_.error(i < s_.beacon_locs.size() ? s_.beacon_locs[i] : s_.name.loc,
                   fmt::format("beacon '{}' at ({:.2f}, {:.2f}) m is inside wall '{}': its housing (radius {:.2f} m) "
                               "reaches {:.2f} m past the wall's line",
                               b.name, b.position.x(), b.position.y(), w.name, b.radius_m, b.radius_m - d));
      }
    }
  }

  /// A start the robot cannot begin a trial from, an error at `at`: its footprint inside a wall,
  /// an obstacle or a beacon's housing, or (wherever its jitter puts it) within the E-stop's
  /// clearance of one, so that every trial from it would end at cycle 0.
  void check_start(const devices::StartPose& st, const SourceLoc& at, const std::string& who) {
    check_start(st, at, who, s_.robot);
  }
  void check_start(const devices::StartPose& st, const SourceLoc& at, const std::string& who,
                   const devices::RobotDef& robot) {
    const double radius = robot.radius_m, reach = robot.estop.clearance_m;
    const double gap = devices::clearance(s_.map, st.pose.position, radius); // negative: overlap
    const double spread = std::sqrt(2.0) * st.jitter_m;                      // the farthest jitter reaches
    if (!std::isfinite(gap) || gap - spread >= reach) return;
    const std::string object = devices::object_name(s_.map, devices::nearest_object(s_.map, st.pose.position, radius));
    const std::string name = st.name.empty() ? who : fmt::format("{} '{}'", who, st.name);
    if (gap < 0.0)
      d_.error(at,
               fmt::format("{} at ({:.2f}, {:.2f}) m puts the robot inside {}: its footprint (radius {:.2f} m) "
                           "overlaps it by {:.2f} m, so every trial from it would end at once; move it",
                           name, st.pose.position.x(), st.pose.position.y(), object, radius, -gap));
    else
      d_.error(at,
               fmt::format("{} at ({:.2f}, {:.2f}) m is within the E-stop's clearance ({:.2f} m) of {}: the "
                           "robot's edge is {:.2f} m from it{}, so the E-stop would end every trial from it at "
                           "cycle 0; move it",
                           name, st.pose.position.x(), st.pose.position.y(), reach, object, gap,
                           spread > 0.0 ? fmt::format(", {:.2f} m at the farthest of its jitter", gap - spread)
                                        : std::string()));
  }

  void check_groups() {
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

  /// `also`: other names that may stand where the sensor does (a module input's modules).
  std::optional<SensorRef> sensor(const Located<std::string>& name, std::vector<std::string> also = {}) {
    auto r = resolve_sensor(s_.robot, name.value);
    if (!r) {
      for (const auto& g : s_.robot.groups)
        for (const char* kind : {"range", "goal1", "goal2", "obstacle"}) also.push_back(g.name + "." + kind);
      d_.error(name.loc,
               fmt::format("unknown sensor '{}': write <group>.<range|goal1|goal2|obstacle> with a group "
                           "of robot.groups ({}){}",
                           name.value, group_names(s_.robot), did_you_mean(name.value, also)));
    }
    return r;
  }

  /// "no module is named 'x'", with the nearest module name.
  void no_module(const Located<std::string>& name, std::string_view where) {
    std::vector<std::string> names;
    for (const auto& ms : s_.modules) names.push_back(ms.name.value);
    d_.error(name.loc,
             fmt::format("{}: no module is named '{}'{}", where, name.value, did_you_mean(name.value, names)));
  }

  std::uint32_t width(SensorRef r) const { return sensor_width(r, range_bits_); }

  // ---------------------------------------------------------------- action tables
  std::optional<ActionTable> table(const std::optional<Located<std::vector<ActionSpec>>>& spec, Axis axis,
                                   std::string_view key) {
    if (!spec) return std::nullopt;
    ActionTable t;
    t.axis = axis;
    const std::size_t n = spec->value.size();
    if (n < 2 || (n & (n - 1)) != 0)
      d_.error(spec->loc,
               fmt::format("actions.{} has {} entries: an action table must have a power of two entries "
                           "(2, 4, 8, ...) so that its index fills its bits",
                           key, n));
    for (const auto& a : spec->value) {
      ActionEntry e;
      e.label = a.label.value;
      e.command.axis = axis;
      const std::string plus = axis == Axis::translation ? "T+" : "R+";
      const std::string minus = axis == Axis::translation ? "T-" : "R-";
      if (a.command.value == plus || a.command.value == minus)
        e.command.positive = a.command.value == plus;
      else
        d_.error(
            a.command.loc,
            fmt::format("actions.{}: command must be \"{}\" or \"{}\", not \"{}\"", key, plus, minus, a.command.value));
      const auto& v = a.velocity.value;
      const auto value = hex4_value(v);
      if (!value)
        d_.error(a.velocity.loc,
                 fmt::format("actions.{}: velocity must be four upper-case hex digits as in "
                             "\"TV 00E6\", not \"{}\"",
                             key, v));
      e.command.velocity = value.value_or(0);
      for (const auto& other : t.entries)
        if (other.label == e.label)
          d_.error(a.label.loc, fmt::format("actions.{}: label '{}' appears twice", key, e.label));
      t.entries.push_back(e);
    }
    return t;
  }

  std::optional<ActionCodec> codec(const Located<std::vector<Located<std::string>>>& names, const std::string& where) {
    ActionCodec c;
    bool rot = false;
    bool trans = false;
    for (const auto& n : names.value) {
      if (n.value == "rotation" && !rot && !trans) {
        rot = true;
        if (!tables_.rotation)
          d_.error(n.loc, fmt::format("{} names \"rotation\" but there is no actions.rotation table", where));
      } else if (n.value == "translation" && !trans) {
        trans = true;
        if (!tables_.translation)
          d_.error(n.loc, fmt::format("{} names \"translation\" but there is no actions.translation table", where));
      } else {
        d_.error(n.loc,
                 fmt::format("{} must be [\"rotation\"], [\"translation\"] or [\"rotation\", \"translation\"] "
                             "(rotation bits first, §6.1); \"{}\" does not fit",
                             where, n.value));
      }
    }
    if (names.value.empty()) d_.error(names.loc, fmt::format("{} must name an action table", where));
    if (rot) c.rotation = tables_.rotation;
    if (trans) c.translation = tables_.translation;
    if (c.bits() > kMaxActionBits)
      d_.error(names.loc, fmt::format("the action string would be {} bits; at most {}", c.bits(), kMaxActionBits));
    return c;
  }

  // ---------------------------------------------------------------- modules and their graph
  void modules(ScenarioModel& m) {
    const auto& specs = s_.modules;
    if (specs.empty() && !s_.single_learner) // (absent altogether: the reader already said so)
      d_.error(s_.modules_loc, "[[modules]] is empty: a scenario needs at least one learning module");
    for (std::size_t i = 0; i < specs.size(); ++i) {
      const ModuleSpec& ms = specs[i];
      ModuleDef def;
      def.name = ms.name.value.empty() ? std::string("qlcs") : ms.name.value;
      if (def.name.find('.') != std::string::npos)
        d_.error(ms.name.loc,
                 fmt::format("module name '{}' must not contain '.' (that is how sensors are named)", def.name));
      else if (!ms.name.value.empty())
        check_file_name(ms.name, "module name");
      for (std::size_t j = 0; j < i; ++j)
        if (m.arch.modules[j].name == def.name)
          d_.error(ms.name.loc, fmt::format("two modules are named '{}'", def.name));
      def.range_bits = range_bits_;
      def.learner = ms.learner.value == "bba" ? LearnerKind::bba
          : ms.learner.value == "xcs"         ? LearnerKind::xcs
                                              : LearnerKind::qlcs;
      def.params = ms.qlcs;
      def.bba = ms.bba;
      def.xcs = ms.xcs;
      // XCS's population starts empty and grows by covering (Butz and Wilson §3.2).
      def.cover = ms.rules.value == "cover" || def.learner == LearnerKind::xcs;
      def.bba.economy.cover = def.cover; // a bucket brigade that starts empty covers each unmatched message
      // Another kind's keys are not read: a warning, so that `--set learner.learner=bba` runs
      // a Q-learning scenario by the bucket brigade as it stands; silently when an included file
      // set them (a scenario that includes a Q-learning one to run it by another learner).
      const std::string kind = learner_kind_name(def.learner);
      for (const auto& [key, owner] : ms.unread)
        if (!d_.included(key.loc))
          d_.warning(key.loc,
                     fmt::format("module '{}' has learner = \"{}\": {} (a key of learner = \"{}\") is not read",
                                 def.name, kind, key.value, owner),
                     m.warnings);
      if (def.learner == LearnerKind::xcs && ms.rules.value == "all" && ms.rules.loc.line != 0 &&
          !d_.included(ms.rules.loc))
        d_.warning(ms.rules.loc,
                   fmt::format("module '{}' has learner = \"xcs\": rules = \"all\" is not read (XCS's population "
                               "starts empty and covers, Butz and Wilson §3.2)",
                               def.name),
                   m.warnings);
      const std::string where = s_.single_learner ? "learner.actions" : fmt::format("modules[{}].actions", i + 1);
      if (ms.actions) def.actions = codec(*ms.actions, where);
      if (ms.actions && ms.output_bits && def.actions && def.actions->bits() != ms.output_bits->value)
        d_.error(ms.output_bits->loc,
                 fmt::format("output_bits = {} but the module's action tables make {} bits", ms.output_bits->value,
                             def.actions->bits()));
      if (!ms.actions && !ms.output_bits)
        d_.error(ms.loc,
                 fmt::format("module '{}' needs actions = [...] (it drives the robot) or output_bits = N (a "
                             "thinker's output width)",
                             def.name));
      def.output_bits = def.actions ? def.actions->bits()
          : ms.output_bits          ? static_cast<std::uint8_t>(ms.output_bits->value)
                                    : 0;
      if (ms.message && ms.message->value == "action_and_condition") def.message = Message::action_and_condition;
      m.arch.modules.push_back(def);
      m.info.emplace_back();
    }
    // Inputs, once every module's name is known.
    for (std::size_t i = 0; i < specs.size(); ++i) {
      const ModuleSpec& ms = specs[i];
      ModuleDef& def = m.arch.modules[i];
      if (ms.inputs.value.empty())
        d_.error(ms.inputs.loc, fmt::format("module '{}' needs at least one input", def.name));
      for (const auto& n : ms.inputs.value) {
        ModuleInput in;
        if (auto mi = m.module_index(n.value)) {
          in.from_module = true;
          in.module = *mi;
        } else if (auto r = sensor(n, module_names(m))) {
          in.sensor = *r;
        } else {
          continue;
        }
        for (const auto& other : def.inputs)
          if (other.from_module == in.from_module && other.module == in.module &&
              (in.from_module || other.sensor == in.sensor))
            d_.error(n.loc, fmt::format("'{}' appears twice in the inputs of module '{}'", n.value, def.name));
        def.inputs.push_back(in);
        m.info[i].input_names.push_back(n.value);
      }
    }
  }

  /// The module graph (§4.2.3): no cycle, every module's rule list within bounds, and the peer group.
  void graph(ScenarioModel& m) {
    if (!acyclic(m)) return;
    rule_bounds(m);
    peer_group(m);
  }

  /// Whether the module graph has no cycle: a depth-first search with colours, reporting at the
  /// module whose inputs close the loop.
  bool acyclic(const ScenarioModel& m) {
    const auto& mods = m.arch.modules;
    std::vector<int> colour(mods.size(), 0);
    std::vector<std::uint32_t> path;
    bool cyclic = false;
    auto visit = [&](auto&& self, std::uint32_t u) -> void {
      colour[u] = 1;
      path.push_back(u);
      for (const auto& in : mods[u].inputs) {
        if (!in.from_module || cyclic) continue;
        if (colour[in.module] == 1) {
          std::string loop;
          for (auto it = std::find(path.begin(), path.end(), in.module); it != path.end(); ++it)
            loop += mods[*it].name + " <- ";
          d_.error(s_.modules[u].inputs.loc,
                   fmt::format("the module graph has a cycle: {}{}", loop, mods[in.module].name));
          cyclic = true;
        } else if (colour[in.module] == 0) {
          self(self, in.module);
        }
      }
      path.pop_back();
      colour[u] = 2;
    };
    for (std::uint32_t u = 0; u < mods.size() && !cyclic; ++u)
      if (colour[u] == 0) visit(visit, u);
    return !cyclic;
  }

  /// Each module's condition fits, its capacity holds what covering or rules = "all" puts in it,
  /// and the enumerated rule lists stay within memory.
  /// An XCS module's covering must be able to fill a match set (theta_mna actions; 0: every
  /// action) within its population N, and theta_mna is at most its actions.
  void xcs_bounds(const ModuleDef& d, const ModuleSpec& ms) {
    const std::uint64_t actions = std::uint64_t{1} << d.output_bits;
    const XcsParams& p = d.xcs.xcs;
    if (p.theta_mna > actions)
      d_.error(ms.loc, fmt::format("module '{}' has theta_mna = {} but only {} actions", d.name, p.theta_mna, actions));
    const std::uint64_t needed = p.theta_mna == 0 ? actions : p.theta_mna;
    if (p.population < needed)
      d_.error(ms.loc,
               fmt::format("module '{}' has population = {}, fewer than the {} classifiers covering makes for a "
                           "match set (theta_mna, 0: every action): give population >= {}",
                           d.name, p.population, needed, needed));
  }

  void rule_bounds(const ScenarioModel& m) {
    const auto& mods = m.arch.modules;
    std::uint64_t enumerated = 0; // classifiers of every rules = "all" module
    for (std::uint32_t u = 0; u < mods.size(); ++u) {
      const std::uint32_t cbits = m.arch.condition_bits(u);
      if (cbits > kMaxConditionBits) {
        d_.error(s_.modules[u].inputs.loc,
                 fmt::format("module '{}' has a {}-bit condition; at most {} bits are supported", mods[u].name, cbits,
                             kMaxConditionBits));
        continue;
      }
      if (mods[u].learner == LearnerKind::xcs) {
        xcs_bounds(mods[u], s_.modules[u]);
        continue;
      }
      const std::uint32_t capacity = mods[u].discovery().capacity;
      // A QLCS's covering gives a state one classifier per action: the list must hold one set.
      const std::uint64_t per_state = std::uint64_t{1} << mods[u].output_bits;
      if (mods[u].learner == LearnerKind::qlcs && capacity != 0 && capacity < per_state)
        d_.error(s_.modules[u].loc,
                 fmt::format("module '{}' has capacity = {}, fewer classifiers than its {} actions: covering "
                             "gives a state one classifier per action, so give capacity >= {} or 0 (no bound)",
                             mods[u].name, capacity, per_state, per_state));
      if (mods[u].cover) continue;
      const std::uint64_t rules = std::uint64_t{1} << (cbits + mods[u].output_bits);
      if (capacity != 0 && capacity < rules)
        d_.error(s_.modules[u].loc,
                 fmt::format("module '{}' keeps all {} rules (rules = \"all\") but capacity = {}: give "
                             "capacity >= {}, 0 (no bound), or rules = \"cover\"",
                             mods[u].name, rules, capacity, rules));
      enumerated += rules;
      if (rules > kMaxEnumeratedRules || enumerated > 2 * kMaxEnumeratedRules)
        d_.error(
            s_.modules[u].inputs.loc,
            fmt::format("module '{}' would enumerate {} classifiers ({}-bit condition, {}-bit action; about {} "
                        "MiB){}: at most {} a module and {} in all. Use fewer or narrower inputs, or rules = "
                        "\"cover\", which creates a condition's rules when it is first met",
                        mods[u].name, rules, cbits, mods[u].output_bits,
                        // a bucket brigade's classifier holds its conditions on the heap
                        rules *
                                (mods[u].learner == LearnerKind::bba ? sizeof(BbaClassifier) + sizeof(Condition)
                                                                     : sizeof(Classifier)) >>
                            20,
                        rules > kMaxEnumeratedRules ? "" : fmt::format(", {} with the modules before it", enumerated),
                        kMaxEnumeratedRules, 2 * kMaxEnumeratedRules));
    }
  }

  /// architecture.kind = "peer" (§7): two or more members that move the robot, share one action
  /// table and learn alike, for the Peer mediator to choose among.
  void peer_group(ScenarioModel& m) {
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
        if (!md.actions)
          d_.error(n.loc, fmt::format("peer '{}' must drive the robot: give it actions = [...]", n.value));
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

  /// The module that drives the robot by default: the one no other module reads.
  std::optional<std::uint32_t> root(const ScenarioModel& m) {
    std::vector<std::uint32_t> roots;
    for (std::uint32_t u = 0; u < m.arch.modules.size(); ++u)
      if (m.consumers(u).empty()) roots.push_back(u);
    if (roots.size() == 1) return roots.front();
    return std::nullopt;
  }

  // ---------------------------------------------------------------- sessions
  CostModel costs(const CostsSpec& c, ScenarioModel& m) {
    CostModel out;
    out.estop_cost = c.estop;
    for (const auto& p : c.terms) {
      PenaltyTerm t;
      t.name = p.name.empty() ? p.sensor.value : p.name;
      if (auto r = sensor(p.sensor)) t.sensor = *r;
      if (p.per_unit && !p.when && !p.cost) {
        t.kind = PenaltyTerm::Kind::per_unit;
        t.amount = p.per_unit->value;
      } else if (!p.per_unit && p.when && p.cost) {
        t.kind = PenaltyTerm::Kind::when_equal;
        t.amount = p.cost->value;
        if (p.when->value < 0 || p.when->value > 15)
          d_.error(p.when->loc,
                   fmt::format("costs.terms: when = {} can never be read (sensor values are 0..15)", p.when->value));
        t.value = static_cast<std::uint32_t>(std::clamp<std::int64_t>(p.when->value, 0, 15));
      } else {
        d_.error(p.loc,
                 "a cost term needs either per_unit = <cost per unit of the sensor value>, or both "
                 "when = <value> and cost = <cost>");
      }
      for (const auto& n : p.modules) {
        if (auto mi = m.module_index(n.value))
          t.modules.push_back(*mi);
        else
          no_module(n, "costs.terms");
      }
      out.terms.push_back(t);
    }
    estop_outweighs(c, out, m);
    return out;
  }

  /// Warns, once a [costs] table, when its E-stop costs less than one step into the dearest state
  /// the terms can price: an action into it costs more than crashing, whatever the discount, so a
  /// learner is taught to crash where those are its choices (docs/scenario-reference.md, "Cost
  /// scales"). The bound with the discount, step / (1 - gamma), would flag the thesis's scenarios
  /// (70 / 0.05 = 1400 > 1000 for approach_goal), which settle; it stays advice, in the reference.
  /// The dearest state: for each sensor the terms read, the value whose terms cost most.
  void estop_outweighs(const CostsSpec& c, const CostModel& model, ScenarioModel& m) {
    if (std::find(warned_costs_.begin(), warned_costs_.end(), &c) != warned_costs_.end()) return;
    warned_costs_.push_back(&c);
    double dearest = 0.0;
    std::string where;
    std::vector<std::string> seen;
    for (std::size_t i = 0; i < model.terms.size(); ++i) {
      const std::string& name = c.terms[i].sensor.value;
      if (std::find(seen.begin(), seen.end(), name) != seen.end()) continue;
      seen.push_back(name);
      double most = 0.0;
      std::uint32_t at = 0;
      const std::uint32_t top = (std::uint32_t{1} << width(model.terms[i].sensor)) - 1;
      for (std::uint32_t v = 0; v <= top; ++v) {
        double cost = 0.0;
        for (std::size_t k = i; k < model.terms.size(); ++k)
          if (c.terms[k].sensor.value == name)
            cost += model.terms[k].kind == PenaltyTerm::Kind::per_unit ? model.terms[k].amount * v
                : model.terms[k].value == v                            ? model.terms[k].amount
                                                                       : 0.0;
        if (cost > most) most = cost, at = v;
      }
      if (most <= 0.0) continue;
      dearest += most;
      where += fmt::format("{}{} = {} costs {:g}", where.empty() ? "" : ", ", name, at, most);
    }
    if (c.estop >= dearest || d_.included(c.loc)) return;
    d_.warning(c.loc,
               fmt::format("costs.estop = {:g} is below {:g}, the cost of one step into the dearest state ({}): "
                           "an action into it costs more than one that trips the E-stop, so where those are the "
                           "choices the learner is taught to crash; give estop more than {:g} (see \"Cost scales\" "
                           "in the reference)",
                           c.estop, dearest, where, dearest),
               m.warnings);
  }

  GoalTest goal(const Located<std::vector<GoalClauseSpec>>& spec) {
    GoalTest g;
    if (spec.value.empty()) d_.error(spec.loc, "goal.all must hold at least one condition");
    for (const auto& c : spec.value) {
      GoalClause clause;
      auto r = sensor(c.sensor);
      if (!r) continue;
      clause.sensor = *r;
      const std::int64_t top = (std::int64_t{1} << width(*r)) - 1;
      std::int64_t lo = 0;
      std::int64_t hi = top;
      if (c.equals) {
        if (c.at_least || c.at_most) d_.error(c.loc, "a goal condition takes equals, or at_least/at_most, not both");
        lo = hi = c.equals->value;
      }
      if (c.at_least) lo = c.at_least->value;
      if (c.at_most) hi = c.at_most->value;
      if (!c.equals && !c.at_least && !c.at_most)
        d_.error(c.loc, "a goal condition needs equals = <value>, or at_least / at_most");
      if (c.equals || c.at_least || c.at_most) {
        const std::string& name = c.sensor.value;
        if (lo > hi)
          d_.error(c.loc,
                   fmt::format("goal condition on '{}' can never hold: at_least {} is above at_most {}", name, lo, hi));
        else if (hi < 0 || lo > top)
          d_.error(c.loc, fmt::format("goal condition on '{}' can never hold: its values are 0..{}", name, top));
        else if (lo <= 0 && hi >= top)
          d_.error(c.loc,
                   fmt::format("goal condition on '{}' always holds: its values are 0..{}, and {}..{} takes them all",
                               name, top, lo, hi));
        else if (lo < 0 || hi > top)
          d_.error(c.loc,
                   fmt::format("goal condition on '{}' reaches past its values 0..{}: say {} = {}", name, top,
                               hi > top ? "at_most" : "at_least", hi > top ? top : 0));
      }
      clause.lo = static_cast<std::uint32_t>(std::clamp<std::int64_t>(lo, 0, top));
      clause.hi = static_cast<std::uint32_t>(std::clamp<std::int64_t>(hi, 0, top));
      g.clauses.push_back(clause);
    }
    return g;
  }

  /// One [[sessions]] entry (or [trials]): the plan's session, and what the learners do in it.
  void session(const SessionSpec& ss, const std::string& name, ScenarioModel& m) {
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
      if (!any)
        d_.error(ss.credit.loc, "credit = \"routed\" needs cost terms that name their modules (modules = [...])");
    }
    def.trials = static_cast<std::uint32_t>(ss.trials.value);
    def.starts = start_blocks(ss, def.trials, m);
    m.plan.sessions.push_back(std::move(def));
    m.learning.push_back(std::move(how));
  }

  /// The module whose actions move the robot: `drive`, or the one module no other reads;
  /// nullopt for the peers (drive = "peer").
  std::optional<std::uint32_t> driving_module(const SessionSpec& ss, const ScenarioModel& m) {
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
  [[nodiscard]] std::vector<bool> active_modules(std::optional<std::uint32_t> driver, const ScenarioModel& m) const {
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
  std::vector<bool> learners(const SessionSpec& ss, const std::vector<bool>& active, const ScenarioModel& m) {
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
  void delegation(const SessionSpec& ss, std::optional<std::uint32_t> driver, const std::vector<bool>& active,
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
            d_.error(n.loc,
                     fmt::format("delegates: module '{}' has no actions = [...] to move the robot with", n.value));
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
  std::vector<StartBlock> start_blocks(const SessionSpec& ss, std::uint32_t n, ScenarioModel& m) {
    std::vector<StartBlock> blocks;
    std::vector<int> owner(n + 1, -1);
    for (std::size_t i = 0; i < ss.starts.value.size(); ++i) {
      const auto& st = ss.starts.value[i];
      const auto [first, last] = st.trials.value;
      if (first < 1 || last < first || last > static_cast<std::int64_t>(n)) {
        d_.error(st.trials.loc,
                 fmt::format("trials [{}, {}] must satisfy 1 <= first <= last <= the session's trials ({})", first,
                             last, n));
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

  void sessions(ScenarioModel& m) {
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

  /// Every session's worst-case trial fits in [timing] trial_limit_s, so a trial that outlasts
  /// it is a stuck protocol, never a scenario's long but legitimate trial.
  void trial_duration(const ScenarioModel& m) {
    const auto& t = m.world.timing;
    const SimTime echoes = devices::longest_echoes(m.world.robot.groups);
    for (std::size_t i = 0; i < m.plan.sessions.size(); ++i) {
      const Session& session = m.plan.sessions[i];
      const std::uint32_t max_cycles = m.learning[i].max_cycles;
      const double worst = devices::worst_case_trial_seconds(t, m.world.robot.groups.size(), echoes, max_cycles);
      if (worst <= t.trial_limit.seconds()) continue;
      d_.error(s_.has_trials ? s_.implicit.loc : s_.sessions[i].loc,
               fmt::format("session '{}': a trial of up to {} cycles can last {:.4g} s of simulated time (every cycle "
                           "at its longest{}, the hold stretched by a stall counter rising every cycle), more than "
                           "[timing] trial_limit_s = {:g}: lower max_cycles, hold_s or stall_factor, or raise "
                           "trial_limit_s (at most 1e6)",
                           session.name, max_cycles, worst, t.faults.enabled() ? ", retransmissions included" : "",
                           t.trial_limit.seconds()));
    }
  }

  // ---------------------------------------------------------------- labels and the expert
  bool condition_fits(const Located<std::string>& text, std::uint8_t bits, bool allow_hash) {
    auto c = Condition::parse(text.value);
    const bool chars_ok = c && (allow_hash || text.value.find('#') == std::string::npos);
    if (!chars_ok || c->length != bits) {
      d_.error(text.loc,
               fmt::format("condition \"{}\" must be {} characters of {}", text.value, bits,
                           allow_hash ? "0, 1 or #" : "0 or 1"));
      return false;
    }
    return true;
  }

  void labels(ScenarioModel& m) {
    for (std::uint32_t u = 0; u < s_.modules.size(); ++u) {
      const ModuleSpec& ms = s_.modules[u];
      ModuleInfo& info = m.info[u];
      info.condition_template = ms.condition_template;
      // Every {placeholder} must name an input.
      std::size_t pos = 0;
      while ((pos = info.condition_template.find('{', pos)) != std::string::npos) {
        const auto end = info.condition_template.find('}', pos);
        const std::string name =
            info.condition_template.substr(pos + 1, end == std::string::npos ? std::string::npos : end - pos - 1);
        if (end == std::string::npos ||
            std::find(info.input_names.begin(), info.input_names.end(), name) == info.input_names.end()) {
          d_.error(ms.loc,
                   fmt::format("labels.condition: {{{}}} is not one of the inputs of module '{}'", name,
                               m.arch.modules[u].name));
          break;
        }
        pos = end;
      }
      for (const auto& [key, text] : ms.condition_labels)
        if (condition_fits(key, m.arch.condition_bits(u), false))
          info.condition_labels[Condition::parse(key.value)->bits] = text;
    }
  }

  /// [expert]: with [learner], a scripted policy over its condition; with [[modules]], what
  /// the final session's driver should do in each raw sensor state (the aliasing probe's reference).
  void expert(ScenarioModel& m) {
    if (s_.expert.empty()) return;
    if (!s_.single_learner) {
      if (m.plan.sessions.empty()) return; // no trials: an error reported where they are read
      const Session& last = m.plan.sessions.back();
      if (!last.driver) {
        d_.error(s_.expert.front().condition.loc,
                 "[expert] with [[modules]] describes the final session's driver, "
                 "and that session has none");
        return;
      }
      m.expert_module = *last.driver;
    }
    const std::uint32_t u = m.expert_module;
    const ModuleDef& md = m.arch.modules[u];
    const std::uint32_t raw = raw_bits(m.arch, u);
    if (raw > kMaxConditionBits) {
      d_.error(s_.expert.front().condition.loc,
               fmt::format("[expert] would need conditions over {} raw sensor bits of module '{}'; at most {} can be "
                           "written",
                           raw, md.name, kMaxConditionBits));
      return;
    }
    for (const auto& r : s_.expert) {
      if (!condition_fits(r.condition, static_cast<std::uint8_t>(raw), true)) continue;
      ExpertRule rule{*Condition::parse(r.condition.value), {}};
      const std::uint32_t count = 1U << md.output_bits;
      for (std::uint32_t a = 0; a < count; ++a)
        if (md.actions && label_matches(r.action.value, md.actions->label(a))) rule.actions.push_back(a);
      if (rule.actions.empty()) {
        d_.error(r.action.loc,
                 !md.actions ? fmt::format("module '{}' has no actions for [expert] to name", md.name)
                             : fmt::format("expert action \"{}\" matches no action label (labels read like "
                                           "\"{}\"; * matches any text)",
                                           r.action.value, md.actions->label(0)));
        continue;
      }
      m.expert.push_back(std::move(rule));
    }
  }

  /// The raw sensor bits behind module u's condition: its sensors, and those of the modules it reads.
  static std::uint32_t raw_bits(const Architecture& a, std::uint32_t u) {
    std::uint32_t bits = 0;
    for (const auto& in : a.modules[u].inputs)
      bits += in.from_module ? raw_bits(a, in.module) : a.width(a.modules[u], in);
    return bits;
  }

  /// A label pattern: `*` matches any run of characters, everything else itself.
  static bool label_matches(std::string_view pattern, std::string_view label) {
    const auto star = pattern.find('*');
    if (star == std::string_view::npos) return pattern == label;
    if (label.substr(0, star) != pattern.substr(0, star)) return false;
    const std::string_view rest = pattern.substr(star + 1);
    for (std::size_t from = star; from <= label.size(); ++from)
      if (label_matches(rest, label.substr(from))) return true;
    return false;
  }

  const ScenarioSpec& s_;
  std::vector<Diagnostic>& out_;
  Diags d_;
  std::vector<Diagnostic> own_warnings_; ///< the robots' own scenarios' (own_model)
  std::uint8_t range_bits_ = 3;
  std::vector<const CostsSpec*> warned_costs_; ///< the [costs] tables estop_outweighs has looked at
  ActionCodec tables_;                         ///< both declared tables, whichever modules use them
};

} // namespace

std::optional<SensorRef> resolve_sensor(const devices::RobotDef& robot, std::string_view name) {
  const auto dot = name.rfind('.');
  if (dot == std::string_view::npos) return std::nullopt;
  const auto kind = kind_of(name.substr(dot + 1));
  if (!kind) return std::nullopt;
  for (std::size_t i = 0; i < robot.groups.size(); ++i)
    if (robot.groups[i].name == name.substr(0, dot)) return SensorRef{static_cast<std::uint8_t>(i), *kind};
  return std::nullopt;
}

Result<ScenarioModel> compile_scenario(const ScenarioSpec& spec) {
  Result<ScenarioModel> r;
  Compiler c(spec, r.errors);
  ScenarioModel m = c.run();
  if (r.errors.empty()) r.value = std::move(m);
  return r;
}

std::uint64_t ScenarioModel::member_seed(std::size_t i) const {
  if (i < robots.size() && robots[i].seed) return *robots[i].seed;
  return i == 0 ? seed : stream_seed(seed, "robot." + robots[i].name);
}

std::optional<std::uint32_t> ScenarioModel::module_index(std::string_view n) const {
  for (std::uint32_t i = 0; i < arch.modules.size(); ++i)
    if (arch.modules[i].name == n) return i;
  return std::nullopt;
}

std::vector<std::uint32_t> ScenarioModel::consumers(std::uint32_t m) const {
  std::vector<std::uint32_t> out;
  for (std::uint32_t u = 0; u < arch.modules.size(); ++u)
    for (const auto& in : arch.modules[u].inputs)
      if (in.from_module && in.module == m) {
        out.push_back(u);
        break;
      }
  return out;
}

std::uint32_t ScenarioModel::field(std::uint32_t m, std::uint32_t state, std::size_t i) const {
  return arch.field(m, state, i);
}

std::string ScenarioModel::condition_reading(std::uint32_t m, std::uint32_t state) const {
  const ModuleDef& md = arch.modules[m];
  const ModuleInfo& mi = info[m];
  auto value_text = [&](std::size_t i) {
    const std::uint32_t v = field(m, state, i);
    return md.inputs[i].from_module ? bit_string(v, arch.width(md, md.inputs[i])) : std::to_string(v);
  };
  if (auto it = mi.condition_labels.find(state); it != mi.condition_labels.end()) return it->second;
  std::string cond;
  if (!mi.condition_template.empty()) {
    cond = mi.condition_template;
    for (std::size_t i = 0; i < mi.input_names.size(); ++i) {
      const std::string key = "{" + mi.input_names[i] + "}";
      const std::string value = value_text(i);
      for (auto p = cond.find(key); p != std::string::npos; p = cond.find(key, p)) cond.replace(p, key.size(), value);
    }
    return cond;
  }
  for (std::size_t i = 0; i < mi.input_names.size(); ++i)
    cond += fmt::format("{}{} {} {}", i == 0 ? "" : " and ", mi.input_names[i], md.inputs[i].from_module ? "says" : "=",
                        value_text(i));
  return cond;
}

std::string ScenarioModel::action_reading(std::uint32_t m, std::uint32_t action) const {
  const ModuleDef& md = arch.modules[m];
  return md.actions ? md.actions->label(action) : "output " + bit_string(action, md.output_bits);
}

std::string ScenarioModel::interpretation(std::uint32_t m, std::uint32_t state, std::uint32_t action) const {
  return fmt::format("If {}, {}", condition_reading(m, state), action_reading(m, action));
}

} // namespace dqlcs::dsl
