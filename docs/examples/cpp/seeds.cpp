// seeds: a scenario over a few seeds, through the dqlcs library alone (no command line of its).
// Usage: seeds SCENARIO FIRST-LAST [TRIALS]
// For each seed it prints the goals reached and the mean cycles of the first and last ten
// trials: the numbers `dqlcs run SCENARIO --seed N --trials TRIALS` prints for the same run.
#include <dqlcs/dqlcs.hpp>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <string>

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: seeds SCENARIO FIRST-LAST [TRIALS]\n";
    return 2;
  }
  std::uint64_t first = 0, last = 0;
  if (std::sscanf(argv[2], "%lu-%lu", &first, &last) != 2 || last < first) {
    std::cerr << "seeds: error: seeds are FIRST-LAST, e.g. 1-5, not '" << argv[2] << "'\n";
    return 2;
  }
  auto loaded = dqlcs::dsl::load_scenario_file(argv[1]);
  if (!loaded.ok()) { // errors are values: file:line:col: error: ...
    for (const auto& e : loaded.errors) std::cerr << e.to_string() << '\n';
    return 2;
  }
  std::cout << "dqlcs " << dqlcs::app::kVersion << ", scenario '" << loaded.value->name << "'\n";
  for (std::uint64_t seed = first; seed <= last; ++seed) {
    dqlcs::dsl::ScenarioModel model = *loaded.value; // the model is read-only: a copy a run
    model.set_seed(seed);
    if (argc > 3) model.plan.resize(static_cast<std::uint32_t>(std::stoul(argv[3])));
    const dqlcs::app::RunResult run = dqlcs::app::run_scenario(model);
    const auto n = static_cast<std::uint32_t>(run.trials.size());
    const std::uint32_t k = std::min<std::uint32_t>(10, n);
    const auto goals = std::count_if(run.trials.begin(), run.trials.end(), [](const dqlcs::TrialRecord& t) {
      return t.result.outcome == dqlcs::Outcome::goal;
    });
    std::printf("seed %lu: %u trials, %ld goal; mean cycles first %u %.2f, last %u %.2f\n",
                static_cast<unsigned long>(seed), n, static_cast<long>(goals), k, dqlcs::mean_cycles(run.trials, 1, k),
                k, dqlcs::mean_cycles(run.trials, n - k + 1, n));
  }
  return 0;
}
