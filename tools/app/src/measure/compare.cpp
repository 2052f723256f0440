#include "dqlcs/app/measure/compare.hpp"

#include "dqlcs/app/measure/aliasing.hpp"

#include "dqlcs/app/figures/charts.hpp"
#include "dqlcs/app/output/json.hpp"
#include "dqlcs/app/output/text.hpp"
#include "dqlcs/app/timing/cycle_timing.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace dqlcs::app {
namespace {

const char* const kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};

std::string meaning_of(const std::string& metric, const MetricSettings& s) {
  if (last_n_of(metric) != 0)
    return fmt::format("mean cycles of the final session's last {} trials", last_n_of(metric));
  if (metric == "auc") return "mean cycles over all the final session's trials (the area under its curve)";
  if (metric == "criterion")
    return fmt::format("trials from the run's first, training included, until the final session's running mean of {} "
                       "trials first falls to {} cycles (never: ranked last)",
                       s.window, s.criterion);
  if (metric == "criterion_cycles") return "cycles until the criterion, training included (never: ranked last)";
  if (metric == "relapse") return "1 when the final session ends above twice the criterion after reaching it";
  if (metric == "goal_rate") return "share of the final session's trials that reach the goal";
  if (metric == "estop_rate") return "share of the final session's trials that end on the E-stop";
  if (metric == "total_trials") return "trials in all sessions, training included";
  if (metric == "total_cycles") return "cycles in all sessions, training included";
  if (metric == "total_sim_s") return "simulated robot seconds in all sessions, training included";
  if (const std::string m = aliasing_meaning(metric); !m.empty()) return m;
  return "the seeds.csv column " + metric;
}

/// A difference a − b: infinite where one side never reached what the other did.
std::string difference(double v) {
  if (std::isinf(v)) return v > 0 ? "a never" : "b never";
  return fmt::format("{:.2f}", v);
}

} // namespace

std::vector<double> applicable(const std::vector<double>& values) {
  std::vector<double> out;
  for (const double x : values)
    if (!std::isnan(x)) out.push_back(x);
  return out;
}

std::string metric_text(double v) {
  if (std::isinf(v)) return v > 0 ? "never" : "-never";
  return fmt::format("{:.2f}", v);
}

std::uint32_t last_n_of(const std::string& metric) {
  if (metric.size() <= 4 || metric.rfind("last", 0) != 0) return 0;
  std::uint32_t n = 0;
  const auto [end, ec] = std::from_chars(metric.data() + 4, metric.data() + metric.size(), n);
  return ec == std::errc{} && end == metric.data() + metric.size() ? n : 0;
}

Comparison compare(const std::vector<ScenarioSweep>& sweeps, const SweepSettings& settings, const std::string& metric,
                   std::uint32_t resamples) {
  Comparison c;
  c.metric = metric;
  c.meaning = meaning_of(metric, settings.metrics);
  c.seeds_text = settings.seeds_text;
  for (const auto& s : sweeps) {
    if (std::string note = left_out_note(s); !note.empty()) c.notes.push_back(std::move(note));
    ComparedScenario cs;
    cs.name = s.model.name;
    cs.column = metric_column(s.model, settings.metrics, metric);
    if (cs.column < 0) { // a probe's column, by its seeds.csv name
      const auto& names = s.columns.names;
      const auto it = std::find(names.begin(), names.end(), metric);
      if (it != names.end()) cs.column = static_cast<int>(it - names.begin());
    }
    if (cs.column < 0) throw std::invalid_argument(fmt::format("scenario '{}' has no metric '{}'", cs.name, metric));
    c.higher_is_better = s.columns.higher_is_better[static_cast<std::size_t>(cs.column)];
    cs.values = column_values(s, cs.column);
    c.seeds = cs.values.size();
    c.scenarios.push_back(std::move(cs));
  }
  for (std::size_t i = 0; i < c.scenarios.size(); ++i)
    for (std::size_t j = i + 1; j < c.scenarios.size(); ++j) {
      PairComparison p;
      p.a = i;
      p.b = j;
      const std::vector<double> fa = applicable(c.scenarios[i].values), fb = applicable(c.scenarios[j].values);
      p.test = mann_whitney(fa, fb);
      const double ma = summarize(fa).median, mb = summarize(fb).median;
      p.median_difference = std::isinf(ma) || std::isinf(mb) ? (ma == mb      ? 0.0
                                                                    : ma > mb ? HUGE_VAL
                                                                              : -HUGE_VAL)
                                                             : ma - mb;
      RngStream rng(0, "bootstrap.compare." + c.scenarios[i].name + "." + c.scenarios[j].name);
      p.difference_ci = bootstrap_median_difference_ci(fa, fb, resamples, rng);
      if (p.test.p < 0.05 && p.test.a12 != 0.5) {
        const bool a_higher = p.test.a12 > 0.5;
        p.better_index = a_higher == c.higher_is_better ? i : j;
        p.better = c.scenarios[*p.better_index].name;
      }
      c.pairs.push_back(std::move(p));
    }
  return c;
}

std::string comparison_html(const Comparison& c) {
  std::string html =
      fmt::format("<p><b>{}</b>: {}; {} is better. Over {} seeds.</p>\n<table><tr><th>arm</th><th>n</th>"
                  "<th>median [IQR]</th><th>mean</th></tr>\n",
                  xml_escape(c.metric), xml_escape(c.meaning), c.higher_is_better ? "higher" : "lower", c.seeds);
  for (const auto& s : c.scenarios) {
    const auto values = applicable(s.values);
    const Summary m = summarize(values);
    html +=
        fmt::format("<tr><td>{}</td><td>{}</td><td>{} [{}-{}]</td><td>{}</td></tr>\n", xml_escape(s.name),
                    values.size(), metric_text(m.median), metric_text(m.q1), metric_text(m.q3), metric_text(m.mean));
  }
  html += "</table>\n";
  if (c.pairs.empty()) return html;
  html += "<table><tr><th>a vs b</th><th>median a − b [95% bootstrap]</th><th>U</th><th>p (two-sided)</th>"
          "<th>A12</th><th>better (p &lt; 0.05)</th></tr>\n";
  for (const auto& p : c.pairs)
    html += fmt::format("<tr><td>{} vs {}</td><td>{} [{}, {}]</td><td>{:.1f}</td><td>{}</td><td>{:.3f} ({})</td>"
                        "<td>{}</td></tr>\n",
                        xml_escape(c.scenarios[p.a].name), xml_escape(c.scenarios[p.b].name),
                        difference(p.median_difference), difference(p.difference_ci.lo), difference(p.difference_ci.hi),
                        p.test.u, p_value_text(p.test.p), p.test.a12, a12_magnitude(p.test.a12),
                        p.better.empty() ? "neither" : xml_escape(p.better));
  return html + "</table>\n";
}

std::string format_comparison(const Comparison& c, Format f) {
  std::string out;
  if (f == Format::csv) {
    out = "metric,a,b,n_a,n_b,median_a,median_b,median_difference,difference_ci_lo,difference_ci_hi,u,p,exact,z,a12,"
          "magnitude,better\n";
    for (const auto& p : c.pairs) {
      const auto& a = c.scenarios[p.a];
      const auto& b = c.scenarios[p.b];
      out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", csv_field(c.metric), csv_field(a.name),
                         csv_field(b.name), applicable(a.values).size(), applicable(b.values).size(),
                         csv_number(summarize(applicable(a.values)).median),
                         csv_number(summarize(applicable(b.values)).median), csv_number(p.median_difference),
                         csv_number(p.difference_ci.lo), csv_number(p.difference_ci.hi), p.test.u, p.test.p,
                         p.test.exact ? 1 : 0, p.test.z, p.test.a12, a12_magnitude(p.test.a12), csv_field(p.better));
    }
    return out;
  }
  if (f == Format::json) {
    Json j = {{"format", "dqlcs-compare/1"}, {"metric", c.metric},
              {"meaning", c.meaning},        {"higher_is_better", c.higher_is_better},
              {"seeds", c.seeds_text},       {"seed_count", c.seeds},
              {"scenarios", Json::array()},  {"pairs", Json::array()}};
    for (const auto& sc : c.scenarios) {
      const Summary s = summarize(applicable(sc.values));
      j["scenarios"].push_back(
          {{"name", sc.name}, {"median", json_number(s.median)}, {"q1", json_number(s.q1)}, {"q3", json_number(s.q3)}});
    }
    for (const auto& p : c.pairs)
      j["pairs"].push_back({{"a", c.scenarios[p.a].name},
                            {"b", c.scenarios[p.b].name},
                            {"u", json_number(p.test.u)},
                            {"p", json_number(p.test.p)},
                            {"exact", p.test.exact},
                            {"z", json_number(p.test.z)},
                            {"a12", json_number(p.test.a12)},
                            {"magnitude", a12_magnitude(p.test.a12)},
                            {"median_difference", json_number(p.median_difference)},
                            {"difference_ci", {json_number(p.difference_ci.lo), json_number(p.difference_ci.hi)}},
                            {"better", p.better.empty() ? Json(nullptr) : Json(p.better)}});
    return json_text(j, 1, {"scenarios", "pairs"}); // a scenario, a pair a line
  }
  out = fmt::format("Metric {}: {}; {} is better. Over {} seeds ({}).\n\n", c.metric, c.meaning,
                    c.higher_is_better ? "higher" : "lower", c.seeds, c.seeds_text);
  // Name columns as wide as the longest name (a variant's name is long).
  std::size_t name_w = 24, pair_w = 44;
  for (const auto& s : c.scenarios) name_w = std::max(name_w, s.name.size());
  for (const auto& p : c.pairs)
    pair_w = std::max(pair_w, c.scenarios[p.a].name.size() + 4 + c.scenarios[p.b].name.size());
  out += fmt::format("{:<{}} {:>26}\n", "scenario", name_w, "median [q1-q3]");
  for (const auto& s : c.scenarios) {
    const Summary m = summarize(applicable(s.values));
    out +=
        fmt::format("{:<{}} {:>26}{}\n", s.name, name_w,
                    m.n == 0 ? std::string("none")
                             : fmt::format("{} [{}-{}]", metric_text(m.median), metric_text(m.q1), metric_text(m.q3)),
                    m.n < s.values.size() ? fmt::format("  ({} seeds of {} have it)", m.n, s.values.size()) : "");
  }
  out += fmt::format("\n{:<{}} {:>10} {:>9} {:>6} {:<10} {:>26}  {}\n", "pair (a vs b)", pair_w, "U", "p", "A12",
                     "effect", "median a-b [95% CI]", "verdict (p < 0.05)");
  for (const auto& p : c.pairs) {
    const auto& a = c.scenarios[p.a].name;
    const auto& b = c.scenarios[p.b].name;
    out += fmt::format("{:<{}} {:>10.1f} {:>9} {:>6.3f} {:<10} {:>26}  {}\n", a + " vs " + b, pair_w, p.test.u,
                       p_value_text(p.test.p), p.test.a12, a12_magnitude(p.test.a12),
                       fmt::format("{} [{}, {}]", difference(p.median_difference), difference(p.difference_ci.lo),
                                   difference(p.difference_ci.hi)),
                       p.better.empty() ? "no significant difference" : p.better + " better");
  }
  out +=
      "\nU counts seed pairs (x from a, y from b) with x > y, ties ½; A12 = U / (n_a n_b), so A12 < 0.5 means a's "
      "values "
      "tend to be lower. p: two-sided Mann-Whitney, exact without ties for samples under 50, else normal with tie and "
      "continuity corrections. The interval is a percentile bootstrap.\n";
  for (const auto& n : c.notes) out += n + '\n';
  return out;
}

std::string comparison_svg(const std::vector<ScenarioSweep>& sweeps, const Comparison& c) {
  std::vector<Series> series;
  std::vector<std::pair<double, std::string>> caps; // each final session's cap, once
  for (std::size_t i = 0; i < sweeps.size(); ++i) {
    const auto& s = sweeps[i];
    if (!s.model.learning.empty()) {
      const double cap = s.model.learning.back().max_cycles;
      if (std::none_of(caps.begin(), caps.end(), [&](const auto& level) { return level.first == cap; }))
        caps.emplace_back(cap, fmt::format("cycle cap ({:g})", cap));
    }
    const auto& plan = s.model.plan;
    const auto fin = static_cast<std::uint32_t>(plan.sessions.size() - 1);
    const auto [first, last] = plan.span(fin);
    Series line;
    line.name = first > 1 ? fmt::format("{} ({} training trials)", s.model.name, first - 1) : s.model.name;
    line.color = kPalette[i % std::size(kPalette)];
    for (std::uint32_t t = first; t <= last; ++t) {
      const auto& h = s.curve[t - 1].cycles;
      if (h.n() == 0) continue; // its robot down in every seed at this trial
      line.points.emplace_back(t - first + 1, h.quantile(0.5));
      line.band.emplace_back(h.quantile(0.25), h.quantile(0.75));
    }
    series.push_back(std::move(line));
  }
  return line_chart(fmt::format("Median cycles per trial over {} seeds, IQR shaded ({})", c.seeds, c.metric),
                    "trial of the final session", "cycles (fewer is better)", series, {}, false, caps);
}

} // namespace dqlcs::app
