// Parse step: TOML text -> ScenarioSpec. Checks syntax, types, ranges and unknown keys; names and
// cross-references are the compile step's (compile.cpp). Each section is read in a room of its
// own (scenario_devices, scenario_learners, scenario_sessions; the document itself, its includes
// and overrides, in scenario_document); read_document walks them in order.
#include "scenario_sections.hpp"

#include "dqlcs/dsl/text_file.hpp"
#include <filesystem>
#include <fmt/ranges.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace dqlcs::dsl {

std::string Diagnostic::to_string() const {
  const std::string from = included_from.empty() ? "" : " (included from " + included_from + ")";
  const char* kind = warning ? "warning" : "error";
  if (loc.line == 0) return fmt::format("{}: {}: {}{}", file, kind, message, from);
  return fmt::format("{}:{}:{}: {}: {}{}", file, loc.line, loc.column, kind, message, from);
}

namespace {

template <class F>
void section(TableReader& top, std::string_view key, bool required, F&& f) {
  if (const toml::table* t = top.table(key, required)) {
    TableReader r(*t, top.name(key), top.diags());
    f(r);
  }
}

} // namespace

using namespace sections;

// Every section of a scenario's document into `s`; `prefix` names its top level in messages
// ("robots.b" for a robot's own scenario).
void read_document(const toml::table& doc, ScenarioSpec& s, Diags& d, const std::string& prefix) {
  TableReader top(doc, prefix, d);
  section(top, "scenario", true, [&](TableReader& r) {
    if (auto v = r.string("name", true)) s.name = *v;
    if (auto v = r.string("description")) s.description = v->value;
    std::int64_t seed = 1;
    if (r.integer_into("seed", seed, 0, std::numeric_limits<std::int64_t>::max()))
      s.seed = static_cast<std::uint64_t>(seed);
  });
  section(top, "world", true, [&](TableReader& r) { read_world(r, s); });
  section(top, "robot", true, [&](TableReader& r) { read_robot(r, s); });
  section(top, "timing", false, [&](TableReader& r) { read_timing(r, s.timing); });
  section(top, "actions", true, [&](TableReader& r) {
    s.rotation = read_action_table(r, "rotation");
    s.translation = read_action_table(r, "translation");
  });
  if (top.has("learner") && top.has("modules"))
    d.error(loc_of(*top.node("modules")), "a scenario has either one [learner] or [[modules]], not both");
  section(top, "learner", false, [&](TableReader& r) {
    s.single_learner = true;
    s.modules_loc = r.loc();
    s.modules.emplace_back();
    read_module(r, s.modules.back(), false);
  });
  if (const toml::node* n = top.node("modules")) s.modules_loc = loc_of(*n);
  top.each_table("modules", [&](const toml::table& t, const std::string& p) {
    TableReader r(t, p, d);
    s.modules.emplace_back();
    read_module(r, s.modules.back(), true);
  });
  if (!top.has("learner") && !top.has("modules"))
    d.error(top.loc(), "missing [learner] (or [[modules]]): what learns?");
  section(top, "architecture", false, [&](TableReader& r) { read_architecture(r, s); });
  section(top, "costs", false, [&](TableReader& r) { s.costs = read_costs(r); });
  section(top, "goal", false, [&](TableReader& r) { s.goal = read_goal(r); });
  if (top.has("trials") && top.has("sessions"))
    d.error(loc_of(*top.node("sessions")), "a scenario has either [trials] (one session) or [[sessions]], not both");
  section(top, "trials", false, [&](TableReader& r) {
    s.has_trials = true;
    s.trials_loc = r.loc();
    s.implicit.loc = r.loc();
    read_trial_count(r, "count", s.implicit.trials);
    read_max_cycles(r, s.implicit.max_cycles);
    read_starts(r, s.implicit.starts);
  });
  if (const toml::node* n = top.node("sessions")) s.sessions_loc = loc_of(*n);
  top.each_table("sessions", [&](const toml::table& t, const std::string& p) {
    TableReader r(t, p, d);
    s.sessions.emplace_back();
    read_session(r, s.sessions.back());
  });
  if (!top.has("trials") && !top.has("sessions"))
    d.error(top.loc(), "missing [trials] (or [[sessions]]): how many trials?");
  section(top, "labels", false, [&](TableReader& r) {
    if (!s.single_learner) {
      d.error(r.loc(), "[labels] goes with [learner]; a module of [[modules]] has its own labels table");
      return;
    }
    read_labels(r, s.modules.front());
  });
  section(top, "expert", false, [&](TableReader& r) { read_expert(r, s); });
  read_robots(top, s);
  section(top, "sharing", false, [&](TableReader& r) {
    s.sharing_loc = r.loc();
    read_sharing(r, s.sharing);
    s.unlike_modules = r.choice("unlike_modules", {"refuse", "ignore"});
  });
  section(top, "group", false, [&](TableReader& r) {
    if (auto v = r.choice("arena", {"shared", "separate"})) s.arena = *v;
  });
  section(top, "measure", false, [&](TableReader& r) {
    if (auto v = r.string("robot", true)) s.measured = *v;
  });
  section(top, "bus", false, [&](TableReader& r) {
    s.bus_loc = r.loc();
    read_bus(r, s.bus);
  });
}

Result<ScenarioSpec> parse_scenario(std::string_view text, const std::string& file,
                                    const std::vector<Override>& overrides) {
  Result<ScenarioSpec> result;
  std::vector<IncludedFile> includes;
  auto parsed = build_document(text, file, overrides, includes, result.errors);
  if (!parsed) return result;
  const toml::table& doc = *parsed;
  ScenarioSpec s;
  s.file = file;
  s.source = std::string(text);
  s.overrides = overrides;
  {
    std::ostringstream toml_text;
    toml_text << "# " << file << ", includes merged and overrides applied (dqlcs check --print)\n" << doc << '\n';
    s.effective = toml_text.str();
  }
  s.includes = includes;
  Diags d(file, result.errors, &s.includes);
  read_document(doc, s, d, "");
  // A robot with tables of its own: the scenario as it sees it, read from a fresh document (a
  // copy of a toml++ node loses its source), with the errors the scenario's reading did not say.
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    if (s.robots[i].own_keys.empty()) continue;
    std::vector<Diagnostic> own_errors;
    std::vector<IncludedFile> again;
    auto own_doc = build_document(text, file, overrides, again, own_errors);
    if (!own_doc) { // it built once; an included file changed meanwhile
      add_unsaid(result.errors, std::move(own_errors));
      continue;
    }
    auto own = std::make_shared<ScenarioSpec>();
    own->file = file;
    own->source = s.source;
    own->overrides = overrides;
    own->effective = s.effective;
    own->includes = s.includes;
    Diags od(file, own_errors, &s.includes);
    own_document(*own_doc, i, od);
    const std::string& name = s.robots[i].name.value;
    read_document(*own_doc, *own, od, name.empty() ? fmt::format("robots[{}]", i + 1) : "robots." + name);
    add_unsaid(result.errors, std::move(own_errors));
    s.robots[i].own = std::move(own);
  }
  // Read to the end: with key or type errors the spec is still there, so that the compile step
  // can report its errors too (ok() stays false).
  result.value = std::move(s);
  return result;
}

Result<ScenarioModel> load_scenario(std::string_view text, const std::string& file,
                                    const std::vector<Override>& overrides) {
  auto spec = parse_scenario(text, file, overrides);
  if (spec.ok()) return compile_scenario(*spec.value);
  Result<ScenarioModel> r{std::nullopt, std::move(spec.errors)};
  if (!spec.value) return r; // a syntax or include error: there is no document to read further
  // Every error at once: the compile step's too, but none on a line that already has an error
  // and none without a place (a value that could not be read would only be reported again, as
  // missing or wrong, at its key or nowhere).
  auto compiled = compile_scenario(*spec.value);
  const std::size_t read_errors = r.errors.size();
  for (auto& e : compiled.errors) {
    const bool echo = e.loc.line == 0 ||
        std::any_of(r.errors.begin(), r.errors.begin() + static_cast<std::ptrdiff_t>(read_errors),
                    [&](const Diagnostic& p) { return p.file == e.file && p.loc.line == e.loc.line; });
    if (!echo && !e.warning) r.errors.push_back(std::move(e));
  }
  return r;
}

Result<ScenarioModel> load_scenario_file(const std::string& path, const std::vector<Override>& overrides) {
  std::string error;
  const auto text = read_text_file(path, kMaxScenarioBytes, error);
  if (!text) return Result<ScenarioModel>{std::nullopt, {Diagnostic::of_file(path, "the scenario file " + error)}};
  return load_scenario(*text, path, overrides);
}

} // namespace dqlcs::dsl
