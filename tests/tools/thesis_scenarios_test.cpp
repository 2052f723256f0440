// The thesis's results, as the foundation issue states them, over many seeds.
#include "test_support.hpp"

#include <catch2/catch.hpp>

using namespace dqlcs;

namespace {
/// The best (lowest-Q, first on ties) action of an exact condition.
std::uint32_t best_action(const Qlcs& q, std::uint32_t state) {
  const auto& rules = q.rules();
  double best = 0.0;
  std::uint32_t action = 0;
  bool found = false;
  for (const auto& c : rules.rules())
    if (c.condition.matches(state) && (!found || c.q < best)) {
      best = c.q;
      action = c.action;
      found = true;
    }
  REQUIRE(found);
  return action;
}
} // namespace

TEST_CASE("thesis §6.2.2.1: approach goal learns to halve its cycles and to go forward at every range", "[thesis]") {
  double first = 0.0;
  double last = 0.0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const auto m = test::shipped("scenarios/thesis/approach_goal.toml", seed);
    const auto r = app::run_scenario(m);
    first += mean_cycles(r.trials, 1, 10);
    last += mean_cycles(r.trials, 91, 100);
    const auto& codec = *m.arch.modules[0].actions;
    for (std::uint32_t range = 2; range <= 7; ++range) {
      const std::uint32_t a = best_action(r.agent->learners()[0], range);
      INFO("seed " << seed << ", range " << range << ": " << codec.label(a));
      CHECK(codec.decode(a).commands[0].positive); // T+ ...
      CHECK(codec.decode(a).commands[0].velocity > 0); // ... and moving: a forward translation
    }
  }
  INFO("mean cycles, trials 1-10: " << first / 20 << "; trials 91-100: " << last / 20);
  CHECK(last <= first / 2);
}

TEST_CASE("thesis §6.2.2.2: locate goal improves within each start block and turns toward the beacon", "[thesis]") {
  int improving = 0;
  const int seeds = 20;
  for (std::uint64_t seed = 1; seed <= static_cast<std::uint64_t>(seeds); ++seed) {
    const auto m = test::shipped("scenarios/thesis/locate_goal.toml", seed);
    const auto r = app::run_scenario(m);
    bool all_blocks = true;
    for (const auto& b : m.plan.sessions[0].starts)
      all_blocks = all_blocks && mean_cycles(r.trials, b.last - 4, b.last) < mean_cycles(r.trials, b.first, b.first + 4);
    improving += all_blocks;
    // 001: the right detector sees the beacon -> turn clockwise (R+); 100: left -> counter-clockwise.
    const auto& codec = *m.arch.modules[0].actions;
    INFO("seed " << seed);
    CHECK(codec.decode(best_action(r.agent->learners()[0], 0b001)).commands[0].positive);
    CHECK_FALSE(codec.decode(best_action(r.agent->learners()[0], 0b100)).commands[0].positive);
  }
  INFO(improving << " of " << seeds << " seeds improve in all three start blocks");
  CHECK(improving > seeds / 2);
}
