// `dqlcs run`: a scenario's sessions and trials, for one robot or a group ([[robots]]), and `--resume`.
#include "dqlcs/app/running/run.hpp"
#include "cli/command.hpp"
#include "cli/progress.hpp"
#include "cli/scenarios.hpp"
#include "dqlcs/app/figures/robot_path.hpp"
#include "dqlcs/app/output/output_dir.hpp"
#include "dqlcs/app/output/provenance.hpp"
#include "dqlcs/app/output/sha256.hpp"
#include "dqlcs/app/output/text.hpp"
#include "dqlcs/app/running/checkpoint.hpp"
#include "dqlcs/app/running/group.hpp"
#include "dqlcs/app/running/rule_file.hpp"
#include "dqlcs/app/version.hpp"
#include "dqlcs/dsl/text_file.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace dqlcs::cli {
namespace {

/// Reads DIR's checkpoint, for `run --resume DIR`; prints why not and returns nullopt when it
/// cannot be resumed by this build.
std::optional<dqlcs::app::Checkpoint> read_checkpoint(const std::string& dir) {
  const std::string file = (std::filesystem::path(dir) / dqlcs::app::kCheckpointFile).string();
  if (!std::filesystem::exists(file)) {
    std::cerr << fmt::format("dqlcs run: error: --resume {}: there is no {} in it; a run leaves one only with "
                             "--checkpoint-every N, until it finishes\n",
                             dir, dqlcs::app::kCheckpointFile);
    return std::nullopt;
  }
  std::string error;
  const auto bytes = dqlcs::dsl::read_text_file(file, dqlcs::dsl::kMaxRulesBytes, error);
  if (!bytes) {
    std::cerr << fmt::format("dqlcs run: error: --resume {}: {} {}\n", dir, file, error);
    return std::nullopt;
  }
  auto c = dqlcs::app::parse_checkpoint(*bytes, error);
  if (!c) {
    std::cerr << fmt::format("dqlcs run: error: {}: {}\n", file, error);
    return std::nullopt;
  }
  if (c->tool != dqlcs::app::kToolVersion) {
    std::cerr << fmt::format("dqlcs run: error: {}: written by dqlcs {}, and this is {}; only the version that "
                             "wrote a checkpoint resumes it exactly\n",
                             file, c->tool, dqlcs::app::kToolVersion);
    return std::nullopt;
  }
  return c;
}

/// The scenario (and its includes) must be the bytes the checkpointed run read.
bool same_scenario(const dqlcs::app::Checkpoint& c, const dqlcs::dsl::ScenarioModel& m) {
  std::vector<std::string> changed;
  if (dqlcs::app::sha256_hex(m.source) != c.scenario_sha256) changed.push_back(c.args.scenario);
  const auto now = dqlcs::app::include_hashes(m);
  for (const auto& [file, hash] : c.includes)
    if (std::find(now.begin(), now.end(), std::make_pair(file, hash)) == now.end()) changed.push_back(file);
  if (now.size() != c.includes.size() && changed.empty()) changed.emplace_back("its includes");
  for (const auto& f : changed)
    std::cerr << fmt::format("dqlcs run: error: --resume: {} has changed since the checkpoint was written; a "
                             "resumed run needs the bytes the run started with\n",
                             f);
  return changed.empty();
}

/// --path-trials "1,17,last" of a run of n trials into `trials` (0: the last); false, said, when
/// one is not a trial of the run.
bool path_trials(const std::string& list, std::uint32_t n, std::vector<std::uint32_t>& trials) {
  trials.clear();
  for (const auto& item : dqlcs::app::csv_split(list)) {
    std::uint32_t t = 0;
    const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), t);
    if (item == "last") {
      t = 0;
    } else if (ec != std::errc{} || end != item.data() + item.size() || t == 0 || t > n) {
      std::cerr << fmt::format("error: --path-trials: '{}' is not a trial of this run (1-{}, or 'last')\n", item, n);
      return false;
    }
    trials.push_back(t);
  }
  return true;
}

/// A group robot's learner updates as trajectory.csv's and economy.csv's rows, its name after the trial.
class RobotTrajectory final : public dqlcs::UpdateObserver {
public:
  RobotTrajectory(std::string robot, std::string& rows, std::string& economy)
      : robot_(std::move(robot)), rows_(rows), economy_(economy) {}
  void on_update(const dqlcs::UpdateRecord& r) override { rows_ += dqlcs::app::trajectory_row(r, robot_); }
  void on_economy(const dqlcs::EconomyRecord& r) override { economy_ += dqlcs::app::economy_row(r, robot_); }

private:
  std::string robot_;
  std::string& rows_;
  std::string& economy_;
};

/// `dqlcs run` on a scenario with [[robots]] of two or more (group.hpp).
int run_group(const dqlcs::app::RunArgs& a, const dqlcs::dsl::ScenarioModel& m) {
  namespace fs = std::filesystem;
  std::vector<std::string> unsupported;
  if (a.expert) unsupported.emplace_back("--expert");
  if (!a.save_rules.empty()) unsupported.emplace_back("--save-rules");
  if (!a.load_rules.empty()) unsupported.emplace_back("--load-rules");
  if (a.checkpoint_every > 0) unsupported.emplace_back("--checkpoint-every");
  if (!a.resume.empty()) unsupported.emplace_back("--resume");
  if (!unsupported.empty()) {
    std::string list;
    for (const auto& u : unsupported) list += (list.empty() ? "" : ", ") + u;
    std::cerr << fmt::format("dqlcs run: error: {} {} not yet for a group of robots ({} has {} [[robots]])\n", list,
                             unsupported.size() == 1 ? "is" : "are", a.scenario, m.robots.size());
    return kBadInput;
  }
  const std::string out = a.out.empty() ? fmt::format("out/{}", m.name) : a.out;
  std::string out_error;
  const auto out_dir = dqlcs::app::OutputDir::open(out, out_error); // before the run: a bad --out fails at once
  if (!out_dir) {
    std::cerr << "dqlcs run: error: " << out_error << '\n';
    return kBadInput;
  }
  const std::uint32_t n = m.plan.trials();
  std::uint32_t goals = 0, ran = 0;
  Progress progress(n, 0, a.quiet);
  dqlcs::app::GroupHooks hooks;
  const dqlcs::app::MemberTrial* last_trial = nullptr; // the group trial's last robot trial
  hooks.on_trial = [&](const dqlcs::app::MemberRun&, const dqlcs::app::MemberTrial& t) {
    goals += t.record.result.outcome == dqlcs::Outcome::goal;
    ++ran;
    last_trial = &t;
  };
  hooks.on_group_trial = [&](std::uint32_t g, dqlcs::SimTime) { // one progress line a group trial
    progress.update(g,
                    trial_detail(goals, last_trial ? to_string(last_trial->record.result.outcome) : "down",
                                 last_trial ? last_trial->record.result.cycles : 0));
    last_trial = nullptr;
  };
  // --path: each robot's trace through its own path recorder; --trajectory: its updates.
  std::vector<std::uint32_t> drawn = {1, 17};
  if (!a.path_trials.empty() && !path_trials(a.path_trials, n, drawn)) return kBadInput;
  const bool paths = a.path || !a.path_trials.empty();
  std::vector<std::unique_ptr<dqlcs::app::PathRecorder>> recorders;
  std::vector<dqlcs::app::PathPoint> points;
  std::string trajectory(dqlcs::app::with_robot_column(dqlcs::app::kTrajectoryCsvHeader));
  std::string economy(dqlcs::app::with_robot_column(dqlcs::app::kEconomyCsvHeader));
  std::vector<std::unique_ptr<RobotTrajectory>> observers;
  bool bba = false;
  for (std::size_t i = 0; i < m.robots.size(); ++i) {
    bba = bba || dqlcs::app::has_bba(m.member(i));
    if (paths) {
      recorders.push_back(std::make_unique<dqlcs::app::PathRecorder>(m.member(i)));
      hooks.traces.push_back(recorders.back().get());
    }
    if (a.trajectory) {
      observers.push_back(std::make_unique<RobotTrajectory>(m.robots[i].name, trajectory, economy));
      hooks.observers.push_back(observers.back().get());
    }
  }
  if (paths) {
    const auto count = hooks.on_trial;
    hooks.on_trial = [&, count](const dqlcs::app::MemberRun& r, const dqlcs::app::MemberTrial& t) {
      count(r, t);
      std::size_t i = 0;
      while (m.robots[i].name != r.name) ++i;
      for (auto& p : recorders[i]->end_trial(t.record, t.final_pose, t.estop)) {
        p.robot = r.name;
        points.push_back(std::move(p));
      }
    };
  }
  const auto group = dqlcs::app::run_group(m, hooks);
  auto files = dqlcs::app::group_output_files(m, group, {a.command});
  if (a.trajectory) {
    files.emplace_back("trajectory.csv", trajectory);
    if (bba) files.emplace_back("economy.csv", economy);
  }
  if (paths) {
    std::string csv = dqlcs::app::with_robot_column(dqlcs::app::kPathCsvHeader);
    for (const auto& p : points) csv += dqlcs::app::path_row(p, p.robot);
    files.emplace_back("path.csv", csv);
    files.emplace_back("path.svg", dqlcs::app::paths_figure(m, points, drawn, n));
  }
  const auto& runs = group.members;
  dqlcs::app::OutputSet set(out);
  set.write(files);
  set.commit();
  std::cout << fmt::format("{}: seed {}, {} group trials of {} robots: {} robot trials, {} goal\n", m.name, m.seed, n,
                           runs.size(), ran, goals);
  for (const auto& r : runs) {
    std::uint32_t g = 0;
    for (const auto& t : r.trials) g += t.record.result.outcome == dqlcs::Outcome::goal;
    const std::size_t k = std::min<std::size_t>(10, r.trials.size());
    double last = 0.0;
    for (std::size_t i = r.trials.size() - k; i < r.trials.size(); ++i) last += r.trials[i].record.result.cycles;
    if (k == 0)
      std::cout << fmt::format("  {}: no trials (down throughout), so no mean\n", r.name);
    else
      std::cout << fmt::format("  {}: {} trials, {} goal; mean cycles last {} {:.2f}\n", r.name, r.trials.size(), g, k,
                               last / static_cast<double>(k));
  }
  std::cout << "wrote";
  for (const auto& f : files) std::cout << ' ' << (fs::path(out) / f.first).string();
  std::cout << '\n';
  return kOk;
}

int run(dqlcs::app::RunArgs a) {
  namespace fs = std::filesystem;
  std::optional<dqlcs::app::Checkpoint> resumed;
  std::string out;
  std::string shown_out; ///< as the user gave it, for the "wrote" line
  if (!a.resume.empty()) {
    // The run's own arguments and working directory come back from the checkpoint; the
    // outputs go where the checkpoint is, whatever the directory is called now.
    resumed = read_checkpoint(a.resume);
    if (!resumed) return kBadInput;
    out = fs::absolute(a.resume).lexically_normal().string();
    shown_out = a.resume;
    const bool quiet = a.quiet;
    a = resumed->args;
    a.quiet = quiet;
    std::error_code ec;
    fs::current_path(resumed->cwd, ec);
    if (ec) {
      std::cerr << fmt::format("dqlcs run: error: --resume: the run was started in {}, which is gone ({}); its "
                               "paths are relative to it\n",
                               resumed->cwd, ec.message());
      return kBadInput;
    }
  } else if (a.scenario.empty()) {
    std::cerr << "dqlcs run: error: give a scenario file, or --resume DIR to continue a checkpointed run\n";
    return kBadInput;
  }
  auto model = load(a.scenario, a.sets, true);
  if (!model) return kBadInput;
  if (resumed && !same_scenario(*resumed, *model)) return kBadInput;
  if (a.seed) model->set_seed(*a.seed);
  if (a.trials) model->plan.resize(*a.trials);
  if (!model->robots.empty()) return run_group(a, *model);
  if (a.expert && model->expert.empty()) {
    std::cerr << a.scenario << ": error: --expert needs an [expert] table of rules in the scenario\n";
    return kBadInput;
  }
  if (a.expert && model->arch.modules.size() > 1) {
    std::cerr << a.scenario
              << ": error: --expert scripts a single [learner]; with [[modules]], [expert] is the "
                 "aliasing probe's reference (dqlcs sweep and compare)\n";
    return kBadInput;
  }
  if (out.empty()) out = shown_out = a.out.empty() ? fmt::format("out/{}", model->name) : a.out;
  const std::uint32_t n = model->plan.trials();

  std::optional<dqlcs::app::SavedRules> start_rules;
  dqlcs::app::RunSettings settings;
  dqlcs::app::Provenance how; // beside the run, for summary.json
  if (!a.load_rules.empty() && resumed) {
    how.load_rules_sha256 = resumed->load_rules_sha256; // the rule bases are the checkpoint's now
  } else if (!a.load_rules.empty()) {
    auto loaded = dqlcs::app::load_rules_file(a.load_rules, *model);
    for (const auto& e : loaded.errors) std::cerr << e.to_string() << '\n';
    if (!loaded.ok()) return kBadInput;
    start_rules = std::move(loaded.value);
    how.load_rules_sha256 = start_rules->sha256;
  }
  settings.start_from = start_rules ? &*start_rules : nullptr;
  how.load_rules_file = a.load_rules;
  how.command = a.command;
  settings.expert = a.expert;
  settings.trajectory = a.trajectory;
  settings.path = a.path || !a.path_trials.empty();
  if (!a.path_trials.empty() && !path_trials(a.path_trials, n, settings.path_trials)) return kBadInput;
  if (resumed) settings.resume = &resumed->state;
  std::uint32_t goals = 0; // for the progress line; a resumed run's earlier goals are counted at the end
  Progress progress(n, settings.resume != nullptr ? settings.resume->done : 0, a.quiet);
  settings.on_trial = [&](const dqlcs::TrialRecord& t) {
    goals += t.result.outcome == dqlcs::Outcome::goal;
    progress.update(t.trial, trial_detail(goals, to_string(t.result.outcome), t.result.cycles));
  };
  std::string out_error;
  const auto out_dir = dqlcs::app::OutputDir::open(out, out_error); // before the run: a bad --out fails at once
  if (!out_dir) {
    std::cerr << "dqlcs run: error: " << out_error << '\n';
    return kBadInput;
  }
  // The new set is written beside --out as the run goes; a checkpointed run writes its growing
  // files into --out itself, beside the checkpoint (checkpoint-trials.csv ...), so that they
  // outlive a killed run, and they join the set at the end.
  dqlcs::app::OutputSet set(out_dir->path());
  const std::string checkpoint = (fs::path(out) / dqlcs::app::kCheckpointFile).string();
  settings.stream_dir = a.checkpoint_every > 0 ? out : set.staging();
  settings.stream_prefix = a.checkpoint_every > 0 ? "checkpoint-" : "";
  if (a.checkpoint_every > 0) {
    dqlcs::app::Checkpoint c;
    c.tool = dqlcs::app::kToolVersion;
    c.cwd = resumed ? resumed->cwd : fs::current_path().string();
    c.args = a;
    c.scenario_sha256 = dqlcs::app::sha256_hex(model->source);
    c.includes = dqlcs::app::include_hashes(*model);
    c.load_rules_sha256 = how.load_rules_sha256;
    settings.checkpoint_every = a.checkpoint_every;
    settings.on_checkpoint = [c, &checkpoint](const dqlcs::app::RunState& s) mutable {
      c.state = s;
      dqlcs::app::write_file_atomically(checkpoint, dqlcs::app::checkpoint_text(c));
    };
  }
  dqlcs::app::RunResult r = dqlcs::app::run_scenario(*model, settings);

  auto files = dqlcs::app::output_files(*model, r, a.expert, how);
  // --save-rules into --out (or a folder in it) belongs to the set; elsewhere it is a file of its own.
  const fs::path rules_in_out = a.save_rules.empty()
      ? fs::path()
      : fs::path(dqlcs::app::real_path(a.save_rules)).lexically_relative(out_dir->path());
  const bool rules_in_set = !rules_in_out.empty() && *rules_in_out.begin() != "..";
  if (rules_in_set) files.emplace_back(rules_in_out.generic_string(), dqlcs::app::save_rules(*model, *r.agent));
  for (const auto& [name, file] : r.streamed)
    if (fs::path(file).parent_path() != fs::path(set.staging())) set.adopt(file, name);
  set.write(files);
  set.commit(); // the old set, and any checkpoint in it, go
  if (rules_in_set) files.pop_back();
  if (!a.save_rules.empty() && !rules_in_set)
    dqlcs::app::write_output_file(a.save_rules, dqlcs::app::save_rules(*model, *r.agent));

  goals = 0;
  for (const auto& t : r.trials) goals += t.result.outcome == dqlcs::Outcome::goal;
  const std::uint32_t k = std::min<std::uint32_t>(10, n);
  std::cout << fmt::format("{}: seed {}, {} trials: {} goal, {} not; mean cycles first {} {:.2f}, last {} {:.2f}\n",
                           model->name, model->seed, n, goals, n - goals, k, dqlcs::mean_cycles(r.trials, 1, k), k,
                           dqlcs::mean_cycles(r.trials, n - k + 1, n));
  std::cout << "wrote";
  for (const auto& f : r.streamed) std::cout << ' ' << (fs::path(shown_out) / f.first).string();
  for (const auto& f : files) std::cout << ' ' << (fs::path(shown_out) / f.first).string();
  if (!a.save_rules.empty()) std::cout << ' ' << a.save_rules;
  std::cout << '\n';
  return kOk;
}

} // namespace

Command add_run(CLI::App& parent, const Invocation& invocation) {
  auto a = std::make_shared<dqlcs::app::RunArgs>();
  a->command = invocation.command_line;
  auto* cmd = parent.add_subcommand(
      "run",
      "Run a scenario's sessions and trials; write trials.csv, rules-<module>.csv, summary.json, learning-curve.svg");
  cmd->add_option("scenario", a->scenario, "Scenario file (TOML); not with --resume")->type_name("FILE");
  cmd->add_option("--seed", a->seed, "Seed of every random stream (default: the scenario's [scenario] seed)")
      ->check(seed_range());
  cmd->add_option("--trials", a->trials, "Number of trials (default: the scenario's; more extend its last start block)")
      ->check(CLI::Range(1U, 10'000'000U));
  cmd->add_option("--out", a->out, "Output directory (default: out/<scenario name>)")->type_name("DIR");
  cmd->add_flag("--trajectory", a->trajectory,
                "Also write trajectory.csv: one row per learner update, full precision; with a learner = \"bba\" "
                "module also economy.csv: one row per change of a classifier's strength");
  cmd->add_flag("--path", a->path,
                "Also write path.csv (the robot's true pose at each decision, its condition and action, how each "
                "trial ended and what set off an E-stop) and path.svg (trials 1 and 17 over the room, Fig. 6.6)");
  cmd->add_option("--path-trials", a->path_trials,
                  "The trials path.svg draws, e.g. 1,17,last (implies --path; default 1,17)")
      ->type_name("TRIALS");
  cmd->add_flag("--expert", a->expert, "Run the scenario's scripted [expert] policy instead of learning");
  cmd->add_flag("-q,--quiet", a->quiet, "No progress on stderr, only the summary");
  cmd->add_option("--save-rules", a->save_rules, "Save every module's rule base at the end (dqlcs-rules format)")
      ->check(writable_file())
      ->type_name("FILE");
  add_set_option(*cmd, a->sets, "Override a scenario key, KEY=VALUE (repeatable), e.g. timing.hold_s=0.5");
  cmd->add_option("--load-rules", a->load_rules,
                  "Warm start from a saved rule base: its modules replace the scenario's fresh ones; trial numbers "
                  "and random streams start afresh, so this is not a resume")
      ->type_name("FILE");
  cmd->add_option("--checkpoint-every", a->checkpoint_every,
                  "Every N trials, save all the run needs to go on to DIR/checkpoint.dqlcs (atomically; removed "
                  "when the run finishes)")
      ->check(CLI::Range(1U, 10'000'000U));
  auto* resume_opt = cmd->add_option("--resume", a->resume,
                                     "Continue the checkpointed run in DIR with the arguments it was started with "
                                     "(only --quiet may be added); "
                                     "its files come out byte-identical to an uninterrupted run's")
                         ->type_name("DIR");
  for (auto* o : cmd->get_options())
    if (o != resume_opt && o->get_name() != "--quiet" && o->get_name() != "--help") resume_opt->excludes(o);
  return {cmd, [a] { return run(*a); }};
}

} // namespace dqlcs::cli
