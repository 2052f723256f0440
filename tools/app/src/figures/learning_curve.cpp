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

} // namespace

std::string learning_curve_svg(const dsl::ScenarioModel& m, const std::vector<TrialRecord>& trials) {
  // Up to kMaxDrawn trials each is drawn; a longer run is drawn in bins of equal size (the mean
  // and the IQR of each bin's cycles), with a bin marked when a trial in it timed out or hit the
  // E-stop. The running mean spans a twentieth of the run, at least 10 trials, within a session.
  constexpr std::size_t kMaxDrawn = 400;
  const std::size_t n = trials.size();
  const std::size_t bin = n <= kMaxDrawn ? 1 : (n + 199) / 200;
  const std::size_t window = std::max<std::size_t>(10, n / 20);
  Series cycles{bin == 1 ? "cycles a trial" : fmt::format("mean cycles of {} trials (band: their IQR)", bin),
                {},
                "#1f77b4",
                true,
                false};
  Series average{fmt::format("mean of last {}", window), {}, "#ff7f0e", true, false}; // within the session
  const std::string per = bin == 1 ? "" : "a bin with ";
  Series timeouts{per + (bin == 1 ? "timeout" : "a timeout"), {}, "#d62728", false, true};
  Series estops{per + (bin == 1 ? "E-stop" : "an E-stop"), {}, "#000000", false, true};
  Series link_failures{per + (bin == 1 ? "link failure" : "a link failure"), {}, "#9467bd", false, true};
  double sum = 0.0;
  std::size_t session_start = 0;
  std::vector<double> in_bin;
  bool timeout = false, estop = false, link_failure = false;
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
    timeout = timeout || t.result.outcome == Outcome::timeout;
    estop = estop || t.result.outcome == Outcome::estop;
    link_failure = link_failure || t.result.outcome == Outcome::link_failure;
    if (in_bin.size() < bin && i + 1 < n) continue;
    // The point of a bin sits at its middle trial; a bin of one is the trial itself.
    const double x = bin == 1 ? t.trial : t.trial - (static_cast<double>(in_bin.size()) - 1.0) / 2.0;
    const Summary sm = summarize(in_bin);
    const double mean = bin == 1 ? y : sm.mean;
    cycles.points.emplace_back(x, mean);
    if (bin > 1) cycles.band.emplace_back(sm.q1, sm.q3);
    average.points.emplace_back(x, sum / static_cast<double>(std::min(i - session_start + 1, window)));
    if (timeout) timeouts.points.emplace_back(x, mean);
    if (estop) estops.points.emplace_back(x, mean);
    if (link_failure) link_failures.points.emplace_back(x, mean);
    in_bin.clear();
    timeout = estop = link_failure = false;
  }
  std::vector<Series> all{cycles, average};
  if (!timeouts.points.empty()) all.push_back(timeouts);
  if (!estops.points.empty()) all.push_back(estops);
  if (!link_failures.points.empty()) all.push_back(link_failures);
  return line_chart(fmt::format("{} (seed {}): learning curve", m.name, m.seed), "trial",
                    "cycles to the end of the trial", all, session_dividers(m));
}

std::string learning_curves_svg(const dsl::ScenarioModel& m, const std::vector<RobotCurve>& robots) {
  static constexpr std::array<const char*, 6> kColors = {"#1f77b4", "#ff7f0e", "#2ca02c",
                                                         "#d62728", "#9467bd", "#8c564b"};
  std::vector<Series> lines;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    Series s{robots[i].name, {}, kColors[i % kColors.size()], true, false};
    // No points for the group trials the robot was down: its line joins across them, under a divider.
    for (const auto& [trial, cycles] : robots[i].points) s.points.emplace_back(trial, cycles);
    lines.push_back(std::move(s));
  }
  auto dividers = session_dividers(m);
  for (std::size_t i = 0; i < m.robots.size(); ++i)
    if (const auto& d = m.robots[i].down) dividers.emplace_back(d->first - 0.5, m.robots[i].name + " down");
  return line_chart(fmt::format("{} (seed {}): learning curves of {} robots", m.name, m.seed, robots.size()),
                    "group trial", "cycles to the end of the robot's trial", lines, dividers);
}

} // namespace dqlcs::app
