#include "dqlcs/dsl/experiment_file.hpp"

#include "dqlcs/dsl/names.hpp"
#include "dqlcs/dsl/text_file.hpp"
#include "reader.hpp"

#include <algorithm>
#include <set>

namespace dqlcs::dsl {
namespace {

/// A label or id: required, a folder-safe name, not used before.
void read_name(TableReader& r, std::string_view key, Located<std::string>& dst, std::set<std::string>& seen,
               std::string_view what) {
  auto v = r.string(key, true);
  if (!v) return;
  if (!is_file_name(v->value)) {
    r.diags().error(
        v->loc,
        fmt::format("{} {} must be {} (it names files and folders)", r.name(key), quoted(v->value), kFileNameRule));
    return;
  }
  if (!seen.insert(v->value).second) {
    r.diags().error(v->loc, fmt::format("two {} are named \"{}\"", what, v->value));
    return;
  }
  dst = *v;
}

} // namespace

const char* to_string(ClaimTest t) {
  switch (t) {
  case ClaimTest::lower: return "lower";
  case ClaimTest::higher: return "higher";
  case ClaimTest::at_least: return "at_least";
  case ClaimTest::at_most: return "at_most";
  case ClaimTest::about: return "about";
  }
  return "?";
}

bool is_experiment_file(std::string_view text) {
  try {
    const toml::table doc = toml::parse(text);
    return doc.contains("experiment");
  } catch (const toml::parse_error&) {
    return false;
  }
}

Result<ExperimentFileSpec> parse_experiment_file(std::string_view text, const std::string& file) {
  Result<ExperimentFileSpec> result;
  auto parsed = parse_toml(text, file, result.errors);
  if (!parsed) return result;
  const toml::table& doc = *parsed;
  ExperimentFileSpec x;
  x.file = file;
  Diags d(file, result.errors);
  std::set<std::string> labels;
  {
    TableReader top(doc, "", d);
    if (const toml::table* t = top.table("experiment", true)) {
      TableReader e(*t, "experiment", d);
      std::set<std::string> names;
      read_name(e, "name", x.name, names, "experiments");
      if (auto v = e.string("description")) x.description = v->value;
      if (auto v = e.string("seeds")) x.seeds = *v;
      if (auto v = e.string("tuning_seeds")) x.tuning_seeds = *v;
      if (auto v = e.string("replication_seeds")) x.replication_seeds = *v;
      if (auto v = e.choice("correction", {"holm", "none"})) x.correction = *v;
      if (auto v = e.choice("judge", {"chapter6"})) {
        x.judge = *v;
        if (auto tables = e.string("thesis_tables", true)) x.thesis_tables = *tables;
      } else if (auto at = e.unread("thesis_tables")) {
        d.error(*at, "experiment.thesis_tables is read with judge = \"chapter6\" only");
      }
      if (auto v = e.strings("metrics")) {
        x.metrics.loc = v->loc;
        for (const auto& m : v->value) x.metrics.value.push_back(m.value);
        if (x.metrics.value.empty()) d.error(v->loc, "experiment.metrics must name at least one metric");
      }
    }
    top.each_table(
        "arm",
        [&](const toml::table& t, const std::string& path) {
          TableReader a(t, path, d);
          ArmSpec arm;
          read_name(a, "label", arm.label, labels, "arms");
          if (auto v = a.string("scenario", true)) arm.scenario = *v;
          if (auto v = a.string("note")) arm.note = *v;
          if (auto v = a.strings("set"))
            for (const auto& s : v->value) {
              if (auto o = parse_override(s.value))
                arm.sets.push_back({*o, s.loc});
              else
                d.error(s.loc, fmt::format("{}.set: \"{}\" is not KEY=VALUE", path, s.value));
            }
          x.arms.push_back(std::move(arm));
        },
        true);
    std::set<std::string> ids;
    top.each_table("claim", [&](const toml::table& t, const std::string& path) {
      TableReader c(t, path, d);
      ClaimSpec claim;
      read_name(c, "id", claim.id, ids, "claims");
      if (auto v = c.string("text")) claim.text = *v;
      if (auto v = c.string("metric", true)) claim.metric = *v;
      if (auto v = c.string("arm", true)) claim.arm = *v;
      const auto test = c.choice("test", {"lower", "higher", "at_least", "at_most", "about"}, true);
      if (test) {
        const std::string& s = test->value;
        claim.test = {s == "lower"          ? ClaimTest::lower
                          : s == "higher"   ? ClaimTest::higher
                          : s == "at_least" ? ClaimTest::at_least
                          : s == "at_most"  ? ClaimTest::at_most
                                            : ClaimTest::about,
                      test->loc};
      }
      const bool pairwise = test && (claim.test.value == ClaimTest::lower || claim.test.value == ClaimTest::higher);
      if (pairwise) {
        if (auto v = c.string("than", true)) claim.than = *v;
        c.number_into("p", claim.p_level, 0.0, 1.0, true);
        if (claim.p_level >= 1.0) d.error(c.loc(), fmt::format("{}.p must be below 1", path));
      } else if (test) {
        double v = 0.0;
        if (c.number_into("value", v, -1e12, 1e12, false, true)) claim.value = v;
        if (claim.test.value == ClaimTest::about) {
          double tol = 0.0;
          if (c.number_into("tolerance", tol, 0.0, 1e12)) {
            claim.tolerance = tol;
            if (auto r = c.string("reason", true)) claim.reason = *r;
          }
        }
      }
      // Keys another test reads: named as such, not as unknown.
      if (test) {
        std::vector<const char*> unread;
        if (pairwise)
          unread = {"value", "tolerance", "reason"};
        else if (claim.test.value == ClaimTest::about)
          unread =
              claim.tolerance ? std::vector<const char*>{"than", "p"} : std::vector<const char*>{"than", "p", "reason"};
        else
          unread = {"than", "p", "tolerance", "reason"};
        for (const char* key : unread)
          if (auto at = c.unread(key))
            d.error(*at,
                    fmt::format("{}.{} is not read by test = \"{}\"{}", path, key, test->value,
                                std::string_view(key) == "reason" ? " without a tolerance" : ""));
      }
      x.claims.push_back(std::move(claim));
    });
  }
  if (!x.judge.value.empty() && !x.claims.empty())
    d.error(x.claims.front().id.loc,
            "judge = \"chapter6\" judges chapter 6's claims in code; claims of your own "
            "go in an experiment file of their own");
  // References: each claim's arms exist, and a pairwise claim compares two different arms.
  for (const auto& c : x.claims) {
    for (const auto* ref : {&c.arm, &c.than})
      if (!ref->value.empty() && labels.count(ref->value) == 0)
        d.error(ref->loc,
                fmt::format("no arm is labelled \"{}\"{}", ref->value,
                            did_you_mean(ref->value, std::vector<std::string>(labels.begin(), labels.end()))));
    if (!c.than.value.empty() && c.than.value == c.arm.value)
      d.error(c.than.loc, fmt::format("claim \"{}\" compares arm \"{}\" with itself", c.id.value, c.arm.value));
  }
  if (result.errors.empty()) result.value = std::move(x);
  return result;
}

Result<ExperimentFileSpec> load_experiment_file(const std::string& path) {
  std::string error;
  const auto text = read_text_file(path, kMaxScenarioBytes, error);
  if (!text)
    return Result<ExperimentFileSpec>{std::nullopt, {Diagnostic::of_file(path, "the experiment file " + error)}};
  return parse_experiment_file(*text, path);
}

} // namespace dqlcs::dsl
