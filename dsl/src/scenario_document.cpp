// The parse step's document: a scenario's TOML with its includes merged (include = ...) and its
// overrides applied (--set KEY=VALUE), and a robot's own scenario cut from a group's document.
#include "scenario_sections.hpp"

#include "dqlcs/dsl/text_file.hpp"

#include <filesystem>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>

namespace dqlcs::dsl {

namespace {

/// The element of an array of tables whose `name` (an action's `label`) is `want`; null (with the
/// names there) when none is.
toml::table* named_entry(toml::array& arr, std::string_view want, std::vector<std::string>& names) {
  for (auto& node : arr) {
    toml::table* e = node.as_table();
    if (e == nullptr) continue;
    auto name = (*e)["name"].value<std::string>();
    if (!name) name = (*e)["label"].value<std::string>();
    if (!name) continue;
    if (*name == want) return e;
    names.push_back(*name);
  }
  return nullptr;
}

/// " (there are 'a', 'b'); did you mean 'a'?" after "no entry is named `want`".
std::string other_names(std::string_view want, const std::vector<std::string>& names) {
  if (names.empty()) return "";
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "'" : ", '") + n + "'";
  return " (there are " + list + ")" + did_you_mean(want, names);
}

/// Moves the start blocks of a session whose trial count goes from `from` to `to`, by the
/// plan's one rule (stretch_start_blocks): the blocks as the file writes them, `trials =
/// [first, last]`, each put through it alone. A block the rule drops leaves the file; one whose
/// range is not yet two trial numbers in 1..2^32-1 is left for the compile step to report.
void stretch_starts(toml::table& session, std::int64_t from, std::int64_t to) {
  toml::array* starts = session["starts"].as_array();
  constexpr std::int64_t kMax = std::numeric_limits<std::uint32_t>::max();
  if (starts == nullptr || from < 1 || from > kMax || to < 1 || to > kMax) return;
  for (std::size_t k = starts->size(); k-- > 0;) {
    toml::table* st = (*starts)[k].as_table();
    toml::array* range = st != nullptr ? (*st)["trials"].as_array() : nullptr;
    if (range == nullptr || range->size() != 2) continue;
    const auto first = (*range)[0].value<std::int64_t>();
    const auto last = (*range)[1].value<std::int64_t>();
    if (!first || !last || *first < 1 || *first > kMax || *last < 1 || *last > kMax) continue;
    const auto moved =
        stretch_start_blocks({StartBlock{static_cast<std::uint32_t>(*first), static_cast<std::uint32_t>(*last), 0}},
                             static_cast<std::uint32_t>(from), static_cast<std::uint32_t>(to));
    if (moved.empty())
      starts->erase(starts->begin() + static_cast<std::ptrdiff_t>(k));
    else if (moved.front().last != *last)
      range->replace(range->begin() + 1, static_cast<std::int64_t>(moved.front().last));
  }
}

/// A --set key's parts, as TOML reads a dotted key: bare parts split at dots, a part in "double" (with
/// \" and \\ escapes) or 'single' quotes taken whole, dots and spaces in it; nullopt with `error`
/// for an empty part or an unclosed quote.
std::optional<std::vector<std::string>> key_parts(std::string_view key, std::string& error) {
  std::vector<std::string> parts;
  for (std::size_t i = 0;;) {
    std::string part;
    if (i < key.size() && (key[i] == '"' || key[i] == '\'')) {
      const char quote = key[i++];
      bool closed = false;
      while (i < key.size() && !closed) {
        const char c = key[i++];
        if (c == quote)
          closed = true;
        else if (quote == '"' && c == '\\' && i < key.size())
          part += key[i++];
        else
          part += c;
      }
      if (!closed) {
        error = fmt::format("cannot set {}: a quoted part of the key is not closed", key);
        return std::nullopt;
      }
    } else {
      const std::size_t dot = key.find('.', i);
      part = std::string(key.substr(i, dot == std::string_view::npos ? std::string_view::npos : dot - i));
      i = dot == std::string_view::npos ? key.size() : dot;
      if (part.empty()) {
        error = fmt::format("cannot set {}: the key has an empty part (two dots, or one at an end)", key);
        return std::nullopt;
      }
    }
    parts.push_back(std::move(part));
    if (i >= key.size()) return parts;
    if (key[i] != '.') {
      error = fmt::format("cannot set {}: a quoted part must be followed by a dot or the end", key);
      return std::nullopt;
    }
    ++i;
    if (i >= key.size()) {
      error = fmt::format("cannot set {}: the key ends with a dot", key);
      return std::nullopt;
    }
  }
}

/// Sets `o` in `doc`, creating tables on the way; an array of tables ([[modules]], [[sessions]],
/// a session's starts) is entered by an entry's name: modules.locate.epsilon, sessions.seek.trials.
/// False (with a message) when a path part is not a table or names no entry.
bool apply_override(toml::table& doc, const Override& o, std::uint32_t index, std::string& error) {
  // What the override puts in the document carries it as its source (override_source): a key it
  // adds, and the value it sets, so that any error about them names the override.
  const toml::source_region from = override_source(index);
  const auto parts = key_parts(o.key, error);
  if (!parts) return false;
  toml::table* t = &doc;
  std::size_t at = 0; // parts[at] is the next part to enter
  for (; at + 1 < parts->size(); ++at) {
    const std::string& part = (*parts)[at];
    if (!t->contains(part)) {
      // An array of tables is entered by name: one the scenario lacks has no entry to set.
      if (part == "sessions" || part == "modules" || part == "starts" || part == "robots") {
        error =
            fmt::format("cannot set {}: the scenario has no [[{}]] to name an entry of{}", o.key, part,
                        part == "sessions" && doc.contains("trials") ? "; it is one session, [trials]: set trials.<key>"
                            : part == "modules" && doc.contains("learner") ? "; it has one [learner]: set learner.<key>"
                                                                           : "");
        return false;
      }
      t->insert(toml::key(part, from), toml::table{});
    }
    if (toml::array* arr = t->get(part)->as_array()) {
      if (at + 2 >= parts->size()) {
        error = fmt::format("cannot set {}: '{}' is a list; name an entry, e.g. {}.<name>.{}", o.key, part, part,
                            parts->back());
        return false;
      }
      const std::string& want = (*parts)[++at];
      std::vector<std::string> names;
      t = named_entry(*arr, want, names);
      if (t == nullptr) {
        error =
            fmt::format("cannot set {}: no entry of '{}' is named '{}'{}", o.key, part, want, other_names(want, names));
        return false;
      }
      continue;
    }
    t = t->get(part)->as_table();
    if (t == nullptr) {
      error = fmt::format("cannot set {}: '{}' is not a table", o.key, part);
      return false;
    }
  }
  const toml::key key(parts->back(), from);
  const std::string& v = o.value;
  // A value of the override's source: a literal of its type parsed from there, then given the
  // value exactly (value<T>'s assignment keeps the source; no number goes through text).
  const auto set = [&](auto value, std::string_view literal) {
    using T = decltype(value);
    toml::table parsed = toml::parse(fmt::format("v = {}", literal), std::string_view(*from.path));
    toml::value<T>& n = *parsed.get_as<T>("v");
    n = value;
    t->insert_or_assign(key, std::move(n));
  };
  std::int64_t i = 0;
  const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), i);
  char* dend = nullptr;
  const double dbl = std::strtod(v.c_str(), &dend);
  if (!v.empty() && ec == std::errc{} && end == v.data() + v.size()) {
    // A session's trial count ([[sessions]] trials, [trials] count) carries its start blocks
    // along, as `run --trials` does: the block that ended at the old count ends at the new one.
    const std::optional<std::int64_t> old = (*t)[key].value<std::int64_t>();
    if (old && i >= 1 && (key == "trials" || key == "count") && t->contains("starts")) stretch_starts(*t, *old, i);
    set(i, "0");
  } else if (!v.empty() && dend == v.c_str() + v.size() && std::isfinite(dbl))
    set(dbl, "0.0");
  else if (v == "true" || v == "false")
    set(v == "true", "false");
  else if (v.size() >= 2 && v.front() == '[' && v.back() == ']') { // an array, in TOML syntax
    try {
      toml::table parsed = toml::parse("value = " + v, std::string_view(*from.path));
      t->insert_or_assign(key, std::move(*parsed.get_as<toml::array>("value")));
    } catch (const toml::parse_error&) {
      error = fmt::format("cannot set {}: '{}' is not a TOML array (write [\"a\", \"b\"] or [1, 2])", o.key, v);
      return false;
    }
  } else if (v.size() >= 2 && ((v.front() == '"' && v.back() == '"') || (v.front() == '\'' && v.back() == '\''))) {
    // A TOML string, quoted as the file quotes it: a value that would read as a number ("0030").
    try {
      toml::table parsed = toml::parse("value = " + v, std::string_view(*from.path));
      const auto* text = parsed.get_as<std::string>("value");
      if (text == nullptr) throw toml::parse_error("not a string", toml::source_region{});
      set(text->get(), "''");
    } catch (const toml::parse_error&) {
      error = fmt::format("cannot set {}: {} is not a TOML string", o.key, v);
      return false;
    }
  } else if (v.size() >= 2 && v.front() == '{' && v.back() == '}') { // an inline table, in TOML syntax
    try {
      toml::table parsed = toml::parse("value = " + v, std::string_view(*from.path));
      t->insert_or_assign(key, std::move(*parsed.get_as<toml::table>("value")));
    } catch (const toml::parse_error&) {
      error =
          fmt::format("cannot set {}: '{}' is not a TOML inline table (write {{ key = 1, other = \"a\" }})", o.key, v);
      return false;
    }
  } else
    set(v, "''");
  return true;
}

constexpr std::size_t kMaxIncludeDepth = 8;

/// Files (each time it is read: a file included twice counts twice) and bytes that one
/// scenario's includes may load in all: a few small files that include one another many times
/// over could otherwise ask for millions of reads within the depth bound.
constexpr std::size_t kMaxIncludedFiles = 256;

constexpr std::uintmax_t kMaxIncludedBytes = kMaxScenarioBytes;

/// Moves every key of `over` into `base`: tables merge key by key, anything else (a value, an
/// array, an array of tables) replaces what `base` had. A table where `base` has an array of
/// tables patches entries by name, as --set does: `[sessions.seek]` over an included
/// `[[sessions]]` merges into the entry named "seek" (an unknown name is an error). Moving keeps
/// each node's source location.
void merge_into(toml::table& base, toml::table& over, Diags& d) {
  for (auto&& [key, value] : over) {
    toml::table* into = base.get_as<toml::table>(key);
    toml::table* from = value.as_table();
    toml::array* entries = base.get_as<toml::array>(key);
    if (into != nullptr && from != nullptr) {
      merge_into(*into, *from, d);
    } else if (entries != nullptr && entries->is_array_of_tables() && from != nullptr) {
      for (auto&& [name, patch] : *from) {
        toml::table* fields = patch.as_table();
        std::vector<std::string> names;
        toml::table* entry = named_entry(*entries, name.str(), names);
        if (fields == nullptr) {
          d.error(loc_of(patch),
                  fmt::format("{}.{} patches the entry of [[{}]] named '{}': write a table of keys "
                              "to change, e.g. [{}.{}]",
                              key.str(), name.str(), key.str(), name.str(), key.str(), name.str()));
        } else if (entry == nullptr) {
          d.error(loc_of(*fields),
                  fmt::format("[{}.{}]: no included entry of [[{}]] is named '{}'{}", key.str(), name.str(), key.str(),
                              name.str(), other_names(name.str(), names)));
        } else {
          merge_into(*entry, *fields, d);
        }
      }
    } else {
      base.insert_or_assign(key, std::move(value));
    }
  }
}

/// `include = "file"` or `include = ["a", "b"]` at the top of `doc`: each file, resolved
/// relative to the including file's folder, is read (with its own includes) and merged in order;
/// then `doc`'s own keys are merged on top, so a scenario can change what it includes.
void expand_includes(toml::table& doc, const std::string& file, std::vector<std::string>& chain,
                     std::vector<IncludedFile>& includes, std::vector<Diagnostic>& out, bool& past_bound) {
  namespace fs = std::filesystem;
  toml::node* inc = doc.get("include");
  if (inc == nullptr) return;
  Diags d(chain.front(), out, &includes);
  std::vector<std::pair<std::string, SourceLoc>> targets;
  if (auto one = inc->value<std::string>()) {
    targets.emplace_back(*one, loc_of(*inc));
  } else if (toml::array* many = inc->as_array()) {
    for (auto& e : *many) {
      if (auto name = e.value<std::string>())
        targets.emplace_back(*name, loc_of(e));
      else
        d.error(loc_of(e), "include takes file names, as strings");
    }
  } else {
    d.error(loc_of(*inc), "include must be a file name or an array of file names");
  }
  toml::table merged;
  for (const auto& [relative, at] : targets) {
    if (past_bound) return; // said once, where the walk went past a bound
    const std::string path = (fs::path(file).parent_path() / relative).lexically_normal().string();
    if (std::find(chain.begin(), chain.end(), path) != chain.end()) {
      d.error(at, fmt::format("'{}' includes itself (through {})", path, fmt::join(chain, " -> ")));
      past_bound = true; // said once: in a file included many times over it would be said each time
      return;
    }
    if (chain.size() > kMaxIncludeDepth) {
      d.error(at, fmt::format("includes nest deeper than {} files", kMaxIncludeDepth));
      past_bound = true;
      return;
    }
    std::uintmax_t loaded = 0;
    for (const auto& f : includes) loaded += f.text.size();
    if (includes.size() >= kMaxIncludedFiles || loaded > kMaxIncludedBytes) {
      past_bound = true;
      d.error(at,
              fmt::format("the includes load more than {} files or {} MiB in all (a file included many times "
                          "over is read each time): {} files, {} bytes so far, through {} -> {}",
                          kMaxIncludedFiles, kMaxIncludedBytes / kMiB, includes.size(), loaded,
                          fmt::join(chain, " -> "), path));
      return;
    }
    std::string error;
    const auto text = read_text_file(path, kMaxScenarioBytes, error);
    if (!text) {
      d.error(at, fmt::format("the included file '{}' {}", path, error));
      continue;
    }
    includes.push_back(IncludedFile{path, file, at, *text});
    toml::table sub;
    try {
      sub = toml::parse(*text, path);
    } catch (const toml::parse_error& e) {
      Diagnostic diag{path, loc_of(e.source()), std::string(e.description())};
      diag.included_from = include_chain(includes, path);
      out.push_back(std::move(diag));
      continue;
    }
    chain.push_back(path);
    expand_includes(sub, path, chain, includes, out, past_bound);
    chain.pop_back();
    if (past_bound) return;
    merge_into(merged, sub, d);
  }
  doc.erase("include");
  merge_into(merged, doc, d);
  doc = std::move(merged);
}

} // namespace

std::optional<Override> parse_override(std::string_view text) {
  const auto eq = text.find('=');
  if (eq == std::string_view::npos || eq == 0) return std::nullopt;
  return Override{std::string(text.substr(0, eq)), std::string(text.substr(eq + 1))};
}

std::optional<std::vector<std::string>> override_key_parts(std::string_view key, std::string& error) {
  return key_parts(key, error);
}

bool same_override_value(std::string_view a, std::string_view b) {
  // Each value put into a table of its own by the very reading --set gives it, then compared as
  // TOML values: numbers by value whatever their type, anything else node by node.
  const auto read = [](std::string_view v) -> std::optional<toml::table> {
    toml::table t;
    std::string error;
    if (!apply_override(t, Override{"v", std::string(v)}, 1, error)) return std::nullopt;
    return t;
  };
  const auto x = read(a), y = read(b);
  if (!x || !y) return a == b;
  const toml::node& p = *x->get("v");
  const toml::node& q = *y->get("v");
  if (p.is_integer() && q.is_integer()) return p.value<std::int64_t>() == q.value<std::int64_t>();
  if (p.is_number() && q.is_number()) return p.value<double>() == q.value<double>();
  return toml::array{p} == toml::array{q};
}

namespace sections {

/// The scenario's document: `text` parsed, its includes merged, `overrides` applied; nullopt
/// (with the errors) when one of those fails.
std::optional<toml::table> build_document(std::string_view text, const std::string& file,
                                          const std::vector<Override>& overrides, std::vector<IncludedFile>& includes,
                                          std::vector<Diagnostic>& errors) {
  auto parsed = parse_toml(text, file, errors);
  if (!parsed) return std::nullopt;
  toml::table& doc = *parsed;
  if (const toml::node* x = doc.get("experiment"); x != nullptr && !doc.contains("scenario")) {
    errors.push_back(Diagnostic{file, loc_of(*x),
                                "this is an experiment file ([experiment]), not a scenario: `dqlcs report " + file +
                                    "` runs it, `dqlcs check` validates it (docs/experiments.md)"});
    return std::nullopt;
  }
  std::vector<std::string> chain{file};
  bool past_bound = false;
  expand_includes(doc, file, chain, includes, errors, past_bound);
  if (!errors.empty()) return std::nullopt;
  for (std::uint32_t k = 0; k < overrides.size(); ++k) {
    std::string error;
    if (!apply_override(doc, overrides[k], k + 1, error)) {
      errors.push_back(Diagnostic::of_file(file, error));
      errors.back().loc.override_index = k + 1;
    }
  }
  if (!errors.empty()) return std::nullopt;
  return parsed;
}

/// Robot `index` of [[robots]] as a scenario of its own: `doc` (a fresh copy of the scenario's
/// document) without the group's tables, with the robot's own tables merged over the scenario's.
/// A robot's [learner] replaces the scenario's [[modules]] and [architecture] (and [labels], when it
/// reads inputs of its own); its [[modules]], the scenario's [learner] and [labels].
void own_document(toml::table& doc, std::size_t index, Diags& d) {
  toml::table own;
  if (toml::array* robots = doc.get_as<toml::array>("robots")) {
    std::size_t k = 0;
    for (auto& e : *robots)
      if (toml::table* t = e.as_table(); t != nullptr && k++ == index)
        for (const char* key : kRobotOwnKeys)
          if (toml::node* n = t->get(key)) own.insert(key, std::move(*n));
  }
  for (const char* key : {"robots", "sharing", "bus", "measure", "group"}) doc.erase(key);
  const toml::table* learner = own.get_as<toml::table>("learner");
  if (learner != nullptr) {
    doc.erase("modules");
    doc.erase("architecture");
    if (toml::table* base = doc.get_as<toml::table>("learner")) drop_other_kind(*base, *learner);
    if (learner->contains("inputs")) doc.erase("labels"); // the scenario's read the scenario's inputs
  }
  if (own.contains("modules")) {
    doc.erase("learner");
    doc.erase("labels");
    toml::array* base = doc.get_as<toml::array>("modules");
    if (const toml::table* patches = own.get_as<toml::table>("modules"); base != nullptr && patches != nullptr)
      for (auto&& [name, patch] : *patches) {
        std::vector<std::string> names;
        toml::table* entry = named_entry(*base, name.str(), names);
        if (entry != nullptr && patch.is_table()) drop_other_kind(*entry, *patch.as_table());
      }
  }
  merge_into(doc, own, d);
}

} // namespace sections

} // namespace dqlcs::dsl
