// dqlcs calibrate: the residual of a grid point is the RMS of (median simulated Q − printed Q)
// over the thesis's visited rules, and the best point is the lowest.
#include "dqlcs/app/measure/calibrate.hpp"

#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace dqlcs;

TEST_CASE("calibrate: a point's residual is the RMS over the printed, visited rules of both tables", "[tools]") {
  const auto approach = test::shipped("scenarios/thesis/approach_goal.toml", 1);
  const auto locate = test::shipped("scenarios/thesis/locate_goal.toml", 1);
  std::vector<std::string> errors;
  const auto thesis =
      app::read_thesis_rules(std::string(DQLCS_SOURCE_DIR) + "/scenarios/thesis/thesis-tables.csv", errors);
  REQUIRE(errors.empty());
  const std::vector<std::uint64_t> seeds = {1, 2, 3};
  app::SweepSettings st;
  st.jobs = 2;
  const auto c = app::calibrate(approach, locate, thesis, {0.3, 0.5}, {0.9, 0.95}, seeds, st);
  REQUIRE(c.points.size() == 4);
  CHECK(c.rules_63 == 24);
  CHECK(c.rules_64 == 19);
  // The point (0.5, 0.95) is the scenarios' own: recompute its residual from their sweeps.
  const auto& p = c.points[3];
  CHECK(p.alpha == 0.5);
  CHECK(p.gamma == 0.95);
  st.bootstrap = 0;
  const auto sw = app::sweep({approach, locate}, seeds, st);
  double sum = 0;
  std::size_t n = 0;
  for (const auto& r : thesis)
    if (r.q > 0) {
      const auto& s = sw[r.table == "6.3" ? 0 : 1];
      const double d = s.rules.front().classifiers[r.classifier - 1].q_median.value() - r.q;
      sum += d * d;
      ++n;
    }
  CHECK(n == 43);
  CHECK(p.residual == Approx(std::sqrt(sum / static_cast<double>(n))).epsilon(1e-12));
  for (const auto& q : c.points) CHECK(c.best().residual <= q.residual);
  REQUIRE(p.settled.size() == 3); // left sees, right sees, behind
  CHECK(app::calibration_csv(c).rfind("alpha,gamma,residual,residual_6.3,residual_6.4,settled_left sees,", 0) == 0);
  const std::string text = app::calibration_text(c);
  CHECK(text.find("best fit: alpha") != std::string::npos);
  CHECK(text.find("within 10% of it:") != std::string::npos);
  CHECK(app::calibration_svg(c).find("<svg") == 0);
}
