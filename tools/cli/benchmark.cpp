// `dqlcs benchmark`: XCS on its benchmark worlds (the Boolean multiplexer, the Woods2 maze) over
// many seeds, beside the published result.
#include "cli/command.hpp"
#include "dqlcs/app/measure/sweep.hpp"
#include "dqlcs/app/measure/xcs_benchmark.hpp"
#include "dqlcs/app/output/output_dir.hpp"
#include "dqlcs/app/output/text.hpp"
#include "dqlcs/dsl/text_file.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace dqlcs::cli {
namespace {

struct BenchmarkArgs {
  std::string problem;
  int bits = 6;
  bool bits_given = false;
  std::uint32_t max_steps = 100;
  std::string seeds = "1-30";
  std::uint32_t problems = 10'000;
  std::uint32_t every = 100;
  std::uint32_t population = 0;
  std::string published;
  unsigned jobs = 0;
  std::string out;
};

int benchmark(const BenchmarkArgs& a) {
  const auto fail = [](const std::string& why) {
    std::cerr << "dqlcs benchmark: error: " << why << '\n';
    return kBadInput;
  };
  const bool woods = a.problem == "woods2";
  if (woods && a.bits_given) return fail("--bits is the multiplexer's; Woods2 has 24 sensor bits");
  if (!woods && a.bits != 6 && a.bits != 11 && a.bits != 20)
    return fail(fmt::format("--bits {}: the multiplexer has 6, 11 or 20 bits (2, 3 or 4 address bits)", a.bits));
  if (a.every > a.problems) return fail("--every is more than --problems: no point of the curve would be drawn");
  std::string error;
  const auto seeds = app::parse_seeds(a.seeds, error);
  if (seeds.empty()) return fail(error);
  std::vector<app::PublishedPoint> published;
  if (!a.published.empty()) {
    const auto text = dsl::read_text_file(a.published, dsl::kMaxRulesBytes, error);
    if (!text) return fail(a.published + ": " + error);
    published = app::read_published(*text, a.published, error);
    if (!error.empty()) return fail(error);
  }
  std::optional<app::OutputDir> dir;
  if (!a.out.empty()) {
    dir = app::OutputDir::open(a.out, error);
    if (!dir) return fail(error);
  }
  XcsParams p; // Butz and Wilson's parameters; N as Wilson's runs: 400 (6 bits), 800 (11, Woods2), 2000 (20)
  p.population = a.population != 0 ? a.population : a.bits == 6 && !woods ? 400 : a.bits == 20 ? 2000 : 800;
  const unsigned jobs = a.jobs != 0 ? a.jobs : std::max(1U, std::thread::hardware_concurrency());
  const int address = a.bits == 6 ? 2 : a.bits == 11 ? 3 : 4;
  const Woods maze = woods2();
  auto c = woods ? app::benchmark_over_seeds(
                       "woods2", seeds, a.problems, a.every, jobs,
                       [&](std::uint64_t seed) { return run_woods(maze, seed, a.problems, a.every, a.max_steps, p); })
                 : app::benchmark_over_seeds(
                       fmt::format("multiplexer{}", a.bits), seeds, a.problems, a.every, jobs,
                       [&](std::uint64_t seed) { return run_multiplexer(address, seed, a.problems, a.every, p); });
  if (woods) c.optimum = woods_optimum(maze);

  const auto& perf = c.performance.back();
  const auto& macro = c.macroclassifiers.back();
  std::string text;
  if (woods) {
    text = fmt::format("XCS in Woods2, N = {}, {} problems of at most {} steps, seeds {} ({} runs).\n", p.population,
                       a.problems, a.max_steps, a.seeds, seeds.size());
    text += fmt::format("At the end: {:.2f} [{:.2f}-{:.2f}] steps to food over the last 50 exploit problems "
                        "(the optimum: {:.2f}), {:.0f} [{:.0f}-{:.0f}] macroclassifiers.\n",
                        perf.median, perf.q1, perf.q3, c.optimum, macro.median, macro.q1, macro.q3);
  } else {
    text = fmt::format("XCS on the {}-multiplexer, N = {}, {} problems, seeds {} ({} runs).\n", a.bits, p.population,
                       a.problems, a.seeds, seeds.size());
    std::vector<double> solved;
    std::size_t never = 0;
    for (const auto s : c.solved)
      if (s == 0)
        ++never;
      else
        solved.push_back(s);
    if (!solved.empty()) {
      const Summary s = summarize(solved);
      text += fmt::format("100% of the last 50 exploit problems first at problem {:.0f} [{:.0f}-{:.0f}] (median "
                          "[IQR] of the {} runs that got there), max {:.0f}",
                          s.median, s.q1, s.q3, solved.size(), s.max);
    }
    text += never == 0 ? "; every run got there.\n" : fmt::format("; {} runs never did.\n", never);
    text += fmt::format("At the end: performance {:.3f} [{:.3f}-{:.3f}], {:.0f} [{:.0f}-{:.0f}] macroclassifiers.\n",
                        perf.median, perf.q1, perf.q3, macro.median, macro.q1, macro.q3);
  }
  std::size_t shown = 0;
  for (const auto& pt : published)
    if (pt.benchmark == c.benchmark) {
      text += fmt::format("Published: {} {} at {:.0f} problems ({}).\n", woods ? "steps to food" : "performance",
                          pt.performance, pt.problems, pt.source);
      ++shown;
    }
  if (!a.published.empty() && shown == 0)
    text += fmt::format("Published: {} has no result for {} yet.\n", a.published, c.benchmark);
  std::cout << text;
  if (dir) {
    std::string runs = woods ? "seed,steps_to_food\n" : "seed,solved_at\n";
    for (std::size_t i = 0; i < seeds.size(); ++i)
      runs += woods ? fmt::format("{},{}\n", seeds[i], app::csv_number(c.final_performance[i]))
                    : fmt::format("{},{}\n", seeds[i], c.solved[i]);
    dir->replace(std::vector<std::pair<std::string, std::string>>{
        {"curve.csv", app::benchmark_csv(c)},
        {"runs.csv", runs},
        {"benchmark.svg", app::benchmark_svg(c, published, seeds.size())},
        {"benchmark.txt", text},
        {"summary.md", app::benchmark_markdown(c, text)}});
    std::cout << fmt::format("wrote {0}/curve.csv {0}/runs.csv {0}/benchmark.svg {0}/benchmark.txt {0}/summary.md\n",
                             a.out);
  }
  return kOk;
}

} // namespace

Command add_benchmark(CLI::App& parent, const Invocation& /*invocation*/) {
  auto a = std::make_shared<BenchmarkArgs>();
  auto* cmd = parent.add_subcommand("benchmark",
                                    "XCS on its benchmark worlds, the Boolean multiplexer and the Woods2 maze, as "
                                    "Wilson (1995) runs them, over many seeds: the median curve and population beside "
                                    "the published result");
  cmd->add_option("problem", a->problem, "multiplexer (single-step) or woods2 (multi-step: steps to food)")
      ->type_name("PROBLEM")
      ->required()
      ->check(CLI::IsMember({"multiplexer", "woods2"}));
  cmd->add_option("--bits", a->bits, "The multiplexer's width: 6, 11 or 20 (default 6)")
      ->type_name("N")
      ->each([a](const std::string&) { a->bits_given = true; });
  cmd->add_option("--max-steps", a->max_steps,
                  "woods2: a problem ends after N steps without food, counted as N (default 100)")
      ->type_name("N")
      ->check(CLI::Range(1U, 1'000'000U));
  cmd->add_option("--seeds", a->seeds, "Seeds (default 1-30)")->type_name("SEEDS");
  cmd->add_option("--problems", a->problems, "Problems a run, explore and exploit alternating (default 10000)")
      ->type_name("N")
      ->check(CLI::Range(1U, 100'000'000U));
  cmd->add_option("--every", a->every, "A point of the curve every N problems (default 100)")
      ->type_name("N")
      ->check(CLI::Range(1U, 100'000'000U));
  cmd->add_option("--population", a->population, "N, microclassifiers (default 400, 800, 2000 by --bits; woods2 800)")
      ->type_name("N")
      ->check(CLI::Range(2U, 1'000'000U));
  cmd->add_option("--published", a->published, "Published results to draw beside ours (docs/data/xcs-published.csv)")
      ->type_name("FILE");
  cmd->add_option("--jobs", a->jobs, "Threads (default: all cores); no result depends on it");
  cmd->add_option("--out", a->out, "Write DIR/curve.csv, runs.csv, benchmark.svg, benchmark.txt and summary.md")
      ->type_name("DIR");
  return {cmd, [a] { return benchmark(*a); }};
}

} // namespace dqlcs::cli
