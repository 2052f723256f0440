#pragma once
// `dqlcs calibrate`: recover the α and γ the thesis never states from the Q-values it printed.
// Tables 6.3 and 6.4 (scenarios/thesis/thesis-tables.csv) give every Q of the approach and
// locate rule bases after their experiments. For each (α, γ) of a grid, the two experiments run
// over many seeds; a point's residual is the root mean square, over the rules the thesis shows
// as visited (printed Q > 0), of (median simulated Q − printed Q). The locate experiment's
// settling times at the fit are set beside Fig. 6.8's (5, 5 and 10 cycles).
#include "dqlcs/app/measure/report.hpp"
#include "dqlcs/app/measure/sweep.hpp"

#include "dqlcs/dsl/scenario.hpp"

#include <string>
#include <utility>
#include <vector>

namespace dqlcs::app {

struct CalibrationPoint {
  double alpha = 0.0, gamma = 0.0;
  double residual = 0.0;                       ///< both tables' rules together
  double residual_63 = 0.0, residual_64 = 0.0; ///< Table 6.3 (approach), Table 6.4 (locate) alone
  std::vector<double> settled;                 ///< locate's settled means (median over seeds), per start block
};

struct Calibration {
  std::vector<double> alphas, gammas;
  std::vector<CalibrationPoint> points;   ///< alpha-major: points[i * gammas.size() + j]
  std::vector<std::string> blocks;        ///< locate's start blocks, as in `settled`
  std::size_t rules_63 = 0, rules_64 = 0; ///< the rules each residual is over
  std::size_t seeds = 0;
  [[nodiscard]] const CalibrationPoint& best() const;
};

/// `approach` and `locate` are the two thesis scenarios (with [learner] alpha and gamma keys).
Calibration calibrate(const dsl::ScenarioModel& approach, const dsl::ScenarioModel& locate,
                      const std::vector<ThesisRule>& thesis, const std::vector<double>& alphas,
                      const std::vector<double>& gammas, const std::vector<std::uint64_t>& seeds,
                      const SweepSettings& settings);

/// The fit, how sharp it is (the points within 10% of the best residual) and the settling
/// times, as text; every point as csv (alpha,gamma,residual,residual_6.3,residual_6.4,settled_<block>...).
std::string calibration_text(const Calibration& c);
std::string calibration_csv(const Calibration& c);
/// summary.md, for a document (tools/regen-results.py): the fit, how sharp it is and the
/// settling times at it, then the ten best points, as Markdown.
std::string calibration_markdown(const Calibration& c);
/// The residual over the grid as a heat map, the best point marked.
std::string calibration_svg(const Calibration& c);

} // namespace dqlcs::app
