#include "dqlcs/app/measure/xcs_benchmark.hpp"

#include "dqlcs/app/figures/charts.hpp"
#include "dqlcs/app/measure/threads.hpp"
#include "dqlcs/app/output/text.hpp"
#include "dqlcs/core/xcs_benchmarks.hpp"

#include <fmt/format.h>

#include <atomic>
#include <cmath>
#include <sstream>

namespace dqlcs::app {

std::vector<PublishedPoint> read_published(const std::string& text, const std::string& file, std::string& error) {
  std::vector<PublishedPoint> out;
  std::istringstream in(text);
  std::string line;
  std::uint32_t n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (line.rfind("benchmark,", 0) == 0) continue; // the header
    const auto f = csv_split(line);
    char* end = nullptr;
    PublishedPoint p;
    if (f.size() != 6) {
      error = fmt::format("{}:{}: error: a row has {} fields, not 6 (benchmark,problems,performance,runs,source,note)",
                          file, n, f.size());
      return {};
    }
    p.benchmark = f[0];
    const bool woods = p.benchmark == "woods2";
    if (!woods && p.benchmark != "multiplexer6" && p.benchmark != "multiplexer11" && p.benchmark != "multiplexer20") {
      error = fmt::format("{}:{}: error: unknown benchmark \"{}\" (multiplexer6, multiplexer11, multiplexer20, woods2)",
                          file, n, p.benchmark);
      return {};
    }
    p.problems = std::strtod(f[1].c_str(), &end);
    const bool problems_ok = !f[1].empty() && *end == '\0' && std::isfinite(p.problems) && p.problems >= 0.0;
    p.performance = std::strtod(f[2].c_str(), &end);
    const bool performance_ok = !f[2].empty() && *end == '\0' && std::isfinite(p.performance) &&
        (woods ? p.performance > 0.0 : p.performance >= 0.0 && p.performance <= 1.0);
    if (!problems_ok || !performance_ok || f[4].empty()) {
      error = fmt::format("{}:{}: error: problems must be a number >= 0, performance {}, and the source named", file, n,
                          woods ? "steps to food above 0" : "between 0 and 1 (a share right)");
      return {};
    }
    p.source = f[4];
    out.push_back(std::move(p));
  }
  return out;
}

BenchmarkCurve benchmark_over_seeds(std::string benchmark, const std::vector<std::uint64_t>& seeds,
                                    std::uint32_t problems, std::uint32_t every, unsigned jobs,
                                    const std::function<XcsBenchmarkRun(std::uint64_t seed)>& run) {
  std::vector<XcsBenchmarkRun> runs(seeds.size());
  std::atomic<std::size_t> next{0};
  const auto work = [&] {
    for (std::size_t i = next++; i < seeds.size(); i = next++) runs[i] = run(seeds[i]);
  };
  run_on_threads(jobs, seeds.size(), work);

  BenchmarkCurve c;
  c.benchmark = std::move(benchmark);
  const std::size_t samples = problems / every;
  for (std::size_t k = 0; k < samples; ++k) {
    std::vector<double> perf, macro;
    for (const auto& r : runs) {
      perf.push_back(r.performance[k]);
      macro.push_back(static_cast<double>(r.macroclassifiers[k]));
    }
    c.problems.push_back(static_cast<double>((k + 1) * every));
    c.performance.push_back(summarize(perf));
    c.macroclassifiers.push_back(summarize(macro));
  }
  for (const auto& r : runs) {
    c.solved.push_back(r.solved);
    c.final_performance.push_back(r.performance.empty() ? 0.0 : r.performance.back());
  }
  return c;
}

std::string benchmark_csv(const BenchmarkCurve& c) {
  std::string out = "problem,performance_median,performance_q1,performance_q3,macroclassifiers_median,"
                    "macroclassifiers_q1,macroclassifiers_q3\n";
  for (std::size_t k = 0; k < c.problems.size(); ++k)
    out += fmt::format("{},{},{},{},{},{},{}\n", c.problems[k], csv_number(c.performance[k].median),
                       csv_number(c.performance[k].q1), csv_number(c.performance[k].q3),
                       csv_number(c.macroclassifiers[k].median), csv_number(c.macroclassifiers[k].q1),
                       csv_number(c.macroclassifiers[k].q3));
  return out;
}

std::string benchmark_markdown(const BenchmarkCurve& c, const std::string& text) {
  std::string out = text;
  while (!out.empty() && out.back() == '\n') out.pop_back();
  for (auto& ch : out)
    if (ch == '\n') ch = ' '; // one paragraph
  const bool woods = c.optimum > 0.0;
  out += fmt::format("\n\n| problems | {} | macroclassifiers |\n|---|---|---|\n",
                     woods ? "steps to food, last 50 exploit problems" : "share right, last 50 exploit problems");
  const char* number = woods ? "{:.2f}" : "{:.3f}";
  double next = c.problems.empty() ? 0.0 : c.problems.front(); // the rows: every doubling of the first sample
  for (std::size_t k = 0; k < c.problems.size(); ++k) {
    if (c.problems[k] < next && k + 1 != c.problems.size()) continue;
    while (next <= c.problems[k]) next *= 2.0;
    const auto& p = c.performance[k];
    const auto& m = c.macroclassifiers[k];
    out += fmt::format("| {:.0f} | {} [{}-{}] | {:.0f} [{:.0f}-{:.0f}] |\n", c.problems[k],
                       fmt::format(fmt::runtime(number), p.median), fmt::format(fmt::runtime(number), p.q1),
                       fmt::format(fmt::runtime(number), p.q3), m.median, m.q1, m.q3);
  }
  return out + "\nMedian [IQR] over seeds (type 7).\n";
}

std::string benchmark_svg(const BenchmarkCurve& c, const std::vector<PublishedPoint>& published, std::size_t seeds) {
  Series ours{fmt::format("ours, {} seeds", seeds), {}, "#1f77b4"}; // the median, its IQR as the band
  ours.id = "performance";
  Series macro{"ours: median, IQR", {}, "#2ca02c"};
  macro.id = "macroclassifiers";
  for (std::size_t k = 0; k < c.problems.size(); ++k) {
    ours.points.emplace_back(c.problems[k], c.performance[k].median);
    ours.band.emplace_back(c.performance[k].q1, c.performance[k].q3);
    macro.points.emplace_back(c.problems[k], c.macroclassifiers[k].median);
    macro.band.emplace_back(c.macroclassifiers[k].q1, c.macroclassifiers[k].q3);
  }
  std::vector<Series> performance{ours};
  for (const auto& p : published)
    if (p.benchmark == c.benchmark) {
      // The legend is narrow: the author alone (the source in full is in the data file and benchmark.txt).
      Series s{"published: " + p.source.substr(0, p.source.find(',')), {{p.problems, p.performance}}, "#d62728"};
      s.line = false;
      s.markers = true;
      s.id = "published";
      performance.push_back(std::move(s));
    }
  const bool woods = c.benchmark == "woods2";
  if (woods && c.optimum > 0.0 && !c.problems.empty()) {
    Series best{fmt::format("optimum, {:.2f} steps", c.optimum),
                {{c.problems.front(), c.optimum}, {c.problems.back(), c.optimum}},
                "#7f7f7f"};
    best.dashed = true;
    best.id = "optimum";
    performance.push_back(std::move(best));
  }
  const std::string where =
      woods ? "in Woods2" : "on the " + c.benchmark.substr(std::string("multiplexer").size()) + "-multiplexer";
  return stack_charts(
      {line_chart(fmt::format("XCS {}: {} (last 50 exploit problems)", where, woods ? "steps to food" : "performance"),
                  "problems (explore and exploit)", woods ? "steps to food" : "share right", performance),
       line_chart(fmt::format("XCS {}: population", where), "problems (explore and exploit)", "macroclassifiers",
                  {macro})});
}

} // namespace dqlcs::app
