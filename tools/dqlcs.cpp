// The dqlcs command: run and check TOML scenarios of the thesis's robot-learning experiments.
// Exit status: 0 ok, 2 bad usage or bad scenario, 1 anything else.
#include "app/run.hpp"

#include "dqlcs/dsl/scenario.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <iostream>
#include <unistd.h>

namespace {

constexpr int kOk = 0;
constexpr int kFailure = 1;
constexpr int kBadInput = 2;

std::optional<dqlcs::dsl::ScenarioModel> load(const std::string& path) {
  auto r = dqlcs::dsl::load_scenario_file(path);
  for (const auto& e : r.errors) std::cerr << e.to_string() << '\n';
  if (!r.ok()) {
    if (r.errors.size() > 1) std::cerr << fmt::format("{} errors; nothing was run\n", r.errors.size());
    return std::nullopt;
  }
  return std::move(r.value);
}

struct RunArgs {
  std::string scenario;
  std::optional<std::uint64_t> seed;
  std::optional<std::uint32_t> trials;
  std::string out;
  bool trajectory = false;
  bool expert = false;
  bool quiet = false;
};

/// --trials N: fewer trials cut the schedule; more extend its last start block.
void override_trials(dqlcs::dsl::ScenarioModel& m, std::uint32_t n) {
  std::vector<dqlcs::StartBlock> kept;
  for (auto b : m.plan.starts) {
    if (b.first > n) continue;
    b.last = std::min(b.last, n);
    kept.push_back(b);
  }
  auto last = std::max_element(kept.begin(), kept.end(), [](const auto& a, const auto& b) { return a.last < b.last; });
  if (last != kept.end()) last->last = n;
  m.plan.starts = kept;
  m.plan.trials = n;
}

int run(const RunArgs& a) {
  auto model = load(a.scenario);
  if (!model) return kBadInput;
  if (a.seed) model->set_seed(*a.seed);
  if (a.trials) override_trials(*model, *a.trials);
  if (a.expert && model->expert.empty()) {
    std::cerr << a.scenario << ": error: --expert needs an [expert] table of rules in the scenario\n";
    return kBadInput;
  }
  const std::string out = a.out.empty() ? fmt::format("out/{}", model->name) : a.out;
  const bool tty = ::isatty(::fileno(stdout)) != 0;
  const std::uint32_t n = model->plan.trials;

  dqlcs::app::RunSettings settings;
  settings.expert = a.expert;
  settings.trajectory = a.trajectory;
  std::uint32_t goals = 0;
  settings.on_trial = [&](const dqlcs::TrialRecord& t) {
    goals += t.result.outcome == dqlcs::Outcome::goal;
    if (a.quiet) return;
    if (tty) {
      const int width = 30;
      const int filled = static_cast<int>(static_cast<double>(width) * t.trial / n);
      std::cout << fmt::format("\r[{:<{}}] trial {}/{}  last: {} in {} cycles  goals so far: {}   ", std::string(filled, '#'),
                               width, t.trial, n, to_string(t.result.outcome), t.result.cycles, goals)
                << std::flush;
      if (t.trial == n) std::cout << '\n';
    } else {
      const auto& start = model->world.starts[t.start_index];
      std::cout << fmt::format("trial {:>4}  start {:<10}  {:<7}  {:>3} cycles  {:8.3f} s  cost {:.2f}\n", t.trial,
                               start.name, to_string(t.result.outcome), t.result.cycles, t.result.duration.seconds(),
                               t.result.cost);
    }
  };
  dqlcs::app::RunResult r = dqlcs::app::run_scenario(*model, settings);

  const auto files = dqlcs::app::output_files(*model, r, a.expert);
  dqlcs::app::write_outputs_atomically(out, files);

  const std::uint32_t k = std::min<std::uint32_t>(10, n);
  std::cout << fmt::format("{}: seed {}, {} trials: {} goal, {} not; mean cycles first {} {:.2f}, last {} {:.2f}\n",
                           model->name, model->seed, n, goals, n - goals, k, dqlcs::mean_cycles(r.trials, 1, k), k,
                           dqlcs::mean_cycles(r.trials, n - k + 1, n));
  std::cout << "wrote";
  for (const auto& f : files) std::cout << ' ' << out << '/' << f.first;
  std::cout << '\n';
  return kOk;
}

int check(const std::string& path) {
  auto model = load(path);
  if (!model) return kBadInput;
  const auto& m = *model;
  const std::uint64_t classifiers = std::uint64_t{1} << (m.task.inputs.bits() + m.task.actions.bits());
  std::cout << fmt::format("{}: ok: scenario '{}', {} trials from {} start pose(s), learner '{}': {}-bit condition, "
                           "{}-bit action, {} classifiers{}\n",
                           path, m.name, m.plan.trials, m.world.starts.size(), m.module, m.task.inputs.bits(),
                           m.task.actions.bits(), m.cover ? 0 : classifiers, m.cover ? " (covering)" : "");
  return kOk;
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"dqlcs: a deterministic discrete-event simulator of Curly, the thesis's B12 robot, learning with a\n"
               "(distributed) Q-learning classifier system. Scenarios are TOML files: see docs/scenario-reference.md."};
  app.set_version_flag("--version", "dqlcs 0.1.0");
  app.require_subcommand(1);
  app.footer("Exit status: 0 ok, 2 bad usage or bad scenario, 1 anything else.");

  RunArgs ra;
  auto* run_cmd = app.add_subcommand("run", "Run a scenario's trials and write trials.csv, rules-<module>.csv, summary.json");
  run_cmd->add_option("scenario", ra.scenario, "Scenario file (TOML)")->required();
  run_cmd->add_option("--seed", ra.seed, "Seed of every random stream (default: the scenario's [scenario] seed)");
  run_cmd->add_option("--trials", ra.trials, "Number of trials (more than the scenario's extend its last start block)")
      ->check(CLI::Range(1U, 10'000'000U));
  run_cmd->add_option("--out", ra.out, "Output directory (default: out/<scenario name>)");
  run_cmd->add_flag("--trajectory", ra.trajectory,
                    "Also write trajectory.csv: one row per learner update, full precision");
  run_cmd->add_flag("--expert", ra.expert, "Run the scenario's scripted [expert] policy instead of learning");
  run_cmd->add_flag("-q,--quiet", ra.quiet, "No per-trial lines, only the summary");

  std::string check_path;
  auto* check_cmd = app.add_subcommand("check", "Validate a scenario: report every error as file:line:col, run nothing");
  check_cmd->add_option("scenario", check_path, "Scenario file (TOML)")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kBadInput;
  }
  try {
    if (*run_cmd) return run(ra);
    if (*check_cmd) return check(check_path);
  } catch (const std::exception& e) {
    std::cerr << "dqlcs: error: " << e.what() << '\n';
    return kFailure;
  }
  return kBadInput;
}
