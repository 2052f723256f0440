// Scheduler benchmarks on the classic hold pattern (Vaucher & Duval 1975): keep N events pending;
// each step pops the earliest and schedules one more at now + a random increment. Compared with a
// bare std::priority_queue of (time, sequence) pairs, which has no handlers and no cancellation.
// Run: build/release/tools/dqlcs_bench  (medians: --benchmark_repetitions=9 --benchmark_report_aggregates_only)
#include "dqlcs/app/running/group.hpp"
#include "dqlcs/app/running/run.hpp"

#include "dqlcs/core/rng.hpp"
#include "dqlcs/core/scheduler.hpp"
#include "dqlcs/core/stats.hpp"

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <queue>
#include <vector>

namespace {
/// Heap allocations made by this program so far: the whole-run benchmarks report them a cycle.
std::atomic<std::uint64_t> allocations{0};
} // namespace

// Counting replacements of the global allocation functions (this benchmark program's only). GCC
// sees the malloc behind our new meet the free behind our delete and warns of a mismatch it is not.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void* operator new(std::size_t n) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

using namespace dqlcs;

struct Hold final : EventHandler {
  Hold(Scheduler& s, std::uint64_t seed) : sched(s), rng(seed, "hold") {}
  void on_event(std::uint32_t, std::uint64_t) override {
    sched.schedule_in(SimTime::from_ns(static_cast<std::int64_t>(rng.below(1'000'000))), *this, 0);
  }
  Scheduler& sched;
  RngStream rng;
};

void BM_SchedulerHold(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  Scheduler s;
  Hold h(s, 1);
  for (std::size_t i = 0; i < n; ++i)
    s.schedule_in(SimTime::from_ns(static_cast<std::int64_t>(h.rng.below(1'000'000))), h, 0);
  for (auto _ : state) s.step();
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SchedulerHold)->Arg(16)->Arg(1024)->Arg(65536);

void BM_BareBinaryHeapHold(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  using Item = std::pair<std::int64_t, std::uint64_t>; // (time, insertion sequence)
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  RngStream rng(1, "hold");
  std::uint64_t seq = 0;
  std::int64_t now = 0;
  for (std::size_t i = 0; i < n; ++i) q.emplace(static_cast<std::int64_t>(rng.below(1'000'000)), seq++);
  for (auto _ : state) {
    now = q.top().first;
    q.pop();
    q.emplace(now + static_cast<std::int64_t>(rng.below(1'000'000)), seq++);
    benchmark::DoNotOptimize(now);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_BareBinaryHeapHold)->Arg(16)->Arg(1024)->Arg(65536);

/// Whole trials of a thesis scenario (scenarios/thesis/<name>.toml): the timed world plus the learner.
void scenario_trials(benchmark::State& state, const char* name) {
  auto r = dsl::load_scenario_file(std::string(DQLCS_SOURCE_DIR) + "/scenarios/thesis/" + name + ".toml");
  if (!r.ok()) {
    state.SkipWithError(fmt::format("cannot load {}.toml", name).c_str());
    return;
  }
  std::uint64_t trials = 0, cycles = 0, events = 0;
  const std::uint64_t allocations_before = allocations.load();
  for (auto _ : state) {
    const auto run = app::run_scenario(*r.value);
    trials += run.trials.size();
    for (const auto& t : run.trials) cycles += t.result.cycles;
    events += run.counters.events;
  }
  state.counters["trials/s"] = benchmark::Counter(static_cast<double>(trials), benchmark::Counter::kIsRate);
  state.counters["cycles/s"] = benchmark::Counter(static_cast<double>(cycles), benchmark::Counter::kIsRate);
  state.counters["events/cycle"] = static_cast<double>(events) / static_cast<double>(cycles == 0 ? 1 : cycles);
  // Setting a run up and recording its trials allocates; a cycle should not (#32): the count a
  // trial stays put across scenarios whose trials take 7 to 45 cycles.
  const auto made = static_cast<double>(allocations.load() - allocations_before);
  state.counters["allocs/trial"] = made / static_cast<double>(trials == 0 ? 1 : trials);
  state.counters["allocs/cycle"] = made / static_cast<double>(cycles == 0 ? 1 : cycles);
  state.counters["ns/event"] =
      benchmark::Counter(static_cast<double>(events), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

/// One approach-goal run (100 trials, §6.2.2.1: sonar only, four translations).
void BM_ApproachGoalTrials(benchmark::State& state) { scenario_trials(state, "approach_goal"); }
BENCHMARK(BM_ApproachGoalTrials)->Unit(benchmark::kMillisecond);

/// One monolithic run (100 trials, §6.1): one QLCS learns the whole docking task.
void BM_MonolithicTrials(benchmark::State& state) { scenario_trials(state, "monolithic"); }
BENCHMARK(BM_MonolithicTrials)->Unit(benchmark::kMillisecond);

// The suite's other three, for their events a cycle (docs/performance.md's limit of the suite).
BENCHMARK_CAPTURE(scenario_trials, holistic, "holistic")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(scenario_trials, locate_goal, "locate_goal")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(scenario_trials, seek_goal_modular, "seek_goal_modular")->Unit(benchmark::kMillisecond);

/// One group trial of N robots (§4.2.1) of monolithic's Curly, on a grid 1.5 m apart around the
/// beacon, at most 10 cycles each, no sharing: the arena's cost per robot-cycle as N grows (#30).
/// Each robot senses every other, and each course change is solved against each other robot.
void BM_GroupTrial(benchmark::State& state) {
  const auto n = static_cast<int>(state.range(0));
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  std::string text = "include = \"" + std::string(DQLCS_SOURCE_DIR) + "/scenarios/thesis/monolithic.toml\"\n" +
      "[scenario]\nname = \"group_bench\"\n";
  for (int i = 0; i < n; ++i)
    text +=
        fmt::format("[[robots]]\nname = \"r{}\"\nstarts = [ {{ name = \"left sees\", position_m = [{:.2f}, {:.2f}], "
                    "heading_deg = {} }} ]\n",
                    i, 2.0 + 1.5 * (i % side), 1.5 * (i / side) - 0.75 * side, (37 * i) % 360);
  auto r = dsl::load_scenario(text, "group_bench.toml", {{"trials.count", "1"}, {"trials.max_cycles", "10"}});
  if (!r.ok()) {
    state.SkipWithError(r.errors.empty() ? "cannot load the group" : r.errors.front().to_string().c_str());
    return;
  }
  std::uint64_t robot_cycles = 0;
  for (auto _ : state) {
    if (r.value->robots.empty()) { // a group of one is the robot alone
      const auto run = app::run_scenario(*r.value);
      for (const auto& t : run.trials) robot_cycles += t.result.cycles;
    } else {
      app::run_group(*r.value,
                     [&](const app::MemberRun&, const app::MemberTrial& t) { robot_cycles += t.record.result.cycles; });
    }
  }
  state.counters["robots"] = n;
  state.counters["time/robot-cycle"] =
      benchmark::Counter(static_cast<double>(robot_cycles), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_GroupTrial)->Arg(1)->Arg(10)->Arg(30)->Arg(100)->Arg(300)->Arg(1000)->Unit(benchmark::kMillisecond);

/// A sweep's curve interval (#32): the bootstrap median interval of one trial's cycles over N
/// seeds (values 7 to ~60, as a learning curve's trials take), 1000 resamples as `sweep` draws.
void BM_BootstrapMedianCi(benchmark::State& state) {
  const auto n = static_cast<std::uint64_t>(state.range(0));
  RngStream values(1, "bench.values");
  CountHistogram sample;
  for (std::uint64_t i = 0; i < n; ++i) sample.add(7 + static_cast<std::int64_t>(values.below(20) + values.below(35)));
  RngStream rng(0, "bench.bootstrap");
  double sink = 0.0;
  for (auto _ : state) {
    const Interval ci = bootstrap_median_ci(sample, 1000, rng);
    sink += ci.hi - ci.lo;
  }
  benchmark::DoNotOptimize(sink);
  state.counters["ns/draw"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * 1000.0 * static_cast<double>(n),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_BootstrapMedianCi)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
