#include "dqlcs/app/figures/learning_curve.hpp"

#include "dqlcs/app/figures/charts.hpp"
#include "dqlcs/core/stats.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>

namespace dqlcs::app {
namespace {

/// A labelled line where each session of a plan of several begins.
std::vector<std::pair<double, std::string>> session_dividers(const dsl::ScenarioModel& m) {
  std::vector<std::pair<double, std::string>> dividers;
  if (m.plan.sessions.size() > 1)
    for (std::uint32_t s = 0; s < m.plan.sessions.size(); ++s)
      dividers.emplace_back(m.plan.span(s).first - 0.5, m.plan.sessions[s].name);
  return dividers;
}

/// A run's trials as a learning curve's lines (learning_curve_svg's, and each robot's of a group).
struct CurveSeries {
  Series cycles, average;
  Series timeouts, estops, link_failures; ///< a dot at each trial that ended so (unbinned)
  /// Binned: the share of each bin's trials that ended so, for a panel of their own (a dot at each
  /// of 200 bins would bury the line).
  Series timeout_share, estop_share, link_failure_share;
  bool binned = false;
};

/// Up to kMaxDrawn trials each is drawn; a longer run is drawn in bins of equal size (the mean and
/// the IQR of each bin's cycles), with a bin marked when a trial in it timed out or hit the E-stop.
/// The running mean spans a twentieth of the run, at least 10 trials, within a session. A trial
/// stands at its trial number (a group's robot's, at its group trial).
constexpr std::size_t kMaxDrawn = 400;

CurveSeries curve_series(const std::vector<TrialRecord>& trials) {
  const std::size_t n = trials.size();
  const std::size_t bin = n <= kMaxDrawn ? 1 : (n + 199) / 200;
  const std::size_t window = std::max<std::size_t>(10, n / 20);
  CurveSeries c;
  c.cycles = {bin == 1 ? "cycles a trial" : fmt::format("mean cycles of {} trials (band: their IQR)", bin),
              {},
              "#1f77b4",
              true,
              false};
  c.average = {fmt::format("mean of last {}", window), {}, "#ff7f0e", true, false}; // within the session
  c.binned = bin > 1;
  c.timeouts = {"timeout", {}, "#d62728", false, true};
  c.estops = {"E-stop", {}, "#000000", false, true};
  c.link_failures = {"link failure", {}, "#9467bd", false, true};
  c.timeout_share = {"timeout", {}, "#d62728", true, false};
  c.estop_share = {"E-stop", {}, "#000000", true, false};
  c.link_failure_share = {"link failure", {}, "#9467bd", true, false};
  c.timeout_share.id = "timeout-share"; // its numbers readable from the figure
  c.estop_share.id = "estop-share";
  c.link_failure_share.id = "link-failure-share";
  double sum = 0.0;
  std::size_t session_start = 0;
  std::vector<double> in_bin;
  std::size_t timeout = 0, estop = 0, link_failure = 0; // trials of the bin that ended so
  for (std::size_t i = 0; i < n; ++i) {
    const auto& t = trials[i];
    if (i > 0 && t.session != trials[i - 1].session) {
      session_start = i;
      sum = 0.0;
    }
    const double y = t.result.cycles;
    sum += y;
    if (i >= session_start + window) sum -= trials[i - window].result.cycles;
    in_bin.push_back(y);
    timeout += t.result.outcome == Outcome::timeout ? 1 : 0;
    estop += t.result.outcome == Outcome::estop ? 1 : 0;
    link_failure += t.result.outcome == Outcome::link_failure ? 1 : 0;
    if (in_bin.size() < bin && i + 1 < n) continue;
    // The point of a bin sits at the middle of its trials; a bin of one is the trial itself.
    const double last = t.trial;
    const double x = bin == 1 ? last : (trials[i + 1 - in_bin.size()].trial + last) / 2.0;
    const Summary sm = summarize(in_bin);
    const double mean = bin == 1 ? y : sm.mean;
    c.cycles.points.emplace_back(x, mean);
    if (bin > 1) c.cycles.band.emplace_back(sm.q1, sm.q3);
    c.average.points.emplace_back(x, sum / static_cast<double>(std::min(i - session_start + 1, window)));
    if (c.binned) {
      const double k = static_cast<double>(in_bin.size());
      c.timeout_share.points.emplace_back(x, static_cast<double>(timeout) / k);
      c.estop_share.points.emplace_back(x, static_cast<double>(estop) / k);
      c.link_failure_share.points.emplace_back(x, static_cast<double>(link_failure) / k);
    } else {
      if (timeout > 0) c.timeouts.points.emplace_back(x, mean);
      if (estop > 0) c.estops.points.emplace_back(x, mean);
      if (link_failure > 0) c.link_failures.points.emplace_back(x, mean);
    }
    in_bin.clear();
    timeout = estop = link_failure = 0;
  }
  return c;
}

/// The outcome markers that have points, in the order the legend shows them.
void add_markers(std::vector<Series>& all, const CurveSeries& c) {
  for (const Series* s : {&c.timeouts, &c.estops, &c.link_failures})
    if (!s->points.empty()) all.push_back(*s);
}

/// Whether a share series ever leaves 0 (a panel line for an outcome that never happened is noise).
bool ever(const Series& s) {
  return std::any_of(s.points.begin(), s.points.end(), [](const auto& p) { return p.second > 0.0; });
}

} // namespace

std::vector<std::pair<double, std::string>> cycle_caps(const dsl::ScenarioModel& m) {
  std::vector<std::pair<double, std::string>> caps;
  bool same = true;
  for (const auto& l : m.learning) same = same && l.max_cycles == m.learning.front().max_cycles;
  if (m.learning.empty()) return caps;
  if (same) return {{m.learning.front().max_cycles, fmt::format("cycle cap ({})", m.learning.front().max_cycles)}};
  for (std::size_t s = 0; s < m.learning.size(); ++s)
    caps.emplace_back(m.learning[s].max_cycles,
                      fmt::format("cycle cap of {} ({})", m.plan.sessions[s].name, m.learning[s].max_cycles));
  return caps;
}

std::string learning_curve_svg(const dsl::ScenarioModel& m, const std::vector<TrialRecord>& trials) {
  const CurveSeries c = curve_series(trials);
  std::vector<Series> all{c.cycles, c.average};
  add_markers(all, c);
  const std::string title = fmt::format("{} (seed {}): learning curve", m.name, m.seed);
  const std::string curve =
      line_chart(title, "trial", "cycles to the end of the trial", all, session_dividers(m), false, cycle_caps(m));
  if (!c.binned) return curve;
  std::vector<Series> shares;
  for (const Series* s : {&c.timeout_share, &c.estop_share, &c.link_failure_share})
    if (ever(*s)) shares.push_back(*s);
  if (shares.empty()) return curve;
  return stack_charts({curve,
                       line_chart(title + ": how its trials ended", "trial",
                                  fmt::format("share of the {} trials a point",
                                              c.cycles.points.empty() ? 0 : trials.size() / c.cycles.points.size()),
                                  shares, session_dividers(m))});
}

std::string learning_curves_svg(const dsl::ScenarioModel& m, const std::vector<RobotCurve>& robots) {
  static constexpr std::array<const char*, 6> kColors = {"#1f77b4", "#ff7f0e", "#2ca02c",
                                                         "#8c564b", "#9467bd", "#17becf"};
  // Each robot: its cycles a trial, thin and pale, and its running mean over them, bold, in its
  // colour (no points for the group trials it was down: its lines join across them, under a
  // divider); then every robot's timeouts and E-stops as the robot alone's curve marks them.
  std::vector<Series> lines, means, shares;
  CurveSeries marks;
  bool binned = false;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    CurveSeries c = curve_series(robots[i].trials);
    for (Series* s : {&c.timeout_share, &c.estop_share}) {
      s->name = robots[i].name + ": " + s->name;
      s->color = kColors[i % kColors.size()];
      s->dashed = s == &c.estop_share;
      s->id += "-" + robots[i].name;
      if (ever(*s)) shares.push_back(std::move(*s));
    }
    const std::string color = kColors[i % kColors.size()];
    c.cycles.name = robots[i].name + ": " + c.cycles.name;
    c.cycles.color = color;
    c.cycles.width = 0.7;
    c.cycles.opacity = 0.45;
    c.average.name = robots[i].name + ": " + c.average.name;
    c.average.color = color;
    c.average.width = 2.4;
    binned = binned || c.binned;
    lines.push_back(std::move(c.cycles));
    means.push_back(std::move(c.average));
    if (i == 0) {
      marks.timeouts = c.timeouts;
      marks.estops = c.estops;
      marks.link_failures = c.link_failures;
      for (Series* s : {&marks.timeouts, &marks.estops, &marks.link_failures}) s->points.clear();
    }
    for (auto [from, to] : {std::pair{&c.timeouts, &marks.timeouts}, std::pair{&c.estops, &marks.estops},
                            std::pair{&c.link_failures, &marks.link_failures}})
      to->points.insert(to->points.end(), from->points.begin(), from->points.end());
  }
  std::vector<Series> all = std::move(lines);
  all.insert(all.end(), means.begin(), means.end());
  add_markers(all, marks);
  auto dividers = session_dividers(m);
  for (std::size_t i = 0; i < m.robots.size(); ++i)
    if (const auto& d = m.robots[i].down) dividers.emplace_back(d->first - 0.5, m.robots[i].name + " down");
  const std::string title = fmt::format("{} (seed {}): learning curves of {} robots", m.name, m.seed, robots.size());
  const std::string curves =
      line_chart(title, "group trial", "cycles to the end of the robot's trial", all, dividers, false, cycle_caps(m));
  if (!binned || shares.empty()) return curves;
  return stack_charts({curves,
                       line_chart(title + ": how their trials ended (E-stops dashed)", "group trial",
                                  "share of the trials a point", shares, dividers)});
}

} // namespace dqlcs::app
