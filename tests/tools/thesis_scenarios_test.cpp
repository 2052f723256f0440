// The thesis's results for its two single-module experiments, as distributions over 300 seeds.
// (The chapter 6 verdicts over 1000 seeds are `dqlcs report`'s; see docs/results.md.)
#include "dqlcs/app/measure/sweep.hpp"
#include "test_support.hpp"

#include "dqlcs/core/stats.hpp"

#include <catch2/catch.hpp>

using namespace dqlcs;

namespace {

/// Mean cycles of trials 1-10 of each run, as the sweep column probe.first10.
class First10 final : public app::RunProbe {
public:
  std::vector<double> values(const dsl::ScenarioModel& /*m*/, const app::RunResult& r) override {
    return {mean_cycles(r.trials, 1, 10)};
  }
};

app::ScenarioSweep over_300_seeds(const char* scenario) {
  std::vector<std::uint64_t> seeds;
  for (std::uint64_t s = 1; s <= 300; ++s) seeds.push_back(s);
  app::SweepSettings st;
  st.jobs = 2;
  st.bootstrap = 10;
  st.metrics.last = 10;
  st.probe = [](const dsl::ScenarioModel&) {
    return app::ProbeSpec{{"first10"}, [] { return std::make_unique<First10>(); }};
  };
  auto s = app::sweep({test::shipped(scenario, 1)}, seeds, st);
  return std::move(s.front());
}

std::vector<double> column(const app::ScenarioSweep& s, const std::string& name) {
  const auto it = std::find(s.columns.names.begin(), s.columns.names.end(), name);
  REQUIRE(it != s.columns.names.end());
  return app::column_values(s, static_cast<int>(it - s.columns.names.begin()));
}

/// Share of seeds in which the best rule of `condition` is one whose action `pick` accepts.
template <class Pick>
double best_share(const app::ScenarioSweep& s, std::uint32_t condition, Pick pick) {
  const auto& mod = s.rules.front();
  double share = 0.0;
  for (std::size_t i = 0; i < mod.layout.size(); ++i)
    if (mod.layout[i].condition.bits == condition && pick(mod.layout[i].action))
      share += static_cast<double>(mod.classifiers[i].best) / static_cast<double>(s.seeds.size());
  return share;
}

} // namespace

// Measured when written: the median seed's trials 1-10 take 13.0 cycles, 91-100 take 6.3
// (Mann-Whitney p = 7e-96); a forward translation is the best rule at each range 2-7 in
// 98.7-99.7% of seeds.
TEST_CASE("thesis §6.2.2.1 over 300 seeds: approach goal halves its cycles and goes forward at every range",
          "[thesis]") {
  const auto s = over_300_seeds("scenarios/thesis/approach_goal.toml");
  const auto first = column(s, "probe.first10"), last = column(s, "main.last10");
  const auto t = mann_whitney(last, first);
  INFO("trials 1-10: " << summarize(first).median << ", trials 91-100: " << summarize(last).median << ", p " << t.p);
  CHECK(summarize(last).median <= summarize(first).median / 2);
  CHECK(t.p < 1e-10);
  CHECK(t.a12 < 0.1);
  const auto& codec = *s.model.arch.modules[0].actions;
  for (std::uint32_t range = 2; range <= 7; ++range) {
    const double forward = best_share(s, range, [&](std::uint32_t a) {
      const auto c = codec.decode(a).commands[0];
      return c.positive && c.velocity > 0; // T+ and moving
    });
    INFO("range " << range << ": a forward translation is best in " << 100 * forward << "% of seeds");
    CHECK(forward >= 0.9);
  }
}

// Measured when written: the blocks' first trials take 10, 9 and 23 cycles (medians) and settle
// at about 3.6, 3.6 and 10.4; 001 -> a clockwise turn and 100 -> a counter-clockwise turn are
// best in every one of the 300 seeds (fast in 89% and 93%).
TEST_CASE("thesis §6.2.2.2 over 300 seeds: locate goal improves in each start block and turns toward the beacon",
          "[thesis]") {
  const auto s = over_300_seeds("scenarios/thesis/locate_goal.toml");
  for (const auto& b : s.model.plan.sessions[0].starts) {
    const auto& early = s.curve[b.first - 1].cycles;
    INFO("block from trial " << b.first << ": median of its first trial " << early.quantile(0.5) << ", settled "
                             << s.model.world.starts[b.start_index].name);
    const auto settled = column(s, "main.settled." + s.model.world.starts[b.start_index].name);
    CHECK(summarize(settled).median < early.quantile(0.5));
  }
  const auto& codec = *s.model.arch.modules[0].actions;
  const auto clockwise = [&](std::uint32_t a) { return codec.decode(a).commands[0].positive; }; // R+
  CHECK(best_share(s, 0b001, clockwise) >= 0.8);
  CHECK(best_share(s, 0b100, [&](std::uint32_t a) { return !clockwise(a); }) >= 0.8);
}
