#include "dqlcs/app/measure/report.hpp"

#include "dqlcs/app/figures/charts.hpp"
#include "dqlcs/app/figures/learning_curve.hpp"
#include "dqlcs/app/measure/compare.hpp"
#include "dqlcs/app/measure/verdicts.hpp"
#include "dqlcs/app/output/text.hpp"
#include "dqlcs/app/timing/cycle_timing.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace dqlcs::app {
namespace {

// The suite, in the order the report uses.
enum Index : std::size_t { kApproach, kLocate, kMonolithic, kHolistic, kModular, kSuite };
const char* const kFiles[kSuite] = {"approach_goal.toml", "locate_goal.toml", "monolithic.toml", "holistic.toml",
                                    "seek_goal_modular.toml"};

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Mean cycles of trials first..last (clipped to the run), NaN when none.
double window_mean(const std::vector<TrialRecord>& t, std::uint32_t first, std::uint32_t last) {
  last = std::min<std::uint32_t>(last, static_cast<std::uint32_t>(t.size()));
  if (first < 1 || first > last) return kNaN;
  return mean_cycles(t, first, last);
}

/// What the claims need beyond the standard metrics, per seed.
class ReportProbe final : public RunProbe {
public:
  ReportProbe(Index kind, std::string reverse) : kind_(kind), reverse_(std::move(reverse)) {}
  static std::vector<std::string> names(Index kind) {
    switch (kind) {
    case kApproach: return {"trial1.cycles", "trial17.cycles", "trial1.reversals"};
    case kLocate: return {"visits.010", "visits.101", "visits.111", "best011.untried", "plateau.q"};
    case kMonolithic: return {"trials1-10.mean", "before_last15.mean", "never_tried_in_visited"};
    case kHolistic:
      return {"trials1-20.timeout_rate", "trials1-20.goals",  "trials1-20.goals_over_25", "trials1-20.mean",
              "trials1-20.goal_rate",    "after20.goal_rate", "after20.goal_mean"};
    default: return {};
    }
  }
  void on_update(const UpdateRecord& r) override {
    if (kind_ == kApproach && r.trial == 1 && r.action == reverse_) ++reversals_;
  }
  std::vector<double> values(const dsl::ScenarioModel& /*m*/, const RunResult& r) override {
    const auto& t = r.trials;
    // Visits are a QLCS's: a bucket-brigade module (--set learner.learner=bba) has none to count.
    if ((kind_ == kLocate || kind_ == kMonolithic) && r.agent->learners()[0].kind() != LearnerKind::qlcs)
      return std::vector<double>(names(kind_).size(), kNaN);
    const auto n = static_cast<std::uint32_t>(t.size());
    switch (kind_) {
    case kApproach:
      return {static_cast<double>(t[0].result.cycles), n >= 17 ? static_cast<double>(t[16].result.cycles) : kNaN,
              static_cast<double>(reversals_)};
    case kLocate: {
      const RuleBase& rb = r.agent->learners()[0].rules();
      std::vector<double> v;
      for (const char* c : {"010", "101", "111"}) {
        double visits = 0;
        for (const auto& rule : rb.rules())
          if (rule.condition.to_string() == c) visits += static_cast<double>(rule.visits);
        v.push_back(visits);
      }
      // 011's best rule (the lowest Q, first on ties) never tried: §6.3.2's "never tested".
      const std::vector<bool> best = best_of_condition(rb);
      double untried = kNaN;
      for (std::size_t i = 0; i < rb.rules().size(); ++i)
        if (best[i] && rb.rules()[i].condition.to_string() == "011") untried = rb.rules()[i].visits == 0 ? 1.0 : 0.0;
      v.push_back(untried);
      double plateau = 0, rules = 0; // Fig. 6.11's plateaus: the rules of 001 and 100 (classifiers 5-8, 17-20)
      for (const auto& rule : rb.rules())
        if (const std::string c = rule.condition.to_string(); c == "001" || c == "100") {
          plateau += rule.q;
          ++rules;
        }
      v.push_back(rules > 0 ? plateau / rules : kNaN);
      return v;
    }
    case kMonolithic: {
      // Actions never tried in a condition the learner did visit (§6.4: "several actions were never tried").
      const RuleBase& rb = r.agent->learners()[0].rules();
      std::map<std::string, std::pair<std::uint64_t, std::uint32_t>> by_condition; // visits, untried
      for (const auto& rule : rb.rules()) {
        auto& c = by_condition[rule.condition.to_string()];
        c.first += rule.visits;
        c.second += rule.visits == 0;
      }
      double untried = 0;
      for (const auto& [cond, c] : by_condition)
        if (c.first > 0) untried += c.second;
      return {window_mean(t, 1, 10), n >= 24 ? window_mean(t, n - 24, n - 15) : kNaN, untried};
    }
    case kHolistic: {
      double timeouts = 0, goals = 0, slow = 0, k = 0;
      for (std::uint32_t i = 0; i < std::min<std::uint32_t>(20, n); ++i, ++k) {
        timeouts += t[i].result.outcome == Outcome::timeout;
        if (t[i].result.outcome == Outcome::goal) {
          ++goals;
          slow += t[i].result.cycles > 25;
        }
      }
      // The rest of the run: the goal rate and the mean cycles of its goal trials ("more often and in less time").
      double later_goals = 0, later_goal_cycles = 0;
      for (std::uint32_t i = 20; i < n; ++i)
        if (t[i].result.outcome == Outcome::goal) {
          ++later_goals;
          later_goal_cycles += t[i].result.cycles;
        }
      const double later = n > 20 ? static_cast<double>(n - 20) : kNaN;
      return {timeouts / k,
              goals,
              slow,
              window_mean(t, 1, 20),
              goals / k,
              later_goals / later,
              later_goals > 0 ? later_goal_cycles / later_goals : kNaN};
    }
    default: return {};
    }
  }

private:
  Index kind_;
  std::string reverse_;
  std::uint32_t reversals_ = 0;
};

std::string pct(double x) { return fmt::format("{:.1f}%", 100.0 * x); }

/// Module 0's classifier index with this condition and action string, in the sweep's layout.
std::optional<std::size_t> classifier_of(const ModuleOverSeeds& mod, const std::string& condition,
                                         const std::string& action, std::uint8_t action_bits) {
  for (std::size_t i = 0; i < mod.layout.size(); ++i)
    if (mod.layout[i].condition.to_string() == condition && bit_string(mod.layout[i].action, action_bits) == action)
      return i;
  return std::nullopt;
}

/// The classifier of `condition` most often best over seeds (first on ties).
std::size_t modal_best(const ModuleOverSeeds& mod, const std::string& condition) {
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < mod.layout.size(); ++i)
    if (mod.layout[i].condition.to_string() == condition &&
        (!best || mod.classifiers[i].best > mod.classifiers[*best].best))
      best = i;
  return best.value_or(0);
}

/// A column of a sweep by its seeds.csv name.
std::vector<double> column(const ScenarioSweep& s, const std::string& name) {
  const auto it = std::find(s.columns.names.begin(), s.columns.names.end(), name);
  if (it == s.columns.names.end()) throw std::logic_error("report: no column " + name + " in " + s.model.name);
  return column_values(s, static_cast<int>(it - s.columns.names.begin()));
}

std::string first_session_name(const ScenarioSweep& s) { return s.model.plan.sessions.front().name; }

/// Shares of seeds listed for a verdict, item by item: "1: 100.0%, 2: ..." in words and
/// {"1": 1, ...} as JSON, and whether every one reaches `at_least`.
struct ShareList {
  std::string separator;
  double at_least = 0.95;
  std::string text = {};
  Json json = Json::object();
  bool all = true;
  void add(const std::string& label, double share) {
    all = all && share >= at_least;
    text += fmt::format("{}{}: {}", text.empty() ? "" : separator, label, pct(share));
    json[label] = json_number(share);
  }
};

struct Judge {
  const std::vector<ScenarioSweep>& sw;
  const std::vector<ThesisRule>& thesis;
  std::vector<Verdict> out;

  void add(Verdict v) { out.push_back(std::move(v)); }

  void monolithic() {
    const ScenarioSweep& s = sw[kMonolithic];
    const auto early = applicable(column(s, "probe.trials1-10.mean"));
    const auto before = applicable(column(s, "probe.before_last15.mean"));
    const auto t = mann_whitney(early, before);
    const Summary a = summarize(early), b = summarize(before);
    const auto n = s.model.plan.trials();
    const bool improved = t.p < 0.05 && t.a12 > 0.5;
    add({"monolithic.flat_until_last_15", "Monolithic", "§6.1, Fig. 6.2",
         "For most of the experiment, it is difficult to find any system improvement. Within the final 15 trials, "
         "however, the system appears to be settling",
         fmt::format("mean cycles of trials 1-10: {}; of trials {}-{} (the ten before the last 15): {}",
                     summary_text(a), n - 24, n - 15, summary_text(b)),
         Json{{"trials_1_10", summary_json(a)}, {"before_last_15", summary_json(b)}},
         mann_whitney_text(t, "trials 1-10", "the ten trials before the last 15"),
         "holds unless trials 1-10 take significantly more cycles (p < 0.05) than the ten trials before the last 15",
         !improved});
    const auto untried = column(s, "probe.never_tried_in_visited");
    double with = 0;
    for (const double x : untried) with += x > 0;
    const double share = with / static_cast<double>(untried.size());
    add({"monolithic.actions_never_tried", "Monolithic", "§6.4",
         "Since there were 16 possible action sequences (4 bits) for each state of the environment, it is quite "
         "possible "
         "that several actions were never tried",
         fmt::format("actions never tried in a visited condition, per seed: {}; seeds with at least one: {}",
                     summary_text(summarize(untried)), pct(share)),
         Json{{"per_seed", summary_json(summarize(untried))}, {"share_of_seeds", json_number(share)}},
         "count over the final rule base of each seed",
         "holds when more than half the seeds leave an action untried in a visited condition", share > 0.5});
  }

  void holistic() {
    const ScenarioSweep& s = sw[kHolistic];
    const auto timeouts = column(s, "probe.trials1-20.timeout_rate");
    const Summary ts = summarize(timeouts);
    add({"holistic.most_early_trials_time_out", "Holistic", "§6.2.1, Fig. 6.3",
         "During the first 20 trials of the experiment, the 50 time step \"time-out\" was invoked during most of the "
         "trials",
         fmt::format("share of trials 1-20 that time out, per seed: {}",
                     fmt::format("{} [{}-{}]", pct(ts.median), pct(ts.q1), pct(ts.q3))),
         summary_json(ts), "median over seeds", "holds when the median share exceeds 50%", ts.median > 0.5});
    double goals = 0, slow = 0;
    for (const double x : column(s, "probe.trials1-20.goals")) goals += x;
    for (const double x : column(s, "probe.trials1-20.goals_over_25")) slow += x;
    const double share = goals > 0 ? slow / goals : kNaN;
    add({"holistic.early_goals_take_over_25_cycles", "Holistic", "§6.2.1, Fig. 6.3",
         "Even in those trials where the robot did reach the goal, more than 25 time steps were always necessary",
         fmt::format("goal trials among trials 1-20, pooled over seeds: {:.0f}; of them taking more than 25 cycles: {}",
                     goals, std::isnan(share) ? "-" : pct(share)),
         Json{{"goal_trials", json_number(goals)}, {"over_25", json_number(slow)}, {"share", json_number(share)}},
         "pooled share", "'always': holds when at least 95% of those goal trials take more than 25 cycles",
         !std::isnan(share) && share >= 0.95});
    const auto early = applicable(column(s, "probe.trials1-20.mean"));
    const auto late = applicable(column(s, first_session_name(s) + ".last20"));
    const auto t = mann_whitney(early, late);
    const Summary a = summarize(early), b = summarize(late);
    const double gain = a.median > 0 ? (a.median - b.median) / a.median : 0.0;
    add({"holistic.marginal_improvement", "Holistic", "§6.2.1, Fig. 6.3",
         "there was some marginal improvement shown by this system",
         fmt::format("mean cycles of trials 1-20: {}; of the last 20: {}; the median falls by {}", summary_text(a),
                     summary_text(b), pct(gain)),
         Json{{"first_20", summary_json(a)}, {"last_20", summary_json(b)}, {"relative_gain", json_number(gain)}},
         mann_whitney_text(t, "trials 1-20", "the last 20 trials"),
         "'marginal': holds when the last 20 take significantly fewer cycles (p < 0.05) and the median falls by less "
         "than 25%",
         t.p < 0.05 && t.a12 > 0.5 && gain < 0.25});
    const auto rate_early = applicable(column(s, "probe.trials1-20.goal_rate"));
    const auto rate_late = applicable(column(s, "probe.after20.goal_rate"));
    const auto rt = mann_whitney(rate_late, rate_early);
    add({"holistic.finds_goal_more_often_later", "Holistic", "§6.2.1, Fig. 6.3",
         "Throughout the remainder of the experiment, the robot was able to find the goal more often",
         fmt::format("goal rate of trials 1-20: {}; of trials 21-80: {}", summary_text(summarize(rate_early), 2),
                     summary_text(summarize(rate_late), 2)),
         Json{{"trials_1_20", summary_json(summarize(rate_early))},
              {"trials_21_80", summary_json(summarize(rate_late))}},
         mann_whitney_text(rt, "trials 21-80", "trials 1-20"),
         "holds when the later trials' goal rate is significantly higher (p < 0.05)", rt.p < 0.05 && rt.a12 > 0.5});
  }

  void approach() {
    const ScenarioSweep& s = sw[kApproach];
    const auto t1 = applicable(column(s, "probe.trial1.cycles"));
    const auto t17 = applicable(column(s, "probe.trial17.cycles"));
    const auto t = mann_whitney(t17, t1);
    add({"approach.trial17_faster_than_trial1", "Approach", "§6.2.2.1, Fig. 6.6",
         "There is a noticeable improvement in the speed at which the goal state is found between the Trial #1 and "
         "Trial #17",
         fmt::format("cycles of trial 1: {}; of trial 17: {}", summary_text(summarize(t1)),
                     summary_text(summarize(t17))),
         Json{{"trial_1", summary_json(summarize(t1))}, {"trial_17", summary_json(summarize(t17))}},
         mann_whitney_text(t, "trial 17", "trial 1"), "holds when trial 17 takes significantly fewer cycles (p < 0.05)",
         t.p < 0.05 && t.a12 < 0.5});
    const auto rev = column(s, "probe.trial1.reversals");
    double with = 0;
    for (const double x : rev) with += x > 0;
    const double share = with / static_cast<double>(rev.size());
    add({"approach.reverses_in_first_trials", "Approach", "§6.2.2.1, Fig. 6.6",
         "The robot was actually backing up during several of the time steps of Trial 1",
         fmt::format("'reverse slow' chosen in trial 1: {} times per seed; seeds that reverse at least once: {}",
                     summary_text(summarize(rev)), pct(share)),
         Json{{"per_seed", summary_json(summarize(rev))}, {"share_of_seeds", json_number(share)}},
         "count of the learner's choices in trial 1", "holds when more than half the seeds reverse in trial 1",
         share > 0.5});
    {
      const ModuleOverSeeds& mod = s.rules.front();
      const double n = static_cast<double>(s.seeds.size());
      ShareList never{", "};
      for (std::size_t i = 0; i < std::min<std::size_t>(8, mod.classifiers.size()); ++i)
        never.add(std::to_string(i + 1), static_cast<double>(mod.classifiers[i].never_tried) / n);
      add({"approach.rules_1_to_8_never_used", "Approach", "§6.3.1, Table 6.3",
           "the robot was physically unable to be 0 units away from the goal (condition 000). Therefore, we may "
           "disregard classifiers 1-4. Classifiers 5-8 are the rules for the goal state ... no action was ever taken "
           "from this state",
           "seeds in which each of rules 1-8 was never chosen: " + never.text, never.json,
           "visits in each seed's final rule base",
           "holds when each of rules 1-8 is never chosen in at least 95% of seeds", never.all});
    }
    rules_6_3();
  }

  void rules_6_3() {
    const ScenarioSweep& s = sw[kApproach];
    const ModuleOverSeeds& mod = s.rules.front();
    const auto bits = s.model.arch.modules[mod.module].output_bits;
    const double n = static_cast<double>(s.seeds.size());
    std::string text;
    Json json = Json::object();
    bool all_modal = true;
    std::size_t inside = 0, ranges = 0;
    std::string q_text;
    Json q_json = Json::array();
    for (const ThesisRule& r : thesis) {
      if (r.table != "6.3") continue;
      const auto range = static_cast<std::uint32_t>(std::stoul(r.condition, nullptr, 2));
      if (range < 2) continue;
      // The thesis's best rule of the condition: its lowest printed Q.
      const ThesisRule* best = nullptr;
      for (const ThesisRule& o : thesis)
        if (o.table == "6.3" && o.condition == r.condition && (best == nullptr || o.q < best->q)) best = &o;
      if (best != &r) continue;
      const auto idx = classifier_of(mod, r.condition, r.action, bits);
      if (!idx) continue;
      const auto& c = mod.classifiers[*idx];
      const bool modal = modal_best(mod, r.condition) == *idx;
      all_modal = all_modal && modal;
      text += fmt::format("{}range {}: {}", text.empty() ? "" : "; ", range, pct(static_cast<double>(c.best) / n));
      json[std::to_string(range)] = json_number(static_cast<double>(c.best) / n);
      const bool in = c.q1.value() <= r.q && r.q <= c.q3.value();
      inside += in;
      ++ranges;
      q_text += fmt::format("{}range {}: thesis {:.2f}, ours {:.1f} [{:.1f}-{:.1f}]", q_text.empty() ? "" : "; ", range,
                            r.q, c.q_median.value(), c.q1.value(), c.q3.value());
      q_json.push_back({{"range", range},
                        {"thesis", json_number(r.q)},
                        {"median", json_number(c.q_median.value())},
                        {"q1", json_number(c.q1.value())},
                        {"q3", json_number(c.q3.value())},
                        {"inside_iqr", in}});
    }
    add({"approach.forward_fast_best_at_ranges_2_to_7", "Approach", "§6.3.1, Table 6.3",
         "for each input state the system learned that the best action was the \"move forward fast\" action",
         "seeds in which the thesis's best rule (forward fast) is the best of its range: " + text, json,
         "share of seeds, from each seed's final rule base (best = lowest Q of the condition, first on ties)",
         "holds when, at every range 2-7, the thesis's best rule is the most frequent best rule over seeds",
         all_modal && ranges == 6});
    add({"approach.q_levels_of_fig_6_10", "Approach", "§6.3.1, Fig. 6.10, Table 6.3",
         "the Q-values of the best rules at ranges 2-7: 13.97, 22.85, 31.20, 40.86, 49.47, 50.73",
         fmt::format(
             "best-rule Q, median [IQR] over seeds (P2 estimates): {}; thesis value inside our IQR at {} of {} ranges",
             q_text, inside, ranges),
         q_json, "the thesis's printed value against the quartiles over seeds",
         "holds when the thesis's value lies within the IQR over seeds at every range",
         ranges == 6 && inside == ranges});
  }

  void locate() {
    const ScenarioSweep& s = sw[kLocate];
    const std::string sess = first_session_name(s);
    const struct {
      const char* block;
      double thesis;
      const char* words;
    } settles[] = {{"left sees", 5,
                    "in each of the first two starting positions, the time required to reach the goal state "
                    "settles to the same value (5 time steps)"},
                   {"right sees", 5,
                    "in each of the first two starting positions, the time required to reach the goal state "
                    "settles to the same value (5 time steps)"},
                   {"behind", 10,
                    "From this new starting position, the robot learns that the best course of action requires "
                    "approximately 10 time steps"}};
    for (const auto& b : settles) {
      const auto values = applicable(column(s, fmt::format("{}.settled.{}", sess, b.block)));
      const Summary v = summarize(values);
      const bool holds = std::abs(v.median - b.thesis) <= 0.3 * b.thesis;
      std::string id = b.block;
      std::replace(id.begin(), id.end(), ' ', '_');
      RngStream rng(0, "bootstrap.claim.locate.settles." + id);
      const Interval ci = bootstrap_median_ci(values, 2000, rng);
      add({"locate.settles." + id, "Locate", "§6.2.2.2, Fig. 6.8", b.words,
           fmt::format("mean cycles of the last 5 trials of the '{}' block: {} (thesis: {:.0f})", b.block,
                       summary_text(v), b.thesis),
           with_median_ci(summary_json(v), ci),
           fmt::format("median over seeds; its 95% bootstrap interval [{:.2f}, {:.2f}] (2000 resamples)", ci.lo, ci.hi),
           fmt::format("'about': holds when the median is within 30% of the thesis's value ({:.1f}-{:.1f}), the "
                       "tolerance declared for chapter 6's 'about': the thesis reads each value off one run's plot, "
                       "so an interval from 1000 seeds would ask for more than it claims",
                       0.7 * b.thesis, 1.3 * b.thesis),
           holds});
    }
    const ModuleOverSeeds& mod = s.rules.front();
    const auto bits = s.model.arch.modules[mod.module].output_bits;
    const double n = static_cast<double>(s.seeds.size());
    for (const char* cond : {"001", "100", "110", "000"}) {
      const ThesisRule* best = nullptr;
      for (const ThesisRule& o : thesis)
        if (o.table == "6.4" && o.condition == cond && (best == nullptr || o.q < best->q)) best = &o;
      if (best == nullptr) continue;
      const auto idx = classifier_of(mod, best->condition, best->action, bits);
      if (!idx) continue;
      const std::size_t modal = modal_best(mod, cond);
      std::string shares;
      Json json = Json::object();
      for (std::size_t i = 0; i < mod.layout.size(); ++i)
        if (mod.layout[i].condition.to_string() == cond) {
          const std::string label = s.model.arch.modules[mod.module].actions->label(mod.layout[i].action);
          shares += fmt::format("{}{} {}", shares.empty() ? "" : ", ", label,
                                pct(static_cast<double>(mod.classifiers[i].best) / n));
          json[label] = json_number(static_cast<double>(mod.classifiers[i].best) / n);
        }
      add({fmt::format("locate.best_rule.{}", cond), "Locate", "§6.3.2, Table 6.4",
           fmt::format("best rule for {}: \"{}\" (rule {}, Q {:.2f}, the lowest of its condition in Table 6.4)", cond,
                       best->interpretation, best->classifier, best->q),
           "seeds in which each action is the best of the condition: " + shares, json,
           "share of seeds, from each seed's final rule base",
           "holds when the thesis's best rule is the most frequent best rule", modal == *idx});
    }
    ShareList unused{"; "};
    for (const char* cond : {"010", "101", "111"}) {
      const auto v = column(s, std::string("probe.visits.") + cond);
      double never = 0;
      for (const double x : v) never += x == 0;
      unused.add(cond, never / static_cast<double>(v.size()));
    }
    add({"locate.conditions_never_used", "Locate", "§6.3.2, Table 6.4",
         "The inputs of 101 and 111 ... fall into this category ... because an input of 010 signified that the goal "
         "had been "
         "reached, none of the rules with this condition (rules 9-12) were ever used",
         "seeds in which no rule of the condition was ever used: " + unused.text, unused.json,
         "visits of the condition's rules in each seed's final rule base",
         "holds when, for each of the three conditions, at least 95% of seeds never use it", unused.all});
    {
      const auto v = applicable(column(s, "probe.best011.untried"));
      double untried = 0;
      for (const double x : v) untried += x;
      const double share = v.empty() ? kNaN : untried / static_cast<double>(v.size());
      add({"locate.best_rule_011_never_tested", "Locate", "§6.3.2, Table 6.4",
           "for the input condition 011 ... the rule with the lowest Q-value (rule 13) has a Q-value of zero, "
           "indicating that it was never tested by the system",
           fmt::format("seeds in which 011's best rule (its lowest Q) was never chosen: {}", pct(share)),
           Json{{"share_of_seeds", json_number(share)}}, "each seed's final rule base",
           "holds when 011's best rule was never chosen in more than half the seeds", share > 0.5});
    }
    // The plateaus' level in each seed (the mean Q of classifiers 5-8 and 17-20), judged by its level and its
    // spread over seeds: exact quartiles of every seed's value.
    const Summary plateau = summarize(applicable(column(s, "probe.plateau.q")));
    add({"locate.plateaus_near_q_150", "Locate", "§6.3.2, Fig. 6.11",
         "these two conditions are represented by the plateaus for classifiers 5-8 and 17-20. Both of these plateaus "
         "are located in the 150 Q-value area",
         fmt::format("per seed, the mean Q of classifiers 5-8 and 17-20: {} over seeds", summary_text(plateau)),
         summary_json(plateau), "median and IQR over seeds (type 7) of each seed's plateau level",
         "'in the 150 area': holds when 150 lies inside the IQR of the seeds' plateau levels",
         plateau.q1 <= 150.0 && 150.0 <= plateau.q3});
  }

  void architectures(const std::vector<Comparison>& comps) {
    const auto pair_of = [&](const Comparison& c, const std::string& a, const std::string& b) -> const PairComparison* {
      for (const auto& p : c.pairs)
        if ((c.scenarios[p.a].name == a && c.scenarios[p.b].name == b) ||
            (c.scenarios[p.a].name == b && c.scenarios[p.b].name == a))
          return &p;
      return nullptr;
    };
    const std::string mono = sw[kMonolithic].model.name, hol = sw[kHolistic].model.name, mod = sw[kModular].model.name;
    const auto entry = [&](const Comparison& c, const std::string& winner, const std::string& loser,
                           const std::string& id, const std::string& source, const std::string& words) {
      const PairComparison* p = pair_of(c, winner, loser);
      if (p == nullptr) return;
      const auto& A = c.scenarios[p->a];
      const auto& B = c.scenarios[p->b];
      add({id, "Architectures", source, words,
           fmt::format("{}: {} {}, {} {} ({})", c.metric, A.name, summary_text(summarize(A.values), 2), B.name,
                       summary_text(summarize(B.values), 2), c.meaning),
           pair_json(c.metric, A.name, summarize(A.values), B.name, summarize(B.values), p->test, p->difference_ci),
           mann_whitney_text(p->test, A.name.c_str(), B.name.c_str()),
           fmt::format("holds when {} is significantly better (p < 0.05)", winner), p->better == winner});
    };
    const char* const efficient = "the distributed architecture using modular shaping is more time efficient than a "
                                  "distributed architecture using holistic shaping or a monolithic architecture";
    for (const auto& c : comps) {
      const bool robot_time = c.metric == "total_sim_s"; // §7: "time efficient", in the robot's simulated time
      if (c.metric == "last20") {
        entry(c, mono, hol, "architectures.monolithic_better_than_holistic", "§6.4",
              "the monolithic system did outperform the DOL system that used holistic shaping");
        entry(c, mod, hol, "architectures.modular_better_than_holistic", "§6.4, Figs. 6.3, 6.9",
              "the DQLCS with modular shaping was best suited for this problem");
      } else {
        entry(c, mod, hol, "architectures.modular_better_than_holistic." + c.metric, robot_time ? "§7" : "§6.4, §7",
              robot_time ? efficient
                         : "the DQLCS with modular shaping far outperformed the DQLCS with holistic shaping");
      }
      entry(c, mod, mono, "architectures.modular_better_than_monolithic." + c.metric,
            robot_time ? "§7" : "§6.4, §7, Figs. 6.2, 6.9",
            robot_time ? efficient
                       : "we can definitely see that the DQLCS with modular shaping was best suited for this problem");
    }
  }
};

// ------------------------------------------------------------------ figures

const char* const kBlue = "#1f77b4";

std::string curve_figure(const ScenarioSweep& s, const std::string& figure) {
  const auto& m = s.model;
  Series band{"median over seeds, IQR shaded", {}, kBlue, true, false};
  band.id = "median";
  for (std::size_t t = 0; t < s.curve.size(); ++t) {
    const auto& h = s.curve[t].cycles;
    if (h.n() == 0) continue; // its robot down in every seed at this trial
    band.points.emplace_back(static_cast<double>(t + 1), h.quantile(0.5));
    band.band.emplace_back(h.quantile(0.25), h.quantile(0.75));
  }
  Series example{fmt::format("seed {}", s.seeds.front()), {}, "#888888", true, false};
  example.width = 0.8;
  example.id = fmt::format("seed-{}", s.seeds.front());
  for (std::size_t t = 0; t < s.example_cycles.size(); ++t)
    if (s.example_cycles[t] != kTrialLeftOut)
      example.points.emplace_back(static_cast<double>(t + 1), s.example_cycles[t]);
  std::vector<std::pair<double, std::string>> dividers;
  for (std::uint32_t k = 0; k < m.plan.sessions.size(); ++k) {
    const std::uint32_t first = m.plan.span(k).first;
    const auto& blocks = m.plan.sessions[k].starts;
    const std::string session = m.plan.sessions.size() > 1 ? m.plan.sessions[k].name : "";
    for (const auto& b : blocks) {
      const std::string block = blocks.size() > 1 ? m.world.starts[b.start_index].name : "";
      if (b.first == 1 && !session.empty())
        dividers.emplace_back(first - 0.5, block.empty() ? session : session + ": " + block);
      else if (!block.empty())
        dividers.emplace_back(first + b.first - 1.5, block);
    }
  }
  return line_chart(fmt::format("{} ({}): cycles per trial over {} seeds", figure, m.name, s.seeds.size()), "trial",
                    "cycles to the end of the trial (fewer is better)", {band, example}, dividers, false,
                    cycle_caps(m));
}

std::string q_figure(const ScenarioSweep& s, const std::vector<ThesisRule>& thesis, const std::string& table,
                     const std::string& figure) {
  const ModuleOverSeeds& mod = s.rules.front();
  Series q{"median Q over seeds, IQR shaded", {}, kBlue, true, true};
  q.id = "q-median";
  Series best{"best of its condition in most seeds", {}, "#2ca02c", false, true};
  best.id = "modal-best";
  Series printed{"thesis (Table " + table + ")", {}, "#d62728", true, true};
  printed.id = "thesis";
  printed.dashed = true;
  for (std::size_t i = 0; i < mod.layout.size(); ++i) {
    const auto& c = mod.classifiers[i];
    const double x = static_cast<double>(i + 1);
    q.points.emplace_back(x, c.q_median.value());
    q.band.emplace_back(c.q1.value(), c.q3.value());
    if (modal_best(mod, mod.layout[i].condition.to_string()) == i && c.best > 0)
      best.points.emplace_back(x, c.q_median.value());
  }
  for (const ThesisRule& r : thesis)
    if (r.table == table) printed.points.emplace_back(r.classifier, r.q);
  return line_chart(
      fmt::format("{} ({}): Q-value by classifier number over {} seeds", figure, s.model.name, s.seeds.size()),
      "classifier number", "Q (estimated cost to go; lower is better)", {q, best, printed});
}

std::string rules_table_html(const ScenarioSweep& s, const std::vector<ThesisRule>& thesis, const std::string& table) {
  const ModuleOverSeeds& mod = s.rules.front();
  const auto bits = s.model.arch.modules[mod.module].output_bits;
  const double n = static_cast<double>(s.seeds.size());
  std::string html = "<table><tr><th>#</th><th>condition action</th><th>interpretation</th><th>best in % of seeds</th>"
                     "<th>never tried</th><th>Q median [IQR]</th><th>thesis Q</th></tr>\n";
  for (std::size_t i = 0; i < mod.layout.size(); ++i) {
    const auto& c = mod.classifiers[i];
    const auto& rule = mod.layout[i];
    std::string printed = "-";
    for (const ThesisRule& r : thesis)
      if (r.table == table && r.classifier == i + 1) printed = fmt::format("{:.2f}", r.q);
    const bool modal = modal_best(mod, rule.condition.to_string()) == i && c.best > 0;
    html +=
        fmt::format("<tr{}><td>{}</td><td>{} {}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.1f} "
                    "[{:.1f}-{:.1f}]</td><td>{}</td></tr>\n",
                    modal ? " class=\"best\"" : "", i + 1, rule.condition.to_string(), bit_string(rule.action, bits),
                    xml_escape(s.model.interpretation(mod.module, rule.condition.bits, rule.action)),
                    pct(static_cast<double>(c.best) / n), pct(static_cast<double>(c.never_tried) / n),
                    c.q_median.value(), c.q1.value(), c.q3.value(), printed);
  }
  return html + "</table>\n";
}

} // namespace

std::optional<Report> run_report(const ReportSettings& settings, std::vector<std::string>& errors) {
  std::vector<dsl::ScenarioModel> models;
  for (const char* f : kFiles) {
    const std::string path = settings.scenarios_dir + "/" + f;
    auto r = dsl::load_scenario_file(path, settings.overrides);
    for (const auto& e : r.errors) errors.push_back(e.to_string());
    if (r.ok()) models.push_back(std::move(*r.value));
  }
  if (!errors.empty()) return std::nullopt;
  return chapter6_report(std::move(models), settings.scenarios_dir + "/thesis-tables.csv", settings, errors);
}

const std::vector<std::string>& chapter6_suite() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const char* f : kFiles) v.emplace_back(std::string(f).substr(0, std::string(f).size() - 5)); // no ".toml"
    return v;
  }();
  return names;
}

std::optional<Report> chapter6_report(std::vector<dsl::ScenarioModel> models, const std::string& thesis_tables,
                                      const ReportSettings& settings, std::vector<std::string>& errors) {
  if (models.size() != kSuite) throw std::invalid_argument("report: chapter 6 has five scenarios");
  Report rep;
  rep.thesis_rules = read_thesis_rules(thesis_tables, errors);
  if (!errors.empty()) return std::nullopt;

  SweepSettings st;
  st.jobs = settings.jobs;
  st.bootstrap = settings.bootstrap;
  st.overrides = settings.overrides;
  st.seeds_text = settings.seeds_text;
  st.on_run = settings.on_run;
  std::map<std::string, Index> kind;
  for (std::size_t i = 0; i < models.size(); ++i) kind[models[i].name] = static_cast<Index>(i);
  st.probe = [&kind](const dsl::ScenarioModel& m) {
    const Index k = kind.at(m.name);
    ProbeSpec spec;
    spec.names = ReportProbe::names(k);
    if (spec.names.empty()) return spec;
    std::string reverse;
    const ModuleDef& md = m.arch.modules[0];
    if (md.actions)
      for (std::uint32_t a = 0; a < (1U << md.output_bits); ++a)
        if (md.actions->label(a) == "reverse slow") reverse = bit_string(a, md.output_bits);
    spec.make = [k, reverse] { return std::make_unique<ReportProbe>(k, reverse); };
    return spec;
  };
  rep.sweeps = sweep(models, settings.seeds, st);
  for (const auto i : {kApproach, kLocate})
    if (rep.sweeps[i].rules.empty()) {
      errors.push_back(rep.sweeps[i].model.file + ": error: the report needs its learner to enumerate every rule");
      return std::nullopt;
    }

  const std::vector<ScenarioSweep> archs = {rep.sweeps[kMonolithic], rep.sweeps[kHolistic], rep.sweeps[kModular]};
  std::vector<Comparison> comps;
  for (const char* metric : {"last20", "auc", "criterion", "total_cycles", "total_sim_s"})
    comps.push_back(compare(archs, st, metric, 2000));

  Judge judge{rep.sweeps, rep.thesis_rules, {}};
  judge.monolithic();
  judge.holistic();
  judge.approach();
  judge.locate();
  judge.architectures(comps);
  rep.verdicts = std::move(judge.out);

  // ---- files
  auto& files = rep.files;
  std::size_t holding = 0;
  for (const Verdict& v : rep.verdicts) holding += v.holds;
  const std::string verdicts =
      verdicts_json(rep.verdicts, {{"seeds", settings.seeds_text}, {"seed_count", settings.seeds.size()}});
  const std::string verdicts_table = verdicts_csv(rep.verdicts);
  files.emplace_back("verdicts.json", verdicts);
  files.emplace_back("data/verdicts.csv", verdicts_table);
  files.emplace_back("summary.md",
                     fmt::format("Chapter 6 over seeds {} ({} seeds): **{} of {} claims hold**.\n\n{}",
                                 settings.seeds_text, settings.seeds.size(), holding, rep.verdicts.size(),
                                 verdicts_markdown(rep.verdicts)));
  for (const auto& s : rep.sweeps)
    for (auto& [name, text] : sweep_files(s, st))
      files.emplace_back("data/" + s.model.name + "/" + name, std::move(text));
  files.emplace_back("data/comparisons.csv", comparisons_csv(comps));
  {
    std::ifstream in(thesis_tables, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    files.emplace_back("data/thesis-tables.csv", ss.str());
  }

  struct Figure {
    std::string file, svg, caption;
    bool over_seeds = true;
  };
  // Fig. 6.6 is one seed's paths: approach goal at the first seed, trials 1 and 17.
  dsl::ScenarioModel path_model = rep.sweeps[kApproach].model;
  path_model.set_seed(settings.seeds.front());
  RunSettings path_run;
  path_run.path = true;
  const RunResult paths = run_scenario(path_model, path_run);
  files.emplace_back("data/" + path_model.name + "/path.csv", path_csv(paths.path_points));
  const auto& S = rep.sweeps;
  const auto span_text = [](const ScenarioSweep& s) {
    std::string t;
    for (std::uint32_t k = 0; k < s.model.plan.sessions.size(); ++k) {
      const auto [a, b] = s.model.plan.span(k);
      t += fmt::format("{}session '{}' trials {}-{}", t.empty() ? "" : ", ", s.model.plan.sessions[k].name, a, b);
    }
    return t;
  };
  std::vector<Figure> figures = {
      {"fig-6.2-monolithic.svg", curve_figure(S[kMonolithic], "Fig. 6.2"),
       "Fig. 6.2, the monolithic QLCS (§6.1): " + span_text(S[kMonolithic])},
      {"fig-6.3-holistic.svg", curve_figure(S[kHolistic], "Fig. 6.3"),
       "Fig. 6.3, DOL with holistic shaping (§6.2.1): " + span_text(S[kHolistic])},
      {"fig-6.5-approach.svg", curve_figure(S[kApproach], "Fig. 6.5"),
       "Fig. 6.5, approach goal (§6.2.2.1): " + span_text(S[kApproach])},
      {"fig-6.8-locate.svg", curve_figure(S[kLocate], "Fig. 6.8"),
       "Fig. 6.8, locate goal (§6.2.2.2), start blocks marked: " + span_text(S[kLocate])},
      {"fig-6.9-modular.svg", curve_figure(S[kModular], "Fig. 6.9"),
       "Fig. 6.9, DOL with modular shaping (§6.2.2.3), training sessions included: " + span_text(S[kModular])},
      {"fig-6.10-approach-q.svg", q_figure(S[kApproach], rep.thesis_rules, "6.3", "Fig. 6.10"),
       "Fig. 6.10: the approach rule base's Q-values by classifier number (Table 6.3's order), at the end of each "
       "seed's run"},
      {"fig-6.11-locate-q.svg", q_figure(S[kLocate], rep.thesis_rules, "6.4", "Fig. 6.11"),
       "Fig. 6.11: the locate rule base's Q-values by classifier number (Table 6.4's order), at the end of each seed's "
       "run"},
      {"fig-6.6-approach-paths.svg",
       path_svg(path_model, paths.path_points, {1, 17},
                fmt::format("Fig. 6.6 ({}): paths of trials 1 and 17, seed {}", path_model.name, path_model.seed)),
       fmt::format(
           "Fig. 6.6, paths from the translation experiment (§6.2.2.1): the robot's true position each time its "
           "sensors were read, trials 1 and 17 of seed {}. Data: data/{}/path.csv, every trial.",
           path_model.seed, path_model.name),
       false},
      {"fig-architectures.svg", comparison_svg(archs, comps.front()),
       "The three architectures on the docking task: the final session's trials (modular's 110 training trials are not "
       "drawn)"},
  };
  for (const auto& f : figures) files.emplace_back("figures/" + f.file, f.svg);

  // ---- the page
  std::string html = page_head(fmt::format("dqlcs report: chapter 6 over {} seeds", settings.seeds.size()));
  html += fmt::format(
      "<h1>Chapter 6 over {} seeds</h1>\n"
      "<p>{} runs each of the thesis's five experiments (K. L. Chapman, <i>A Distributed Q-learning Classifier System "
      "for "
      "Task Decomposition in Real Robot Learning Problems</i>) with seeds {} and judges every claim of chapter 6 from "
      "the "
      "runs. Each verdict states the rule it applies. <b>{} of {} claims hold.</b> Cycles: fewer is better.</p>\n",
      settings.seeds.size(), xml_escape(kToolVersion), xml_escape(settings.seeds_text), holding, rep.verdicts.size());
  html += "<table><tr><th>scenario</th><th>file</th><th>SHA-256</th><th>trials</th></tr>\n";
  for (const auto& s : rep.sweeps)
    html += fmt::format("<tr><td>{}</td><td>{}</td><td><code>{}</code></td><td>{}</td></tr>\n",
                        xml_escape(s.model.name), xml_escape(s.model.file), s.sha256, s.model.plan.trials());
  html += "</table>\n";
  if (!settings.overrides.empty()) {
    html += "<p>Overrides:";
    for (const auto& o : settings.overrides) html += " <code>" + xml_escape(o.key + "=" + o.value) + "</code>";
    html += "</p>\n";
  }
  html += "<h2 id=\"verdicts\">Verdicts</h2>\n" + verdicts_table_html(rep.verdicts, "thesis");
  html += "<h2 id=\"architectures\">The three architectures</h2>\n";
  for (const auto& c : comps) html += comparison_html(c);
  html += "<h2 id=\"sweeps\">Every scenario over seeds</h2>\n<pre>" +
      xml_escape(format_sweep(rep.sweeps, st, Format::text)) + "</pre>\n<h2 id=\"figures\">Figures</h2>\n";
  for (const auto& f : figures)
    html += fmt::format("<figure id=\"{}\">\n{}<figcaption>{}{} Data: <code>data/</code>; this figure "
                        "alone: <code>figures/{}</code>.</figcaption>\n</figure>\n",
                        f.file.substr(0, f.file.size() - 4), f.svg, xml_escape(f.caption),
                        f.over_seeds ? " Thin grey: one seed's run." : "", f.file);
  html += "<h2 id=\"rules\">Rule tables over seeds</h2>\n<h3>Table 6.3, approach goal</h3>\n" +
      rules_table_html(S[kApproach], rep.thesis_rules, "6.3") + "<h3>Table 6.4, locate goal</h3>\n" +
      rules_table_html(S[kLocate], rep.thesis_rules, "6.4");
  html += "<p>Highlighted: the rule most often best of its condition. Quartiles of Q over seeds are P2 estimates "
          "(Jain &amp; Chlamtac 1985), so that memory does not grow with the seeds.</p>\n"
          "<h2 id=\"data\">Data</h2>\n<p>Every number on this page is in <code>data/</code>: per scenario "
          "<code>curve.csv</code> (each trial over seeds), <code>seeds.csv</code> (each seed's metrics and the claims' "
          "probes), <code>sweep.json</code>, <code>rules-&lt;module&gt;.csv</code>; <code>comparisons.csv</code>, "
          "<code>verdicts.csv</code> and the thesis's transcribed tables, <code>thesis-tables.csv</code>.</p>\n"
          "</body>\n</html>\n";
  files.insert(files.begin(), {"index.html", html});
  return rep;
}

} // namespace dqlcs::app
