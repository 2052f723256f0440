#pragma once
// `dqlcs compare`: scenarios against each other on one metric over the same seeds, with a test,
// not a glance (DESIGN §6): pairwise two-sided Mann–Whitney U, the Vargha–Delaney A12 effect
// size and a bootstrap 95% interval of the difference of medians; and a picture of the median
// learning curves with their IQR bands.
#include "dqlcs/app/measure/sweep.hpp"
#include "dqlcs/app/output/format.hpp"

#include "dqlcs/core/stats.hpp"

#include <string>
#include <vector>

namespace dqlcs::app {

struct ComparedScenario {
  std::string name;
  int column = -1;            ///< the metric's seeds.csv column
  std::vector<double> values; ///< over seeds
};

struct PairComparison {
  std::size_t a = 0, b = 0; ///< indices into the scenarios
  MannWhitney test;
  double median_difference = 0.0;          ///< median(a) − median(b)
  Interval difference_ci;                  ///< bootstrap 95%
  std::string better;                      ///< the scenario's name, or "" when p >= 0.05
  std::optional<std::size_t> better_index; ///< the better one's index into the scenarios (nullopt: neither)
};

struct Comparison {
  std::string metric;
  std::string meaning; ///< one line: what the metric measures
  bool higher_is_better = false;
  std::vector<ComparedScenario> scenarios;
  std::vector<PairComparison> pairs; ///< every (i < j)
  std::size_t seeds = 0;
  std::string seeds_text;
  std::vector<std::string> notes; ///< what the text says besides the table (a group robot's trials left out)
};

/// The metric name `metric` in each sweep (see metric_column); throws std::invalid_argument
/// naming the metric when a scenario has no such column.
Comparison compare(const std::vector<ScenarioSweep>& sweeps, const SweepSettings& settings, const std::string& metric,
                   std::uint32_t resamples);

/// A metric's value as tables print it: two decimals, "never" for a criterion never reached.
std::string metric_text(double v);

/// The N of a "lastN" metric name, or 0.
std::uint32_t last_n_of(const std::string& metric);

std::string format_comparison(const Comparison& c, Format f);
/// The same as HTML tables: each scenario's n, median [IQR] and mean; each pair's median
/// difference with its bootstrap interval, U, p, A12 with its magnitude, and which is better.
std::string comparison_html(const Comparison& c);

/// The values a metric has: relapse is NaN where the criterion was never reached, and such seeds
/// take no part in a median or a test.
std::vector<double> applicable(const std::vector<double>& values);

/// Median learning curves with IQR bands, one colour per scenario, over its final session's
/// trials (training sessions are not drawn; the legend says how many there were).
std::string comparison_svg(const std::vector<ScenarioSweep>& sweeps, const Comparison& c);

} // namespace dqlcs::app
