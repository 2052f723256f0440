// Compile step: ScenarioSpec -> ScenarioModel. Resolves sensor names and action labels, checks
// sizes (action tables fill their bits, conditions fit), trial coverage and consistency.
#include "reader.hpp"

#include <algorithm>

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

class Compiler {
public:
  Compiler(const ScenarioSpec& s, std::vector<Diagnostic>& out) : s_(s), d_(s.file, out) {}

  ScenarioModel run() {
    ScenarioModel m;
    m.file = s_.file;
    m.name = s_.name.value;
    m.description = s_.description;
    m.seed = s_.seed;
    m.world.map = s_.map;
    m.world.robot = s_.robot;
    m.world.timing = s_.timing;
    m.world.seed = s_.seed;
    m.qlcs = s_.qlcs;
    m.module = s_.module.value.empty() ? std::string("qlcs") : s_.module.value;
    m.cover = s_.rules.value == "cover";
    check_world();
    check_groups();
    m.task.inputs = inputs(m.input_names);
    m.task.actions = actions();
    m.task.costs = costs();
    m.task.goal = goal();
    m.task.max_cycles = s_.max_cycles;
    starts(m);
    labels(m);
    expert(m);
    return m;
  }

private:
  void check_world() {
    std::vector<std::string> names;
    for (const auto& b : s_.map.beacons) names.push_back(b.name);
    std::sort(names.begin(), names.end());
    if (auto it = std::adjacent_find(names.begin(), names.end()); it != names.end())
      d_.error(s_.name.loc, fmt::format("two beacons are named '{}'", *it));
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
        d_.error(at, fmt::format("sensor group '{}': every group must use the same sonar range_bits (the host "
                                 "decodes one resolution)", gs[i].name));
    }
  }

  std::optional<SensorRef> sensor(const Located<std::string>& name) {
    auto r = resolve_sensor(s_.robot, name.value);
    if (!r)
      d_.error(name.loc, fmt::format("unknown sensor '{}': write <group>.<range|goal1|goal2|obstacle> with a group "
                                     "of robot.groups ({})", name.value, group_names(s_.robot)));
    return r;
  }

  std::uint32_t width(SensorRef r) const {
    return r.kind == SensorKind::range ? s_.robot.groups.front().sonar.range_bits : 1U;
  }

  InputMap inputs(std::vector<std::string>& names) {
    InputMap map;
    map.range_bits = s_.robot.groups.empty() ? 3 : s_.robot.groups.front().sonar.range_bits;
    if (s_.inputs.value.empty()) d_.error(s_.inputs.loc, "learner.inputs must name at least one sensor");
    for (const auto& n : s_.inputs.value)
      if (auto r = sensor(n)) {
        if (std::find(map.sensors.begin(), map.sensors.end(), *r) != map.sensors.end())
          d_.error(n.loc, fmt::format("sensor '{}' appears twice in learner.inputs", n.value));
        map.sensors.push_back(*r);
        names.push_back(n.value);
      }
    if (map.bits() > kMaxConditionBits)
      d_.error(s_.inputs.loc, fmt::format("learner.inputs make a {}-bit condition; at most {} bits are supported",
                                          map.bits(), kMaxConditionBits));
    condition_bits_ = map.bits();
    return map;
  }

  std::optional<ActionTable> table(const std::optional<Located<std::vector<ActionSpec>>>& spec, Axis axis,
                                   std::string_view key) {
    if (!spec) return std::nullopt;
    ActionTable t;
    t.axis = axis;
    const std::size_t n = spec->value.size();
    if (n < 2 || (n & (n - 1)) != 0)
      d_.error(spec->loc, fmt::format("actions.{} has {} entries: an action table must have a power of two entries "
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
        d_.error(a.command.loc, fmt::format("actions.{}: command must be \"{}\" or \"{}\", not \"{}\"", key, plus, minus,
                                            a.command.value));
      const auto& v = a.velocity.value;
      bool hex_ok = v.size() == 4;
      std::uint16_t value = 0;
      for (const char c : v) {
        const auto nib = hex_value(c);
        if (!nib) hex_ok = false;
        else value = static_cast<std::uint16_t>((value << 4) | *nib);
      }
      if (!hex_ok)
        d_.error(a.velocity.loc, fmt::format("actions.{}: velocity must be four upper-case hex digits as in "
                                             "\"TV 00E6\", not \"{}\"", key, v));
      e.command.velocity = value;
      for (const auto& other : t.entries)
        if (other.label == e.label) d_.error(a.label.loc, fmt::format("actions.{}: label '{}' appears twice", key, e.label));
      t.entries.push_back(e);
    }
    return t;
  }

  ActionCodec actions() {
    ActionCodec codec;
    bool rot = false;
    bool trans = false;
    for (const auto& name : s_.action_tables.value) {
      if (name.value == "rotation" && !rot && !trans) {
        rot = true;
        if (!s_.rotation) d_.error(name.loc, "learner.actions names \"rotation\" but there is no actions.rotation table");
      } else if (name.value == "translation" && !trans) {
        trans = true;
        if (!s_.translation)
          d_.error(name.loc, "learner.actions names \"translation\" but there is no actions.translation table");
      } else {
        d_.error(name.loc, fmt::format("learner.actions must be [\"rotation\"], [\"translation\"] or [\"rotation\", "
                                       "\"translation\"] (rotation bits first, §6.1); \"{}\" does not fit",
                                       name.value));
      }
    }
    if (s_.action_tables.value.empty()) d_.error(s_.action_tables.loc, "learner.actions must name an action table");
    if (rot) codec.rotation = table(s_.rotation, Axis::rotation, "rotation");
    if (trans) codec.translation = table(s_.translation, Axis::translation, "translation");
    if (codec.bits() > kMaxActionBits)
      d_.error(s_.action_tables.loc, fmt::format("the action string would be {} bits; at most {}", codec.bits(), kMaxActionBits));
    codec_ = codec;
    return codec;
  }

  CostModel costs() {
    CostModel c;
    c.estop_cost = s_.estop_cost;
    for (const auto& p : s_.penalties) {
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
          d_.error(p.when->loc, fmt::format("costs.terms: when = {} can never be read (sensor values are 0..15)", p.when->value));
        t.value = static_cast<std::uint32_t>(std::clamp<std::int64_t>(p.when->value, 0, 15));
      } else {
        d_.error(p.loc, "a cost term needs either per_unit = <cost per unit of the sensor value>, or both "
                        "when = <value> and cost = <cost>");
      }
      c.terms.push_back(t);
    }
    return c;
  }

  GoalTest goal() {
    GoalTest g;
    if (s_.goal.value.empty()) d_.error(s_.goal.loc, "goal.all must hold at least one condition");
    for (const auto& c : s_.goal.value) {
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
      if (lo < 0 || hi > top || lo > hi)
        d_.error(c.loc, fmt::format("goal condition on '{}' can never hold: its values are 0..{}", c.sensor.value, top));
      clause.lo = static_cast<std::uint32_t>(std::clamp<std::int64_t>(lo, 0, top));
      clause.hi = static_cast<std::uint32_t>(std::clamp<std::int64_t>(hi, 0, top));
      g.clauses.push_back(clause);
    }
    return g;
  }

  void starts(ScenarioModel& m) {
    const auto n = static_cast<std::uint32_t>(s_.trials.value);
    m.plan.trials = n;
    std::vector<int> owner(n + 1, -1);
    for (std::size_t i = 0; i < s_.starts.value.size(); ++i) {
      const auto& st = s_.starts.value[i];
      const auto [first, last] = st.trials.value;
      if (first < 1 || last < first || last > static_cast<std::int64_t>(n)) {
        d_.error(st.trials.loc, fmt::format("trials [{}, {}] must satisfy 1 <= first <= last <= trials.count ({})",
                                            first, last, n));
        continue;
      }
      for (auto t = first; t <= last; ++t) {
        if (owner[t] >= 0) {
          d_.error(st.trials.loc, fmt::format("trial {} already starts from trials.starts[{}]", t, owner[t] + 1));
          break;
        }
        owner[t] = static_cast<int>(i);
      }
      m.world.starts.push_back(st.pose);
      m.plan.starts.push_back(StartBlock{static_cast<std::uint32_t>(first), static_cast<std::uint32_t>(last),
                                         static_cast<std::uint32_t>(i)});
    }
    for (std::uint32_t t = 1; t <= n; ++t)
      if (owner[t] < 0) {
        d_.error(s_.starts.loc, fmt::format("trial {} has no start pose: trials.starts must cover trials 1..{}", t, n));
        break;
      }
  }

  bool condition_fits(const Located<std::string>& text, bool allow_hash) {
    auto c = Condition::parse(text.value);
    const bool chars_ok = c && (allow_hash || text.value.find('#') == std::string::npos);
    if (!chars_ok || c->length != condition_bits_) {
      d_.error(text.loc, fmt::format("condition \"{}\" must be {} characters of {}", text.value, condition_bits_,
                                     allow_hash ? "0, 1 or #" : "0 or 1"));
      return false;
    }
    return true;
  }

  void labels(ScenarioModel& m) {
    m.condition_template = s_.condition_template;
    // Every {placeholder} must name an input sensor.
    std::size_t pos = 0;
    while ((pos = m.condition_template.find('{', pos)) != std::string::npos) {
      const auto end = m.condition_template.find('}', pos);
      const std::string name = m.condition_template.substr(pos + 1, end == std::string::npos ? std::string::npos : end - pos - 1);
      if (end == std::string::npos || std::find(m.input_names.begin(), m.input_names.end(), name) == m.input_names.end()) {
        d_.error(s_.name.loc, fmt::format("labels.condition: {{{}}} is not one of learner.inputs", name));
        break;
      }
      pos = end;
    }
    for (const auto& [key, text] : s_.condition_labels)
      if (condition_fits(key, false)) m.condition_labels[Condition::parse(key.value)->bits] = text;
  }

  void expert(ScenarioModel& m) {
    for (const auto& r : s_.expert) {
      if (!condition_fits(r.condition, true)) continue;
      std::optional<std::uint32_t> action;
      const std::uint32_t count = 1U << codec_.bits();
      for (std::uint32_t a = 0; a < count && !action; ++a)
        if (codec_.label(a) == r.action.value) action = a;
      if (!action) {
        d_.error(r.action.loc, fmt::format("expert action \"{}\" is not an action label (labels read like \"{}\")",
                                           r.action.value, codec_.label(0)));
        continue;
      }
      m.expert.emplace_back(*Condition::parse(r.condition.value), *action);
    }
  }

  const ScenarioSpec& s_;
  Diags d_;
  std::uint8_t condition_bits_ = 0;
  ActionCodec codec_;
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

std::string ScenarioModel::interpretation(std::uint32_t state, std::uint32_t action) const {
  std::string cond;
  if (auto it = condition_labels.find(state); it != condition_labels.end()) {
    cond = it->second;
  } else if (!condition_template.empty()) {
    cond = condition_template;
    for (std::size_t i = 0; i < input_names.size(); ++i) {
      const std::string key = "{" + input_names[i] + "}";
      const std::string value = std::to_string(task.inputs.field(state, i));
      for (auto p = cond.find(key); p != std::string::npos; p = cond.find(key, p)) cond.replace(p, key.size(), value);
    }
  } else {
    for (std::size_t i = 0; i < input_names.size(); ++i)
      cond += fmt::format("{}{} = {}", i == 0 ? "" : " and ", input_names[i], task.inputs.field(state, i));
  }
  return fmt::format("If {}, {}", cond, task.actions.label(action));
}

} // namespace dqlcs::dsl
