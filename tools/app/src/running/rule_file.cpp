#include "dqlcs/app/running/rule_file.hpp"

#include "dqlcs/app/output/records.hpp"
#include "dqlcs/app/output/sha256.hpp"
#include "dqlcs/dsl/text_file.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

namespace dqlcs::app {
namespace {

constexpr std::string_view kVersion = "# dqlcs-rules 1";
constexpr std::string_view kHeader = "module,classifier,condition,action,q,visits";
constexpr std::string_view kBbaHeader = "module,learner,classifier,condition,action,tag,strength,wins,born";
constexpr std::string_view kLedgerHeader = "module,learner,ticks,start,payoff,taxes,to_detectors,born,died,"
                                           "cover_detector,cover_effector,genetic,chaining,deaths,shared";
/// The ledger as files from before sharing have it (no shared strength: 0).
constexpr std::string_view kPreSharingLedgerHeader = "module,learner,ticks,start,payoff,taxes,to_detectors,born,died,"
                                                     "cover_detector,cover_effector,genetic,chaining,deaths";
/// The ledger as files from before the chaining operator have it (no chaining births either).
constexpr std::string_view kOldLedgerHeader =
    "module,learner,ticks,start,payoff,taxes,to_detectors,born,died,cover_detector,cover_effector,genetic,deaths";

constexpr std::string_view kXcsHeader = "module,learner,classifier,condition,action,prediction,error,fitness,"
                                        "numerosity,experience,action_set_size,time_stamp";
constexpr std::string_view kXcsClockHeader = "module,learner,explore_steps";

/// Splits a CSV line honouring double quotes; records where each field starts (0-based column).
std::vector<std::pair<std::string, std::size_t>> csv_fields(const std::string& line) {
  std::vector<std::pair<std::string, std::size_t>> out;
  std::string cur;
  std::size_t start = 0;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back(cur, start);
      cur.clear();
      start = i + 1;
    } else {
      cur += c;
    }
  }
  out.emplace_back(cur, start);
  return out;
}

} // namespace

std::string bba_conditions(const BbaClassifier& c) {
  std::string s;
  for (const auto& cond : c.conditions) s += (s.empty() ? "" : " ") + cond.tagged();
  return s;
}

std::string save_rules(const dsl::ScenarioModel& m, const DqlcsAgent& agent) {
  std::string out = fmt::format("{}\n# scenario: {}\n{}\n", kVersion, m.name, kHeader);
  std::string bba, ledger, xcs, clock;
  for (std::uint32_t u = 0; u < m.arch.modules.size(); ++u) {
    const ModuleLearner& l = agent.learners()[u];
    const std::string& name = m.arch.modules[u].name;
    if (l.kind() == LearnerKind::xcs) {
      const Xcs& x = l.xcs().xcs();
      for (std::size_t i = 0; i < x.population().size(); ++i) {
        const XcsClassifier& c = *x.population()[i];
        xcs += fmt::format("{},xcs,{},{},{},{},{},{},{},{},{},{}\n", name, i + 1, c.condition.to_string(),
                           bit_string(c.action, l.xcs().action_bits()), c.prediction, c.error, c.fitness, c.numerosity,
                           c.experience, c.action_set_size, c.time_stamp);
      }
      clock += fmt::format("{},xcs,{}\n", name, x.time());
      continue;
    }
    if (l.kind() == LearnerKind::bba) {
      const BucketBrigade& e = l.bba().economy();
      for (std::size_t i = 0; i < e.classifiers().size(); ++i) {
        const BbaClassifier& c = e.classifiers()[i];
        bba += fmt::format("{},bba,{},{},{},{},{},{},{}\n", name, i + 1, bba_conditions(c), c.action.to_string(),
                           c.external ? "external" : "internal", c.strength, c.wins, c.born);
      }
      const auto g = e.ledger();
      ledger += fmt::format("{},bba,{},{},{},{},{},{},{},{},{},{},{},{},{}\n", name, g.ticks, g.start, g.payoff,
                            g.taxes, g.to_detectors, g.born, g.died, g.births[0], g.births[1], g.births[2], g.births[3],
                            g.deaths, g.shared);
      continue;
    }
    const RuleBase& rb = l.rules();
    for (std::size_t i = 0; i < rb.size(); ++i)
      out += fmt::format("{},{},{},{},{},{}\n", name, i + 1, rb[i].condition.to_string(),
                         bit_string(rb[i].action, rb.action_bits()), rb[i].q, rb[i].visits);
  }
  // Bucket-brigade modules (learner = "bba") in tables of their own: the classifiers, then each
  // module's ledger (what a checkpoint needs to go on exactly).
  if (!bba.empty()) out += fmt::format("{}\n{}{}\n{}", kBbaHeader, bba, kLedgerHeader, ledger);
  // XCS modules' macroclassifiers, then each one's clock (explore steps: the time stamps' scale).
  if (!clock.empty()) out += fmt::format("{}\n{}{}\n{}", kXcsHeader, xcs, kXcsClockHeader, clock);
  return out;
}

void install_rules(const SavedRules& saved, DqlcsAgent& agent, bool ledgers) {
  for (const auto& [u, rb] : saved.modules) agent.learners()[u].rules() = rb;
  for (const auto& b : saved.bba)
    agent.learners()[b.module].bba().economy().restore(b.classifiers, ledgers ? b.ledger : std::nullopt);
  for (const auto& x : saved.xcs) agent.learners()[x.module].xcs().xcs().restore(x.population, x.time);
}

namespace {

/// Reads a dqlcs-rules file into the rule bases of `m`'s modules, a line at a time: the version
/// line, then tables, each a header line and its rows (a Q-learning module's classifiers, a
/// bucket brigade's, a bucket brigade's ledger). Every error is located (line, column). After a
/// module's first bad row its other rows are skipped, and counted once: a rule base for another
/// scenario gives one error a module, not one a classifier.
class RuleFileReader {
public:
  RuleFileReader(const std::string& file, const dsl::ScenarioModel& m) : file_(file), m_(m) {}

  dsl::Result<SavedRules> read(std::string_view text) {
    std::istringstream in{std::string(text)};
    std::string line;
    while (std::getline(in, line)) {
      ++n_;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (n_ == 1) {
        if (line != kVersion) {
          error(1, 0, fmt::format("not a dqlcs rule file: the first line must be \"{}\"", kVersion));
          return std::move(r_);
        }
        continue;
      }
      if (line.empty() || line[0] == '#' || header_line(line)) continue;
      row(csv_fields(line));
    }
    for (const auto& [name, where] : skipped_)
      error(where.first, 0,
            fmt::format("{} more row{} of module '{}' not read after its first error (line {})", where.second,
                        where.second == 1 ? "" : "s", name, failed_.at(name)));
    if (!header_ && r_.errors.empty())
      error(std::max<std::uint32_t>(n_, 1), 0, "the file has no header line and no rules");
    if (r_.errors.empty()) assemble();
    return std::move(r_);
  }

private:
  using Fields = std::vector<std::pair<std::string, std::size_t>>;
  enum class Table : std::uint8_t { none, qlcs, bba, ledger, xcs, clock };

  void error(std::uint32_t line, std::size_t col, std::string msg) {
    r_.errors.push_back(
        dsl::Diagnostic{file_, dsl::SourceLoc{line, static_cast<std::uint32_t>(col + 1), nullptr}, std::move(msg)});
  }
  bool real(const Fields& f, std::size_t i, double& out, bool non_negative) {
    char* end = nullptr;
    out = std::strtod(f[i].first.c_str(), &end);
    if (f[i].first.empty() || end != f[i].first.c_str() + f[i].first.size() || !std::isfinite(out) ||
        (non_negative && out < 0.0) || std::fabs(out) > records::kMaxSavedValue) {
      error(n_, f[i].second,
            fmt::format("\"{}\" is not a finite number{} within +-1e30 (a saved value no run reaches)", f[i].first,
                        non_negative ? " >= 0" : ""));
      return false;
    }
    return true;
  }
  bool whole(const Fields& f, std::size_t i, std::uint64_t& out) {
    const auto& v = f[i].first;
    const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
    if (v.empty() || ec != std::errc{} || end != v.data() + v.size()) {
      error(n_, f[i].second, fmt::format("\"{}\" is not a whole number", v));
      return false;
    }
    return true;
  }

  /// A table's header: the rows after it are of that table. False when `line` is none.
  bool header_line(const std::string& line) {
    if (line == kXcsHeader || line == kXcsClockHeader) {
      table_ = line == kXcsHeader ? Table::xcs : Table::clock;
      header_ = true;
      return true;
    }
    if (line != kHeader && line != kBbaHeader && line != kLedgerHeader && line != kPreSharingLedgerHeader &&
        line != kOldLedgerHeader)
      return false;
    table_ = line == kHeader ? Table::qlcs : line == kBbaHeader ? Table::bba : Table::ledger;
    if (table_ == Table::ledger)
      ledger_head_ = line == kLedgerHeader  ? kLedgerHeader
          : line == kPreSharingLedgerHeader ? kPreSharingLedgerHeader
                                            : kOldLedgerHeader;
    header_ = true;
    return true;
  }

  /// One row into its module's list; any error in it marks the module failed.
  void row(const Fields& f) {
    if (!header_) {
      error(n_, 0, fmt::format("the header must be \"{}\"", kHeader));
      header_ = true;
      table_ = Table::qlcs;
      return;
    }
    const std::string_view head = table_ == Table::qlcs ? kHeader
        : table_ == Table::bba                          ? kBbaHeader
        : table_ == Table::xcs                          ? kXcsHeader
        : table_ == Table::clock                        ? kXcsClockHeader
                                                        : ledger_head_;
    const std::size_t fields = static_cast<std::size_t>(std::count(head.begin(), head.end(), ',')) + 1;
    if (f.size() != fields) {
      error(n_, 0, fmt::format("a row has {} fields ({}), not {}", fields, head, f.size()));
      return;
    }
    if (failed_.count(f[0].first) != 0) {
      auto& [first, count] = skipped_[f[0].first];
      if (count++ == 0) first = n_;
      return;
    }
    const std::size_t errors_before = r_.errors.size();
    if (const auto u = module_of(f)) {
      if (table_ == Table::bba)
        bba_row(f, *u);
      else if (table_ == Table::xcs)
        xcs_row(f, *u);
      else if (table_ == Table::clock)
        (void)whole(f, 2, xcs_clocks_[*u]);
      else if (table_ == Table::ledger)
        ledger_row(f, *u);
      else
        q_row(f, *u);
    }
    if (r_.errors.size() > errors_before) failed_.emplace(f[0].first, n_);
  }

  /// The row's module: one of the scenario's, of the table's learner kind (the bucket brigade's
  /// tables also say it in their learner column).
  std::optional<std::uint32_t> module_of(const Fields& f) {
    const auto u = m_.module_index(f[0].first);
    if (!u) {
      error(n_, f[0].second, fmt::format("no module of scenario '{}' is named '{}'", m_.name, f[0].first));
      return std::nullopt;
    }
    const LearnerKind row_kind = table_ == Table::qlcs   ? LearnerKind::qlcs
        : table_ == Table::xcs || table_ == Table::clock ? LearnerKind::xcs
                                                         : LearnerKind::bba;
    if (table_ != Table::qlcs && f[1].first != learner_kind_name(row_kind)) {
      error(n_, f[1].second,
            fmt::format("learner must be \"{}\" in this table, not \"{}\"", learner_kind_name(row_kind), f[1].first));
      return std::nullopt;
    }
    if (m_.arch.modules[*u].learner != row_kind) {
      error(n_, f[0].second,
            fmt::format("module '{}' has learner = \"{}\" in scenario '{}', but this is a {} row: a rule base "
                        "of one learner kind cannot be loaded into the other",
                        f[0].first, learner_kind_name(m_.arch.modules[*u].learner), m_.name,
                        learner_kind_name(row_kind)));
      return std::nullopt;
    }
    return u;
  }

  /// Field i is the classifier number after `before` classifiers of its module; an error at it otherwise.
  bool numbered(const Fields& f, std::size_t i, std::size_t before) {
    std::uint64_t number = 0;
    const auto& v = f[i].first;
    const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), number);
    if (ec == std::errc{} && end == v.data() + v.size() && number == before + 1) return true;
    error(n_, f[i].second,
          fmt::format("classifier number must be {} (classifiers of '{}' are numbered in order)", before + 1,
                      f[0].first));
    return false;
  }

  /// Field i as a condition over 0, 1, # of module u's width; an error at it otherwise.
  std::optional<Condition> condition(const Fields& f, std::size_t i, std::uint32_t u) {
    const std::uint8_t cbits = m_.arch.condition_bits(u);
    const auto c = Condition::parse(f[i].first);
    if (!c || c->length != cbits) {
      error(n_, f[i].second,
            fmt::format("module '{}' has {}-bit conditions over 0, 1, #; \"{}\" does not fit", f[0].first, cbits,
                        f[i].first));
      return std::nullopt;
    }
    return c;
  }
  /// Field i as an exact action of module u's width; an error at it otherwise.
  std::optional<Condition> action(const Fields& f, std::size_t i, std::uint32_t u) {
    const std::uint8_t abits = m_.arch.modules[u].output_bits;
    const auto a = Condition::parse(f[i].first);
    if (!a || a->length != abits || a->specificity() != abits) {
      error(
          n_, f[i].second,
          fmt::format("module '{}' has {}-bit actions of 0 and 1; \"{}\" does not fit", f[0].first, abits, f[i].first));
      return std::nullopt;
    }
    return a;
  }

  /// A Q-learning classifier: classifier number, condition over 0, 1, # of the module's
  /// condition bits, an exact action, Q and visits.
  void q_row(const Fields& f, std::uint32_t u) {
    const std::uint8_t cbits = m_.arch.condition_bits(u);
    auto& list = rules_[u];
    if (!numbered(f, 1, list.size())) return;
    const auto cond = condition(f, 2, u);
    const auto act = cond ? action(f, 3, u) : std::nullopt;
    if (!act) return;
    char* end = nullptr;
    const double q = std::strtod(f[4].first.c_str(), &end);
    if (f[4].first.empty() || end != f[4].first.c_str() + f[4].first.size() || !std::isfinite(q) || q < 0.0 ||
        q > records::kMaxSavedValue) {
      error(n_, f[4].second, fmt::format("q must be a number from 0 to 1e30, not \"{}\"", f[4].first));
      return;
    }
    std::uint64_t visits = 0;
    const auto& vis = f[5].first;
    const auto [vend, vec] = std::from_chars(vis.data(), vis.data() + vis.size(), visits);
    if (vis.empty() || vec != std::errc{} || vend != vis.data() + vis.size()) {
      error(n_, f[5].second, fmt::format("visits must be a whole number, not \"{}\"", vis));
      return;
    }
    if (m_.arch.modules[u].enumerated() && cond->specificity() != cbits) {
      error(n_, f[2].second,
            fmt::format("module '{}' keeps every rule (rules = \"all\"), one per exact condition and action; "
                        "\"{}\" is not exact",
                        f[0].first, f[2].first));
      return;
    }
    if (!seen_[u].emplace(cond->care, cond->bits, act->bits).second) {
      error(n_, f[2].second,
            fmt::format("module '{}' already has a classifier \"{}\" -> \"{}\"; each condition and action "
                        "appear once",
                        f[0].first, f[2].first, f[3].first));
      return;
    }
    list.push_back(Classifier{*cond, act->bits, q, visits});
  }

  /// A bucket-brigade classifier: its conditions (space-separated) and action over 0, 1, # of the
  /// module's message length, its tag, strength, wins and birth tick.
  void bba_row(const Fields& f, std::uint32_t u) {
    auto& list = bba_rules_[u];
    const std::uint8_t bits = std::max(m_.arch.condition_bits(u), m_.arch.modules[u].output_bits);
    if (!numbered(f, 2, list.size())) return;
    BbaClassifier c;
    std::istringstream conds(f[3].first);
    for (std::string one; conds >> one;) {
      const auto cond = BbaCondition::parse(one);
      if (!cond || cond->length != bits) {
        error(n_, f[3].second,
              fmt::format("module '{}' has {}-bit messages: each condition is {} symbols of 0, 1, #, after d: "
                          "when it reads the detectors' message only, i: an internal one only (several "
                          "separated by spaces); \"{}\" does not fit",
                          f[0].first, bits, bits, one));
        return;
      }
      c.conditions.push_back(*cond);
    }
    if (c.conditions.empty()) {
      error(n_, f[3].second, "a classifier has at least one condition");
      return;
    }
    const auto act = Condition::parse(f[4].first);
    if (!act || act->length != bits) {
      error(n_, f[4].second,
            fmt::format("module '{}' has {}-bit messages: an action is {} symbols of 0, 1, #; \"{}\" does not fit",
                        f[0].first, bits, bits, f[4].first));
      return;
    }
    c.action = *act;
    if (f[5].first != "external" && f[5].first != "internal") {
      error(n_, f[5].second, fmt::format("tag must be \"external\" or \"internal\", not \"{}\"", f[5].first));
      return;
    }
    c.external = f[5].first == "external";
    if (!real(f, 6, c.strength, true) || !whole(f, 7, c.wins) || !whole(f, 8, c.born)) return;
    list.push_back(std::move(c));
  }

  /// An XCS macroclassifier: its condition over 0, 1, # and exact action of the module's widths,
  /// p, ε, F, numerosity, experience, action-set size and time stamp; each condition and action once.
  void xcs_row(const Fields& f, std::uint32_t u) {
    auto& list = xcs_rules_[u];
    if (!numbered(f, 2, list.size())) return;
    const auto cond = condition(f, 3, u);
    const auto act = cond ? action(f, 4, u) : std::nullopt;
    if (!act) return;
    XcsClassifier c;
    c.condition = *cond;
    c.action = act->bits;
    std::uint64_t numerosity = 0, experience = 0;
    if (!real(f, 5, c.prediction, false) || !real(f, 6, c.error, true) || !real(f, 7, c.fitness, true) ||
        !whole(f, 8, numerosity) || !whole(f, 9, experience) || !real(f, 10, c.action_set_size, true) ||
        !whole(f, 11, c.time_stamp))
      return;
    if (numerosity < 1 || numerosity > m_.arch.modules[u].xcs.xcs.population) {
      error(n_, f[8].second,
            fmt::format("numerosity must be between 1 and the module's population {}, not {}",
                        m_.arch.modules[u].xcs.xcs.population, numerosity));
      return;
    }
    if (experience > std::numeric_limits<std::uint32_t>::max()) {
      error(n_, f[9].second, fmt::format("experience {} is too large", experience));
      return;
    }
    c.numerosity = static_cast<std::uint32_t>(numerosity);
    c.experience = static_cast<std::uint32_t>(experience);
    if (!seen_[u].emplace(cond->care, cond->bits, act->bits).second) {
      error(n_, f[3].second,
            fmt::format("module '{}' already has a classifier \"{}\" -> \"{}\"; each condition and action "
                        "appear once (a macroclassifier counts its copies in numerosity)",
                        f[0].first, f[3].first, f[4].first));
      return;
    }
    list.push_back(c);
  }

  /// A bucket brigade's books, in whichever of the ledger's three layouts the file has.
  void ledger_row(const Fields& f, std::uint32_t u) {
    BucketBrigade::Ledger& g = ledgers_[u];
    const bool old = ledger_head_ == kOldLedgerHeader;
    const std::size_t deaths = old ? 12 : 13;
    (void)(whole(f, 2, g.ticks) && real(f, 3, g.start, true) && real(f, 4, g.payoff, false) &&
           real(f, 5, g.taxes, true) && real(f, 6, g.to_detectors, true) && real(f, 7, g.born, true) &&
           real(f, 8, g.died, true) && whole(f, 9, g.births[0]) && whole(f, 10, g.births[1]) &&
           whole(f, 11, g.births[2]) && (old || whole(f, 12, g.births[3])) && whole(f, deaths, g.deaths) &&
           (ledger_head_ != kLedgerHeader || real(f, 14, g.shared, false)));
  }

  /// The lists read, as rule bases (a module of rules = "all" must have them all).
  void assemble() {
    SavedRules saved;
    for (auto& [u, list] : rules_) {
      const std::uint8_t cbits = m_.arch.condition_bits(u);
      const std::uint8_t abits = m_.arch.modules[u].output_bits;
      if (m_.arch.modules[u].enumerated() && list.size() != (std::size_t{1} << (cbits + abits))) {
        error(n_, 0,
              fmt::format("module '{}' keeps all {} rules, the file has {}", m_.arch.modules[u].name,
                          std::size_t{1} << (cbits + abits), list.size()));
        continue;
      }
      saved.modules.emplace_back(u, RuleBase::from_rules(cbits, abits, std::move(list)));
    }
    for (auto& [u, list] : bba_rules_) {
      const auto it = ledgers_.find(u);
      saved.bba.push_back({u, std::move(list), it == ledgers_.end() ? std::nullopt : std::optional(it->second)});
    }
    for (auto& [u, list] : xcs_rules_) {
      std::uint64_t micro = 0, stamp = 0;
      for (const auto& c : list) micro += c.numerosity, stamp = std::max(stamp, c.time_stamp);
      const auto it = xcs_clocks_.find(u);
      const std::uint64_t time = it == xcs_clocks_.end() ? stamp : it->second;
      if (micro > m_.arch.modules[u].xcs.xcs.population)
        error(n_, 0,
              fmt::format("module '{}' holds at most population = {} microclassifiers, the file has {}",
                          m_.arch.modules[u].name, m_.arch.modules[u].xcs.xcs.population, micro));
      else if (time < stamp)
        error(n_, 0,
              fmt::format("module '{}' has explore_steps = {}, before its classifiers' last GA time {}",
                          m_.arch.modules[u].name, time, stamp));
      else
        saved.xcs.push_back({u, std::move(list), time});
    }
    if (r_.errors.empty()) r_.value = std::move(saved);
  }

  const std::string& file_;
  const dsl::ScenarioModel& m_;
  dsl::Result<SavedRules> r_;
  std::uint32_t n_ = 0; ///< the line being read, 1-based
  Table table_ = Table::none;
  bool header_ = false;
  std::string_view ledger_head_ = kLedgerHeader;                           ///< which ledger header the file has
  std::map<std::string, std::uint32_t> failed_;                            ///< module name -> line of its first error
  std::map<std::string, std::pair<std::uint32_t, std::uint32_t>> skipped_; ///< -> first skipped line, rows
  std::map<std::uint32_t, std::vector<Classifier>> rules_;
  std::map<std::uint32_t, std::vector<BbaClassifier>> bba_rules_;
  std::map<std::uint32_t, BucketBrigade::Ledger> ledgers_;
  std::map<std::uint32_t, std::vector<XcsClassifier>> xcs_rules_;
  std::map<std::uint32_t, std::uint64_t> xcs_clocks_;
  std::map<std::uint32_t, std::set<std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>>>
      seen_; ///< care, bits, action
};

} // namespace

dsl::Result<SavedRules> load_rules(std::string_view text, const std::string& file, const dsl::ScenarioModel& m) {
  return RuleFileReader(file, m).read(text);
}

dsl::Result<SavedRules> load_rules_file(const std::string& path, const dsl::ScenarioModel& m) {
  std::string error;
  const auto text = dsl::read_text_file(path, dsl::kMaxRulesBytes, error);
  if (!text) return dsl::Result<SavedRules>{std::nullopt, {dsl::Diagnostic::of_file(path, "the rule file " + error)}};
  auto r = load_rules(*text, path, m);
  if (r.value) r.value->sha256 = sha256_hex(*text);
  return r;
}

namespace {

/// The column a rule table's value is in: a Q-learner's q, a bucket brigade's strength, XCS's prediction.
const char* value_column_of(const std::map<std::string, std::size_t>& col) {
  return col.count("strength")  ? "strength"
      : col.count("prediction") ? "prediction"
      : col.count("q_median")   ? "q_median" // a sweep's: the median over its seeds
                                : "q";
}

/// The bits of each condition of a rule table's `condition` field: one string of 0, 1 and #, or
/// (a bucket brigade's) several separated by spaces, each after its tag `d:` or `i:` when it has
/// one. Empty when the field is none of these.
std::vector<std::string> condition_bits(const std::string& field) {
  std::vector<std::string> bits;
  std::istringstream words(field);
  for (std::string w; words >> w;) {
    if (w.size() > 2 && (w.rfind("d:", 0) == 0 || w.rfind("i:", 0) == 0)) w.erase(0, 2);
    if (w.find_first_not_of("01#") != std::string::npos) return {};
    bits.push_back(w);
  }
  return bits;
}

/// Why a row of a rule table cannot be printed: its field count, or a field that is not what its
/// column holds; empty when it is fine.
std::string bad_row(const std::vector<std::pair<std::string, std::size_t>>& v,
                    const std::vector<std::pair<std::string, std::size_t>>& head,
                    const std::map<std::string, std::size_t>& col) {
  if (v.size() != head.size()) return fmt::format("a row has {} fields, the header {}", v.size(), head.size());
  const auto& condition = v[col.at("condition")].first;
  const auto& action = v[col.at("action")].first;
  const bool bba = col.count("strength") != 0; // a bucket brigade's: several conditions, '#' in actions
  if (bba ? condition_bits(condition).empty()
          : condition.empty() || condition.find_first_not_of("01#") != std::string::npos)
    return fmt::format("condition \"{}\" is not a string of 0, 1 and #{}", condition,
                       bba ? " (several separated by spaces, each after d: or i: when it has a tag)" : "");
  if (action.empty() || action.find_first_not_of(bba ? "01#" : "01") != std::string::npos)
    return fmt::format("action \"{}\" is not a string of 0 and 1", action);
  const char* value_column = value_column_of(col);
  const auto& q = v[col.at(value_column)].first;
  char* end = nullptr;
  const double value = std::strtod(q.c_str(), &end);
  if (q.empty() || end != q.c_str() + q.size() || !std::isfinite(value) || std::fabs(value) > records::kMaxSavedValue)
    return fmt::format("{} \"{}\" is not a finite number within +-1e30", value_column, q);
  const auto& number = v[col.at("classifier")].first;
  if (number.empty() || number.find_first_not_of("0123456789") != std::string::npos)
    return fmt::format("classifier \"{}\" is not a whole number", number);
  return {};
}

} // namespace

std::string print_rule_tables(const std::string& path, std::vector<std::string>& errors, const RuleFilter& filter) {
  for (const char c : filter.condition)
    if (c != '0' && c != '1' && c != '#') {
      errors.push_back(fmt::format("error: --condition '{}' may hold only 0, 1 and #", filter.condition));
      return {};
    }
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  if (fs::is_directory(path)) {
    for (const auto& e : fs::directory_iterator(path)) {
      const std::string name = e.path().filename().string();
      if (name.rfind("rules-", 0) == 0 && e.path().extension() == ".csv") files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    if (files.empty()) errors.push_back(path + ": error: no rules-<module>.csv here (is it a dqlcs run directory?)");
  } else {
    files.emplace_back(path);
  }
  std::string out;
  for (const auto& f : files) {
    std::string error;
    const auto text = dsl::read_text_file(f.string(), dsl::kMaxRulesBytes, error);
    if (!text) {
      errors.push_back(f.string() + ": error: the rule table " + error);
      continue;
    }
    std::istringstream in(*text);
    std::string line;
    std::getline(in, line);
    std::uint32_t line_number = 1; // of `line`
    const bool saved = line == kVersion;
    if (saved)
      while (std::getline(in, line) && (++line_number, line.empty() || line[0] == '#')) {
      }
    auto head = csv_fields(line);
    std::map<std::string, std::size_t> col;
    // The columns of `head`; false when it is not a rule table's (a Q-learner's or a bucket brigade's).
    const auto columns = [&] {
      col.clear();
      for (std::size_t i = 0; i < head.size(); ++i) col[head[i].first] = i;
      for (const char* need : {"classifier", "condition", "action", value_column_of(col)})
        if (!col.count(need)) {
          errors.push_back(fmt::format("{}: error: not a rule table (no '{}' column)", f.string(), need));
          return false;
        }
      return true;
    };
    if (!columns()) return out;
    const std::string stem = f.stem().string();
    const std::string module = saved ? std::string() : stem.rfind("rules-", 0) == 0 ? stem.substr(6) : stem;
    std::string current;
    auto title = [&](const std::string& name) {
      const bool bba = col.count("strength") != 0, xcs = col.count("prediction") != 0;
      const bool sweep = col.count("best_rate") != 0;
      out += fmt::format("\nRule table of module '{}' ({}{})\n", name, f.filename().string(),
                         bba         ? ", Holland's bucket brigade"
                             : xcs   ? ", XCS"
                             : sweep ? ", a sweep's: the median Q over its seeds, and the share of seeds in which "
                                       "the rule was its condition's best"
                                     : "");
      if (xcs)
        out += fmt::format("{:>6}  {:<14} {:>12} {:>10} {:>8} {:>4} {:>7}  {}\n", "#", "binary", "prediction", "error",
                           "fitness", "n", "exp", "interpretation");
      else
        out += fmt::format("{:>6}  {:<14} {:>12} {:>7}  {}\n", "#", "binary",
                           bba         ? "strength"
                               : sweep ? "Q median"
                                       : "Q-value",
                           bba         ? "wins"
                               : sweep ? "best"
                                       : "visits",
                           "interpretation");
    };
    if (!saved) title(module);
    bool books = false; // in a table of ledgers or clocks, not rules
    while (std::getline(in, line)) {
      ++line_number;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.empty()) continue;
      if (saved && (line.rfind("module,learner,ticks,", 0) == 0 || line == kXcsClockHeader)) {
        books = true; // the ledgers and clocks: not rules
        continue;
      }
      if (saved && line.rfind("module,learner,", 0) == 0) { // the bucket brigades' or XCS's table
        books = false;
        head = csv_fields(line);
        if (!columns()) return out;
        current.clear();
        continue;
      }
      if (books) continue;
      const auto v = csv_fields(line);
      auto get = [&](const char* k) {
        return col.count(k) && col.at(k) < v.size() ? v[col.at(k)].first : std::string();
      };
      if (const std::string bad = bad_row(v, head, col); !bad.empty()) {
        errors.push_back(
            fmt::format("{}:{}:1: error: {} (the table is printed up to here)", f.string(), line_number, bad));
        break;
      }
      if (saved && get("module") != current) {
        current = get("module");
        title(current);
      }
      const bool best = get("best") == "1";
      if (filter.best && !col.count("best")) {
        errors.push_back(f.string() +
                         ": error: --best needs a rule table with a 'best' column (a run's rules-<module>.csv)");
        return out;
      }
      if (filter.best && !best) continue;
      const std::string visits = get(col.count("wins")             ? "wins"
                                         : col.count("experience") ? "experience"
                                         : col.count("best_rate")  ? "best_rate"
                                                                   : "visits");
      if (filter.visited && (visits.empty() || visits == "0")) continue;
      if (!filter.condition.empty()) {
        // A bucket brigade's classifier matches when any of its conditions does, its tag aside.
        const auto conds = condition_bits(get("condition"));
        if (conds.front().size() != filter.condition.size()) {
          errors.push_back(
              fmt::format("{}: error: --condition '{}' has {} characters; this module's conditions have {}", f.string(),
                          filter.condition, filter.condition.size(), conds.front().size()));
          return out;
        }
        const auto matches = [&](const std::string& cond) {
          for (std::size_t i = 0; i < cond.size(); ++i)
            if (filter.condition[i] != '#' && filter.condition[i] != cond[i]) return false;
          return cond.size() == filter.condition.size();
        };
        if (std::none_of(conds.begin(), conds.end(), matches)) continue;
      }
      double q = std::strtod(get(value_column_of(col)).c_str(), nullptr);
      std::string interp = get("interpretation");
      if (!get("feeds").empty()) interp += "  -> feeds " + get("feeds");
      if (col.count("prediction")) {
        out += fmt::format("{:>6}{} {:<14} {:>12.2f} {:>10.2f} {:>8.4f} {:>4} {:>7}  {}\n", get("classifier"),
                           best ? " *" : "  ", get("condition") + " " + get("action"), q,
                           std::strtod(get("error").c_str(), nullptr), std::strtod(get("fitness").c_str(), nullptr),
                           get("numerosity"), get("experience"), interp);
        continue;
      }
      out += fmt::format("{:>6}{} {:<14} {:>12.2f} {:>7}  {}\n", get("classifier"), best ? " *" : "  ",
                         get("condition") + " " + get("action"), q, visits, interp);
    }
  }
  if (!out.empty())
    out += "\n* the best rule of its condition: the lowest Q (a Q-learner), the highest strength (a bucket "
           "brigade), the highest fitness (XCS)\n";
  return out;
}

} // namespace dqlcs::app
