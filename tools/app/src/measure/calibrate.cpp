#include "dqlcs/app/measure/calibrate.hpp"

#include "dqlcs/app/output/text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dqlcs::app {
namespace {

/// Root mean square of (median simulated Q − printed Q) over the thesis's visited rules of `table`.
std::pair<double, std::size_t> residual_of(const ScenarioSweep& s, const std::vector<ThesisRule>& thesis,
                                           const std::string& table) {
  const ModuleOverSeeds& mod = s.rules.front();
  double sum = 0.0;
  std::size_t n = 0;
  for (const ThesisRule& r : thesis) {
    if (r.table != table || r.q <= 0.0 || r.classifier == 0 || r.classifier > mod.classifiers.size()) continue;
    const double d = mod.classifiers[r.classifier - 1].q_median.value() - r.q;
    sum += d * d;
    ++n;
  }
  return {n == 0 ? 0.0 : std::sqrt(sum / static_cast<double>(n)), n};
}

dsl::ScenarioModel with(const dsl::ScenarioModel& m, double alpha, double gamma) {
  dsl::ScenarioModel out = m;
  for (auto& md : out.arch.modules) {
    md.params.alpha = alpha;
    md.params.gamma = gamma;
  }
  out.name = fmt::format("{}-a{}-g{}", m.name, alpha, gamma);
  return out;
}

} // namespace

const CalibrationPoint& Calibration::best() const {
  return *std::min_element(points.begin(), points.end(),
                           [](const auto& a, const auto& b) { return a.residual < b.residual; });
}

Calibration calibrate(const dsl::ScenarioModel& approach, const dsl::ScenarioModel& locate,
                      const std::vector<ThesisRule>& thesis, const std::vector<double>& alphas,
                      const std::vector<double>& gammas, const std::vector<std::uint64_t>& seeds,
                      const SweepSettings& settings) {
  if (approach.arch.modules.size() != 1 || locate.arch.modules.size() != 1)
    throw std::invalid_argument("calibrate: the approach and locate scenarios each have one learner");
  Calibration c;
  c.alphas = alphas;
  c.gammas = gammas;
  c.seeds = seeds.size();
  const Session& ls = locate.plan.sessions.back();
  for (const auto& b : ls.starts) c.blocks.push_back(locate.world.starts[b.start_index].name);
  // Every grid point's two scenarios in one sweep: the threads share all of them.
  std::vector<dsl::ScenarioModel> models;
  for (const double a : alphas)
    for (const double g : gammas) {
      models.push_back(with(approach, a, g));
      models.push_back(with(locate, a, g));
    }
  SweepSettings st = settings;
  st.bootstrap = 0;
  st.probe = {};
  const std::vector<ScenarioSweep> sweeps = sweep(models, seeds, st);
  for (std::size_t i = 0; i < alphas.size(); ++i)
    for (std::size_t j = 0; j < gammas.size(); ++j) {
      const std::size_t k = 2 * (i * gammas.size() + j);
      CalibrationPoint p;
      p.alpha = alphas[i];
      p.gamma = gammas[j];
      const auto [r63, n63] = residual_of(sweeps[k], thesis, "6.3");
      const auto [r64, n64] = residual_of(sweeps[k + 1], thesis, "6.4");
      c.rules_63 = n63;
      c.rules_64 = n64;
      p.residual_63 = r63;
      p.residual_64 = r64;
      const double n = static_cast<double>(n63 + n64);
      p.residual =
          n == 0 ? 0.0 : std::sqrt((r63 * r63 * static_cast<double>(n63) + r64 * r64 * static_cast<double>(n64)) / n);
      const ScenarioSweep& l = sweeps[k + 1];
      for (const auto& block : c.blocks) {
        const auto& names = l.columns.names;
        const auto it = std::find(names.begin(), names.end(), ls.name + ".settled." + block);
        p.settled.push_back(it == names.end()
                                ? std::nan("")
                                : summarize(column_values(l, static_cast<int>(it - names.begin()))).median);
      }
      c.points.push_back(std::move(p));
    }
  if (c.rules_63 + c.rules_64 == 0) throw std::invalid_argument("calibrate: the thesis tables show no visited rule");
  return c;
}

std::string calibration_csv(const Calibration& c) {
  std::string out = "alpha,gamma,residual,residual_6.3,residual_6.4";
  for (const auto& b : c.blocks) out += "," + csv_field("settled_" + b);
  out += '\n';
  for (const auto& p : c.points) {
    out += fmt::format("{},{},{},{},{}", p.alpha, p.gamma, p.residual, p.residual_63, p.residual_64);
    for (const double s : p.settled) out += "," + csv_number(s);
    out += '\n';
  }
  return out;
}

namespace {

/// The points, best residual first (ties in grid order).
std::vector<const CalibrationPoint*> by_residual(const Calibration& c) {
  std::vector<const CalibrationPoint*> sorted;
  for (const auto& p : c.points) sorted.push_back(&p);
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const auto* x, const auto* y) { return x->residual < y->residual; });
  return sorted;
}

/// The three lines after the table: the best fit, how sharp it is (the range of the points
/// whose residual is within 10% of the best one's), and the settling times at the fit.
std::string fit_lines(const Calibration& c, const char* bullet) {
  const CalibrationPoint& b = c.best();
  double a0 = b.alpha, a1 = b.alpha, g0 = b.gamma, g1 = b.gamma;
  std::size_t near = 0;
  for (const auto& p : c.points)
    if (p.residual <= 1.1 * b.residual) {
      ++near;
      a0 = std::min(a0, p.alpha), a1 = std::max(a1, p.alpha), g0 = std::min(g0, p.gamma), g1 = std::max(g1, p.gamma);
    }
  std::string out = fmt::format("{}best fit: alpha {} gamma {}, residual {:.2f} (Table 6.3 {:.2f}, Table 6.4 {:.2f})\n",
                                bullet, b.alpha, b.gamma, b.residual, b.residual_63, b.residual_64);
  out += fmt::format("{}within 10% of it: {} of {} points, alpha {}-{}, gamma {}-{}\n", bullet, near, c.points.size(),
                     a0, a1, g0, g1);
  out += fmt::format("{}settling at the fit (locate, mean of each block's last 5 trials, median over seeds; Fig. 6.8: "
                     "5, 5, 10):",
                     bullet);
  for (std::size_t i = 0; i < c.blocks.size(); ++i)
    out += fmt::format("{} {} {:.1f}", i == 0 ? "" : ",", c.blocks[i], b.settled[i]);
  return out + "\n";
}

std::string fit_heading(const Calibration& c) {
  return fmt::format("Fit of alpha and gamma to the printed Q-values of Tables 6.3 ({} visited rules) and 6.4 ({}), "
                     "over {} seeds a point; residual: root mean square of (median simulated Q - printed Q).",
                     c.rules_63, c.rules_64, c.seeds);
}

} // namespace

std::string calibration_text(const Calibration& c) {
  const auto sorted = by_residual(c);
  std::string out = fit_heading(c) + "\n\n";
  out += fmt::format("{:>6} {:>6} {:>10} {:>10} {:>10}", "alpha", "gamma", "residual", "Table 6.3", "Table 6.4");
  for (const auto& bl : c.blocks) out += fmt::format("  {:>{}}", "settled, " + bl, 9 + bl.size());
  out += '\n';
  for (std::size_t i = 0; i < std::min<std::size_t>(10, sorted.size()); ++i) {
    const auto& p = *sorted[i];
    out += fmt::format("{:>6} {:>6} {:>10.2f} {:>10.2f} {:>10.2f}", p.alpha, p.gamma, p.residual, p.residual_63,
                       p.residual_64);
    for (std::size_t k = 0; k < p.settled.size(); ++k)
      out += fmt::format("  {:>{}.1f}", p.settled[k], 9 + c.blocks[k].size());
    out += '\n';
  }
  return out + "\n" + fit_lines(c, "");
}

std::string calibration_markdown(const Calibration& c) {
  const auto sorted = by_residual(c);
  std::string out =
      fit_heading(c) + "\n\n" + fit_lines(c, "- ") + "\n| alpha | gamma | residual | Table 6.3 | Table 6.4 |";
  for (const auto& bl : c.blocks) out += " settled, " + bl + " |";
  out += "\n|---|---|---|---|---|";
  for (std::size_t k = 0; k < c.blocks.size(); ++k) out += "---|";
  out += '\n';
  for (std::size_t i = 0; i < std::min<std::size_t>(10, sorted.size()); ++i) {
    const auto& p = *sorted[i];
    out += fmt::format("| {} | {} | {:.2f} | {:.2f} | {:.2f} |", p.alpha, p.gamma, p.residual, p.residual_63,
                       p.residual_64);
    for (const double s : p.settled) out += fmt::format(" {:.1f} |", s);
    out += '\n';
  }
  return out + fmt::format("\nThe ten best of the {} points.\n", c.points.size());
}

std::string calibration_svg(const Calibration& c) {
  const double cell = 46.0, left = 90.0, top = 60.0;
  const double w = left + cell * static_cast<double>(c.gammas.size()) + 150.0;
  const double h = top + cell * static_cast<double>(c.alphas.size()) + 60.0;
  double lo = c.best().residual, hi = lo;
  for (const auto& p : c.points) hi = std::max(hi, p.residual);
  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0:.0f}\" height=\"{1:.0f}\" viewBox=\"0 0 {0:.0f} {1:.0f}\" "
      "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      "<text x=\"{2:.0f}\" y=\"24\" font-size=\"15\">Residual (RMS of median Q - Tables 6.3/6.4) over alpha and "
      "gamma, {3} seeds a point</text>\n",
      w, h, 20.0, c.seeds);
  for (std::size_t i = 0; i < c.alphas.size(); ++i) {
    svg += fmt::format("<text x=\"{:.0f}\" y=\"{:.0f}\" text-anchor=\"end\">alpha {}</text>\n", left - 8,
                       top + cell * (static_cast<double>(i) + 0.5) + 4, c.alphas[i]);
    for (std::size_t j = 0; j < c.gammas.size(); ++j) {
      const CalibrationPoint& p = c.points[i * c.gammas.size() + j];
      // Darker is nearer the thesis: the log of the residual, scaled from the best to the worst.
      const double t = hi > lo ? std::log(p.residual / lo) / std::log(hi / lo) : 0.0;
      const int shade = static_cast<int>(std::lround(40 + 200 * t));
      const bool best = &p == &c.best();
      svg += fmt::format("<rect x=\"{:.0f}\" y=\"{:.0f}\" width=\"{:.0f}\" height=\"{:.0f}\" fill=\"rgb({},{},255)\" "
                         "stroke=\"{}\" stroke-width=\"{}\"><title>alpha {} gamma {}: residual {:.2f}</title></rect>"
                         "<text x=\"{:.0f}\" y=\"{:.0f}\" text-anchor=\"middle\" font-size=\"10\" fill=\"{}\">{:.0f}"
                         "</text>\n",
                         left + cell * static_cast<double>(j), top + cell * static_cast<double>(i), cell - 2, cell - 2,
                         shade, shade, best ? "#d62728" : "none", best ? 3 : 0, p.alpha, p.gamma, p.residual,
                         left + cell * (static_cast<double>(j) + 0.5) - 1,
                         top + cell * (static_cast<double>(i) + 0.5) + 3, t < 0.5 ? "white" : "black", p.residual);
    }
  }
  for (std::size_t j = 0; j < c.gammas.size(); ++j)
    svg += fmt::format("<text x=\"{:.0f}\" y=\"{:.0f}\" text-anchor=\"middle\">{}</text>\n",
                       left + cell * (static_cast<double>(j) + 0.5),
                       top + cell * static_cast<double>(c.alphas.size()) + 16, c.gammas[j]);
  svg += fmt::format("<text x=\"{:.0f}\" y=\"{:.0f}\" text-anchor=\"middle\">gamma</text>\n",
                     left + cell * static_cast<double>(c.gammas.size()) / 2,
                     top + cell * static_cast<double>(c.alphas.size()) + 36);
  svg += fmt::format("<text x=\"{:.0f}\" y=\"{:.0f}\">red frame: best fit</text>\n",
                     left + cell * static_cast<double>(c.gammas.size()) + 12, top + 14);
  return svg + "</svg>\n";
}

} // namespace dqlcs::app
