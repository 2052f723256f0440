#pragma once
// Strict reading of toml++ tables: typed look-ups with locations, range checks, and every key
// that was not asked for reported as an unknown key at its own location.
#include "dqlcs/dsl/scenario.hpp"
#include "dqlcs/dsl/suggest.hpp"

#include <toml++/toml.h>

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace dqlcs::dsl {

/// The source a `--set KEY=VALUE` override gives what it puts in the document: no file, and the
/// override's 1-based index in the place of a path (as "\x01--set 3"), so that loc_of turns it
/// back into SourceLoc::override_index. No file can be named so: a path holds no \x01.
inline constexpr std::string_view kOverrideSource = "\x01--set ";
inline toml::source_region override_source(std::uint32_t index) {
  return {{1, 1}, {1, 1}, std::make_shared<const std::string>(fmt::format("{}{}", kOverrideSource, index))};
}
inline SourceLoc loc_of(const toml::source_region& r) {
  if (r.path && r.path->starts_with(kOverrideSource)) {
    SourceLoc loc;
    std::from_chars(r.path->data() + kOverrideSource.size(), r.path->data() + r.path->size(), loc.override_index);
    return loc;
  }
  return {r.begin.line, r.begin.column, r.path};
}
inline SourceLoc loc_of(const toml::node& n) { return loc_of(n.source()); }

/// The TOML document of `text`; a syntax error goes to `errors`, located, and nothing is returned.
inline std::optional<toml::table> parse_toml(std::string_view text, const std::string& file,
                                             std::vector<Diagnostic>& errors) {
  try {
    return toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    errors.push_back(Diagnostic{file, loc_of(e.source()), std::string(e.description())});
    return std::nullopt;
  }
}

/// "a.toml:1:11, included from b.toml:2:11": where `file` was included, and so on up the chain.
inline std::string include_chain(const std::vector<IncludedFile>& includes, const std::string& file) {
  std::string chain;
  std::string at = file;
  for (std::size_t guard = 0; guard <= includes.size(); ++guard) {
    const auto it = std::find_if(includes.begin(), includes.end(), [&](const IncludedFile& f) { return f.path == at; });
    if (it == includes.end()) break;
    chain += fmt::format("{}{}:{}:{}", chain.empty() ? "" : ", included from ", it->from, it->at.line, it->at.column);
    at = it->from;
  }
  return chain;
}

/// Appends to `to` each diagnostic of `from` that `to` did not hold already: one of the same kind
/// (error or warning) at the same place, or, without a place, in the same words from the same
/// override. A robot's own scenario (RobotSpec::own) is read and compiled again, and would
/// otherwise repeat what the scenario's reading and compile said.
inline void add_unsaid(std::vector<Diagnostic>& to, std::vector<Diagnostic> from) {
  const std::size_t had = to.size();
  for (auto& e : from) {
    const auto said = [&](const Diagnostic& p) {
      return p.file == e.file && p.warning == e.warning &&
          (e.loc.line == 0 ? p.message == e.message && p.loc.override_index == e.loc.override_index
                           : p.loc.line == e.loc.line && p.loc.column == e.loc.column);
    };
    if (std::none_of(to.begin(), to.begin() + static_cast<std::ptrdiff_t>(had), said)) to.push_back(std::move(e));
  }
}

/// What one key of a table takes, as a reading asks for it: the kinds of value (number, integer,
/// string, boolean, pair, table, tables, strings, array, labels; none: read by hand, any value)
/// and the bounds and choices it is checked against.
struct KeyShape {
  std::set<std::string> kinds;
  std::string minimum, maximum; ///< as JSON numbers; empty: unbounded
  bool exclusive_minimum = false;
  std::vector<std::string> choices;
};

/// The key table of a reading: each table the reader visits, by its place in the document
/// ("" the top level, "/world/beacons[]" an entry of an array of tables), and each key it asks
/// of it. scenario_json_schema (schema.cpp) reads a probe document with one and writes the
/// JSON Schema from it, so that the schema is what the reader checks. Null in any other reading.
class KeyRecorder {
public:
  void root(const toml::table& t) {
    places_.clear();
    places_[&t] = "";
  }
  [[nodiscard]] std::string place(const toml::table& t) const {
    const auto it = places_.find(&t);
    return it == places_.end() ? std::string("?") : it->second; // "?": a table no reader reached by key
  }
  /// `t` is the table `key` of `parent` (or, with `item`, an entry of its array of tables).
  void child(const toml::table& parent, std::string_view key, const toml::table& t, bool item) {
    places_[&t] = place(parent) + "/" + std::string(key) + (item ? "[]" : "");
  }
  KeyShape& key(const toml::table& t, std::string_view key) { return tables_[place(t)][std::string(key)]; }
  [[nodiscard]] const std::map<std::string, std::map<std::string, KeyShape>>& tables() const { return tables_; }

private:
  std::map<const toml::table*, std::string> places_;
  std::map<std::string, std::map<std::string, KeyShape>> tables_;
};

/// Collects errors; one located in an included file names that file and the include chain.
class Diags {
public:
  Diags(std::string file, std::vector<Diagnostic>& out, const std::vector<IncludedFile>* includes = nullptr)
      : file_(std::move(file)), out_(out), includes_(includes) {}
  void error(SourceLoc loc, std::string message) { out_.push_back(located(loc, std::move(message))); }
  /// A warning goes to `to`, not among the errors: the scenario still compiles.
  void warning(SourceLoc loc, std::string message, std::vector<Diagnostic>& to) const {
    Diagnostic d = located(loc, std::move(message));
    d.warning = true;
    to.push_back(std::move(d));
  }
  [[nodiscard]] std::size_t count() const { return out_.size(); }
  /// The key table being recorded (a schema's probe reading), or null.
  [[nodiscard]] KeyRecorder* recorder() const { return recorder_; }
  void record_keys(KeyRecorder* r) { recorder_ = r; }
  /// Whether `loc` lies in an included file rather than the scenario's own.
  [[nodiscard]] bool included(SourceLoc loc) const { return loc.file && !loc.file->empty() && *loc.file != file_; }

private:
  Diagnostic located(SourceLoc loc, std::string message) const {
    Diagnostic d{file_, loc, std::move(message)};
    if (loc.file && !loc.file->empty() && *loc.file != file_) {
      d.file = *loc.file;
      if (includes_ != nullptr) d.included_from = include_chain(*includes_, d.file);
    }
    return d;
  }

  std::string file_;
  std::vector<Diagnostic>& out_;
  const std::vector<IncludedFile>* includes_;
  KeyRecorder* recorder_ = nullptr;
};

/// Every [x, y] of a scenario (beacons, walls, obstacles, starts, sensor offsets) lies within
/// this many metres of the origin: far beyond any arena, near enough that distances, times of
/// flight and sensor readings stay finite and exact enough.
inline constexpr double kMaxCoordinateM = 1.0e4;

/// Reads one table; `path` names it in messages ("robot.sonar", "world.beacons[2]").
class TableReader {
public:
  TableReader(const toml::table& t, std::string path, Diags& d) : t_(t), path_(std::move(path)), d_(d) {}
  TableReader(const TableReader&) = delete;
  ~TableReader() { finish(); }

  [[nodiscard]] SourceLoc loc() const { return loc_of(t_); }
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] std::string name(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }
  Diags& diags() { return d_; }

  const toml::node* node(std::string_view key) {
    used_.insert(std::string(key));
    shape(key);
    return t_.get(key);
  }

  /// The key's entry in the key table being recorded (a schema's probe reading), or null.
  KeyShape* shape(std::string_view key, const char* kind = nullptr) {
    KeyRecorder* rec = d_.recorder();
    if (rec == nullptr) return nullptr;
    KeyShape& k = rec->key(t_, key);
    if (kind != nullptr) k.kinds.insert(kind);
    return &k;
  }
  bool has(std::string_view key) const { return t_.contains(key); }

  void missing(std::string_view key) {
    d_.error(loc(), fmt::format("missing required key '{}' in [{}]", key, path_.empty() ? "top level" : path_));
  }

  std::optional<Located<double>> number(std::string_view key, bool required = false) {
    shape(key, "number");
    const toml::node* n = node(key);
    if (n == nullptr) {
      if (required) missing(key);
      return std::nullopt;
    }
    if (auto i = n->as_integer()) return Located<double>{static_cast<double>(i->get()), loc_of(*n)};
    if (auto f = n->as_floating_point()) {
      if (!std::isfinite(f->get())) {
        d_.error(loc_of(*n), fmt::format("{} must be a finite number", name(key)));
        return std::nullopt;
      }
      return Located<double>{f->get(), loc_of(*n)};
    }
    d_.error(loc_of(*n), fmt::format("{} must be a number, not {}", name(key), type_name(*n)));
    return std::nullopt;
  }

  /// Reads a number into `dst` when present, checking lo <= value <= hi (strict where asked).
  bool number_into(std::string_view key, double& dst, double lo, double hi, bool lo_open = false,
                   bool required = false) {
    if (KeyShape* k = shape(key)) {
      k->minimum = fmt::format("{}", lo);
      k->maximum = fmt::format("{}", hi);
      k->exclusive_minimum = lo_open;
    }
    auto v = number(key, required);
    if (!v) return false;
    const bool below = lo_open ? v->value <= lo : v->value < lo;
    if (below || v->value > hi) {
      d_.error(v->loc,
               fmt::format("{} = {} is out of range: must be {} {} and <= {}", name(key), v->value,
                           lo_open ? ">" : ">=", lo, hi));
      return false;
    }
    dst = v->value;
    return true;
  }

  std::optional<Located<std::int64_t>> integer(std::string_view key, bool required = false) {
    shape(key, "integer");
    const toml::node* n = node(key);
    if (n == nullptr) {
      if (required) missing(key);
      return std::nullopt;
    }
    if (auto i = n->as_integer()) return Located<std::int64_t>{i->get(), loc_of(*n)};
    d_.error(loc_of(*n), fmt::format("{} must be an integer, not {}", name(key), type_name(*n)));
    return std::nullopt;
  }

  bool integer_into(std::string_view key, std::int64_t& dst, std::int64_t lo, std::int64_t hi, bool required = false) {
    if (KeyShape* k = shape(key)) {
      k->minimum = std::to_string(lo);
      k->maximum = std::to_string(hi);
    }
    auto v = integer(key, required);
    if (!v) return false;
    if (v->value < lo || v->value > hi) {
      d_.error(v->loc, fmt::format("{} = {} is out of range: must be between {} and {}", name(key), v->value, lo, hi));
      return false;
    }
    dst = v->value;
    return true;
  }

  std::optional<Located<std::string>> string(std::string_view key, bool required = false) {
    shape(key, "string");
    const toml::node* n = node(key);
    if (n == nullptr) {
      if (required) missing(key);
      return std::nullopt;
    }
    if (auto s = n->as_string()) {
      if (!printable(key, s->get(), loc_of(*n))) return std::nullopt;
      return Located<std::string>{s->get(), loc_of(*n)};
    }
    d_.error(loc_of(*n), fmt::format("{} must be a string, not {}", name(key), type_name(*n)));
    return std::nullopt;
  }

  /// A string holds no control character (U+0000 to U+001F, U+007F): a name or path with one
  /// prints as nothing, or breaks a CSV row or a page. A description may hold tabs and newlines.
  bool printable(std::string_view key, const std::string& text, const SourceLoc& at) {
    const bool prose = key == "description";
    for (std::size_t i = 0; i < text.size(); ++i) {
      const auto c = static_cast<unsigned char>(text[i]);
      if ((c >= 0x20 && c != 0x7f) || (prose && (c == '\t' || c == '\n' || c == '\r'))) continue;
      d_.error(
          at,
          fmt::format("{} holds a control character (U+{:04X}) at byte {}; a name or path may not", name(key), c, i));
      return false;
    }
    return true;
  }

  /// A string that must be one of `choices`: an error naming them (and the nearest) otherwise.
  std::optional<Located<std::string>> choice(std::string_view key, const std::vector<std::string>& choices,
                                             bool required = false) {
    if (KeyShape* k = shape(key)) k->choices = choices;
    auto v = string(key, required);
    if (!v || std::find(choices.begin(), choices.end(), v->value) != choices.end()) return v;
    std::string list;
    for (std::size_t i = 0; i < choices.size(); ++i)
      list += fmt::format("{}\"{}\"", i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ", choices[i]);
    d_.error(v->loc,
             fmt::format("{} must be {}, not \"{}\"{}", name(key), list, v->value, did_you_mean(v->value, choices)));
    return std::nullopt;
  }

  bool boolean_into(std::string_view key, bool& dst) {
    shape(key, "boolean");
    const toml::node* n = node(key);
    if (n == nullptr) return false;
    if (auto b = n->as_boolean()) {
      dst = b->get();
      return true;
    }
    d_.error(loc_of(*n), fmt::format("{} must be true or false, not {}", name(key), type_name(*n)));
    return false;
  }

  /// A pair of numbers [x, y].
  std::optional<Located<Eigen::Vector2d>> vec2(std::string_view key, bool required = false) {
    shape(key, "pair");
    const toml::node* n = node(key);
    if (n == nullptr) {
      if (required) missing(key);
      return std::nullopt;
    }
    const toml::array* a = n->as_array();
    if (a == nullptr || a->size() != 2 || !(*a)[0].is_number() || !(*a)[1].is_number()) {
      d_.error(loc_of(*n), fmt::format("{} must be a pair of numbers [x, y]", name(key)));
      return std::nullopt;
    }
    auto num = [](const toml::node& e) {
      return e.is_integer() ? static_cast<double>(e.as_integer()->get()) : e.as_floating_point()->get();
    };
    const Eigen::Vector2d v(num((*a)[0]), num((*a)[1]));
    if (!(std::abs(v.x()) <= kMaxCoordinateM && std::abs(v.y()) <= kMaxCoordinateM)) { // false for nan too
      d_.error(loc_of(*n),
               fmt::format("{} = [{}, {}] is out of range: each coordinate must be a finite number of "
                           "metres within +-{:g}",
                           name(key), v.x(), v.y(), kMaxCoordinateM));
      return std::nullopt;
    }
    return Located<Eigen::Vector2d>{v, loc_of(*n)};
  }

  const toml::table* table(std::string_view key, bool required = false) {
    shape(key, "table");
    const toml::node* n = node(key);
    if (n == nullptr) {
      if (required) missing(key);
      return nullptr;
    }
    if (auto t = n->as_table()) {
      if (KeyRecorder* rec = d_.recorder()) rec->child(t_, key, *t, false);
      return t;
    }
    d_.error(loc_of(*n), fmt::format("{} must be a table, not {}", name(key), type_name(*n)));
    return nullptr;
  }

  const toml::array* array(std::string_view key, bool required = false) {
    shape(key, "array");
    const toml::node* n = node(key);
    if (n == nullptr) {
      if (required) missing(key);
      return nullptr;
    }
    if (auto a = n->as_array()) return a;
    d_.error(loc_of(*n), fmt::format("{} must be an array, not {}", name(key), type_name(*n)));
    return nullptr;
  }

  /// Calls f(table, path) for each element of an array of tables.
  template <class F>
  void each_table(std::string_view key, F&& f, bool required = false) {
    shape(key, "tables");
    const toml::array* a = array(key, required);
    if (a == nullptr) return;
    for (std::size_t i = 0; i < a->size(); ++i) {
      const toml::node& e = (*a)[i];
      const std::string p = fmt::format("{}[{}]", name(key), i + 1);
      if (auto t = e.as_table()) {
        if (KeyRecorder* rec = d_.recorder()) rec->child(t_, key, *t, true);
        f(*t, p);
      } else
        d_.error(loc_of(e), fmt::format("{} must be a table, not {}", p, type_name(e)));
    }
  }

  /// An array of strings, each with its location.
  std::optional<Located<std::vector<Located<std::string>>>> strings(std::string_view key, bool required = false) {
    shape(key, "strings");
    const toml::array* a = array(key, required);
    if (a == nullptr) return std::nullopt;
    Located<std::vector<Located<std::string>>> out{{}, loc_of(*a)};
    for (const auto& e : *a) {
      if (auto s = e.as_string()) {
        if (printable(key, s->get(), loc_of(e))) out.value.push_back({s->get(), loc_of(e)});
      } else
        d_.error(loc_of(e), fmt::format("{} must hold strings, not {}", name(key), type_name(e)));
    }
    return out;
  }

  /// A key this version no longer reads: an error at the key, saying why (`why`), not "unknown".
  void retired(std::string_view key, std::string_view why) {
    retired_.insert(std::string(key));
    for (auto&& [k, v] : t_)
      if (k.str() == key) d_.error(loc_of(k.source()), fmt::format("{} is no longer read: {}", name(key), why));
  }

  /// Where the table holds `key`, which it may hold but this setting does not read (the caller
  /// warns); not an unknown key.
  std::optional<SourceLoc> unread(std::string_view key) {
    used_.insert(std::string(key));
    for (auto&& [k, v] : t_)
      if (k.str() == key) return loc_of(k.source());
    return std::nullopt;
  }

  /// What an unknown key's error adds: what the table may hold instead.
  void on_unknown_say(std::string note) { unknown_note_ = std::move(note); }

  void finish() {
    if (finished_) return;
    finished_ = true;
    for (auto&& [k, v] : t_) {
      if (used_.count(std::string(k.str())) != 0 || retired_.count(std::string(k.str())) != 0) continue;
      std::string message = fmt::format("unknown key '{}' in [{}]", k.str(), path_.empty() ? "top level" : path_);
      message += did_you_mean(k.str(), std::vector<std::string>(used_.begin(), used_.end()));
      if (!unknown_note_.empty()) message += "; " + unknown_note_;
      d_.error(loc_of(k.source()), message);
    }
  }

  static std::string type_name(const toml::node& n) {
    switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    default: return "nothing";
    }
  }

private:
  const toml::table& t_;
  std::string path_;
  Diags& d_;
  std::set<std::string> used_;    ///< keys asked for: what the table may hold
  std::set<std::string> retired_; ///< keys of earlier versions, reported by retired()
  bool finished_ = false;
  std::string unknown_note_; ///< said after "unknown key": what the table may hold
};

/// Every section of a scenario's document into `s` (scenario.cpp); `prefix` names its top level
/// in messages ("robots.b" for a robot's own scenario).
void read_document(const toml::table& doc, ScenarioSpec& s, Diags& d, const std::string& prefix);

} // namespace dqlcs::dsl
