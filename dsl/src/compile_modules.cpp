// The compile step's modules and learners: sensors and action tables, each module's condition
// and codec, the module graph, the rule bounds, condition labels and expert rules.
#include "compiler.hpp"

#include "dqlcs/core/sensor_packet.hpp"
#include "dqlcs/devices/protocol.hpp"
#include "dqlcs/devices/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dqlcs::dsl::compiling {

namespace {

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

} // namespace

/// `also`: other names that may stand where the sensor does (a module input's modules).
std::optional<SensorRef> Compiler::sensor(const Located<std::string>& name, std::vector<std::string> also) {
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
void Compiler::no_module(const Located<std::string>& name, std::string_view where) {
  std::vector<std::string> names;
  for (const auto& ms : s_.modules) names.push_back(ms.name.value);
  d_.error(name.loc, fmt::format("{}: no module is named '{}'{}", where, name.value, did_you_mean(name.value, names)));
}

// ---------------------------------------------------------------- action tables
std::optional<ActionTable> Compiler::table(const std::optional<Located<std::vector<ActionSpec>>>& spec, Axis axis,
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

std::optional<ActionCodec> Compiler::codec(const Located<std::vector<Located<std::string>>>& names,
                                           const std::string& where) {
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
void Compiler::modules(ScenarioModel& m) {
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
                   fmt::format("module '{}' has learner = \"{}\": {} (a key of learner = \"{}\") is not read", def.name,
                               kind, key.value, owner),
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
    if (ms.inputs.value.empty()) d_.error(ms.inputs.loc, fmt::format("module '{}' needs at least one input", def.name));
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
void Compiler::graph(ScenarioModel& m) {
  if (!acyclic(m)) return;
  rule_bounds(m);
  peer_group(m);
}

/// Whether the module graph has no cycle: a depth-first search with colours, reporting at the
/// module whose inputs close the loop.
bool Compiler::acyclic(const ScenarioModel& m) {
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
void Compiler::xcs_bounds(const ModuleDef& d, const ModuleSpec& ms) {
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

void Compiler::rule_bounds(const ScenarioModel& m) {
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

/// The module that drives the robot by default: the one no other module reads.
std::optional<std::uint32_t> Compiler::root(const ScenarioModel& m) {
  std::vector<std::uint32_t> roots;
  for (std::uint32_t u = 0; u < m.arch.modules.size(); ++u)
    if (m.consumers(u).empty()) roots.push_back(u);
  if (roots.size() == 1) return roots.front();
  return std::nullopt;
}

// ---------------------------------------------------------------- labels and the expert
bool Compiler::condition_fits(const Located<std::string>& text, std::uint8_t bits, bool allow_hash) {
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

void Compiler::labels(ScenarioModel& m) {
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
void Compiler::expert(ScenarioModel& m) {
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
std::uint32_t Compiler::raw_bits(const Architecture& a, std::uint32_t u) {
  std::uint32_t bits = 0;
  for (const auto& in : a.modules[u].inputs)
    bits += in.from_module ? raw_bits(a, in.module) : a.width(a.modules[u], in);
  return bits;
}

/// A label pattern: `*` matches any run of characters, everything else itself.
bool Compiler::label_matches(std::string_view pattern, std::string_view label) {
  const auto star = pattern.find('*');
  if (star == std::string_view::npos) return pattern == label;
  if (label.substr(0, star) != pattern.substr(0, star)) return false;
  const std::string_view rest = pattern.substr(star + 1);
  for (std::size_t from = star; from <= label.size(); ++from)
    if (label_matches(rest, label.substr(from))) return true;
  return false;
}

} // namespace dqlcs::dsl::compiling
