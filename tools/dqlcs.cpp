// The dqlcs command: run and check TOML scenarios of the thesis's robot-learning experiments.
// Exit status: 0 ok, 2 bad usage or bad scenario, 1 anything else.
#include "dqlcs/app/measure/aliasing.hpp"
#include "dqlcs/app/measure/calibrate.hpp"
#include "dqlcs/app/measure/compare.hpp"
#include "dqlcs/app/running/group.hpp"
#include "dqlcs/app/measure/threads.hpp"
#include "dqlcs/app/output/provenance.hpp"
#include "dqlcs/app/measure/report.hpp"
#include "dqlcs/app/running/rule_file.hpp"
#include "dqlcs/app/running/run.hpp"
#include "dqlcs/app/output/sha256.hpp"
#include "dqlcs/app/measure/shard.hpp"
#include "dqlcs/app/measure/sweep.hpp"
#include "dqlcs/app/output/text.hpp"
#include "dqlcs/app/measure/what_if.hpp"
#include "dqlcs/app/timing/chrome_trace.hpp"
#include "dqlcs/app/timing/cycle_timing.hpp"

#include "dqlcs/dsl/scenario.hpp"
#include "dqlcs/dsl/suggest.hpp"
#include "dqlcs/dsl/text_file.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <sys/ioctl.h>
#include <thread>
#include <unistd.h>

namespace {

constexpr int kOk = 0;
constexpr int kFailure = 1;
constexpr int kBadInput = 2;

/// Loads a scenario, with `--set KEY=VALUE` overrides; prints every error. A group of robots
/// ([[robots]], group.hpp) is an error unless `group_ok`: only check, run, sweep, compare and
/// timing take one so far.
std::optional<dqlcs::dsl::ScenarioModel> load(const std::string& path, const std::vector<std::string>& sets = {},
                                              bool group_ok = false) {
  std::vector<dqlcs::dsl::Override> overrides;
  for (const auto& s : sets) {
    auto o = dqlcs::dsl::parse_override(s);
    if (!o) {
      std::cerr << "dqlcs: error: --set takes KEY=VALUE (e.g. timing.hold_s=0.5), not '" << s << "'\n";
      return std::nullopt;
    }
    overrides.push_back(*o);
  }
  auto r = dqlcs::dsl::load_scenario_file(path, overrides);
  constexpr std::size_t kShown = 25; // every error of the file, up to this many
  for (std::size_t i = 0; i < std::min(kShown, r.errors.size()); ++i) {
    auto& e = r.errors[i];
    // An error without a place in the file came from an override: name the argument it came from
    // (the last that sets the key: it is the one that stands).
    if (e.loc.line == 0)
      for (std::size_t k = overrides.size(); k-- > 0;) {
        const std::string& key = overrides[k].key;
        const std::string first = key.substr(0, key.find('.'));
        const std::string last = key.substr(key.rfind('.') + 1);
        if (e.message.find(key) != std::string::npos || e.message.find("'" + first + "'") != std::string::npos ||
            e.message.find("'" + last + "'") != std::string::npos) {
          e.message += fmt::format(" (from --set #{} '{}')", k + 1, sets[k]);
          break;
        }
      }
    std::cerr << e.to_string() << '\n';
  }
  if (!r.ok()) {
    if (r.errors.size() > kShown)
      std::cerr << fmt::format("... and {} more: {} errors; nothing was run\n", r.errors.size() - kShown,
                               r.errors.size());
    else if (r.errors.size() > 1)
      std::cerr << fmt::format("{} errors; nothing was run\n", r.errors.size());
    return std::nullopt;
  }
  for (const auto& w : r.value->warnings) std::cerr << w.to_string() << '\n';
  if (!group_ok && !r.value->robots.empty()) {
    std::cerr << fmt::format("{}: error: a group of {} robots ([[robots]]) runs with dqlcs check, run, sweep, "
                             "compare and timing; this command takes one robot so far\n",
                             path, r.value->robots.size());
    return std::nullopt;
  }
  return std::move(r.value);
}

/// `run`'s progress, on stderr (stdout keeps the summary): on a terminal one line redrawn in
/// place, at most ten times a second, cut to the terminal's width; otherwise a plain line at
/// every tenth of the run. Wall-clock time appears here only, never in an output file.
class Progress {
public:
  /// `first`: trials done before this process started (a resumed run's), not in its rate.
  Progress(std::uint32_t total, std::uint32_t first, bool quiet)
      : total_(total), first_(first), quiet_(quiet), tty_(::isatty(::fileno(stderr)) != 0), start_(Clock::now()),
        drawn_(start_) {}

  void update(std::uint32_t trial, std::uint32_t goals, std::string_view last, std::uint32_t cycles) {
    if (quiet_) return;
    const auto now = Clock::now();
    const bool end = trial == total_;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0.0 ? (trial - first_) / elapsed : 0.0;
    const std::string left = rate > 0.0 ? duration_text((total_ - trial) / rate) : "?";
    if (!tty_) {
      const std::uint32_t step = std::max<std::uint32_t>(1, total_ / 10);
      if (trial % step == 0 || end)
        std::cerr << fmt::format("trial {}/{} ({:.0f}%): {:.0f} trials/s, {} left, {} goals so far\n", trial, total_,
                                 100.0 * trial / total_, rate, left, goals);
      return;
    }
    if (!end && now - drawn_ < std::chrono::milliseconds(100)) return;
    drawn_ = now;
    const std::size_t width = terminal_width();
    std::string text = fmt::format(" {}/{} {:3.0f}%  {:.0f} trials/s  {} left  goals {}  last: {} in {} cycles", trial,
                                   total_, 100.0 * trial / total_, rate, left, goals, last, cycles);
    // A bar in what room is left, at least 10 wide; the line never reaches the last column.
    const std::size_t room = width - 1;
    if (text.size() + 12 <= room) {
      const std::size_t bar = std::min<std::size_t>(30, room - text.size() - 2);
      const auto filled = static_cast<std::size_t>(static_cast<double>(bar) * trial / total_);
      text = "[" + std::string(filled, '#') + std::string(bar - filled, ' ') + "]" + text;
    }
    if (text.size() > room) text.resize(room);
    std::cerr << '\r' << text << std::string(room - text.size(), ' ') << (end ? "\n" : "") << std::flush;
  }

private:
  using Clock = std::chrono::steady_clock;
  static std::string duration_text(double s) {
    if (s < 60) return fmt::format("{:.0f} s", s);
    if (s < 3600) return fmt::format("{:.0f} min {:02.0f} s", std::floor(s / 60), std::fmod(s, 60));
    return fmt::format("{:.0f} h {:02.0f} min", std::floor(s / 3600), std::fmod(s / 60, 60));
  }
  static std::size_t terminal_width() {
    winsize w{};
    if (::ioctl(::fileno(stderr), TIOCGWINSZ, &w) == 0 && w.ws_col >= 20) return w.ws_col;
    return 80;
  }
  std::uint32_t total_;
  std::uint32_t first_;
  bool quiet_;
  bool tty_;
  Clock::time_point start_;
  Clock::time_point drawn_;
};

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

/// `dqlcs run` on a scenario with [[robots]] of two or more (group.hpp).
int run_group(const dqlcs::app::RunArgs& a, const dqlcs::dsl::ScenarioModel& m) {
  namespace fs = std::filesystem;
  std::vector<std::string> unsupported;
  if (a.expert) unsupported.emplace_back("--expert");
  if (a.trajectory) unsupported.emplace_back("--trajectory");
  if (a.path || !a.path_trials.empty()) unsupported.emplace_back("--path");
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
    progress.update(g, goals, last_trial ? to_string(last_trial->record.result.outcome) : "down",
                    last_trial ? last_trial->record.result.cycles : 0);
    last_trial = nullptr;
  };
  const auto group = dqlcs::app::run_group(m, hooks);
  const auto files = dqlcs::app::group_output_files(m, group, a.command);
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
    std::cout << fmt::format("  {}: {} trials, {} goal; mean cycles last {} {:.2f}\n", r.name, r.trials.size(), g, k,
                             k == 0 ? 0.0 : last / static_cast<double>(k));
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
  if (!a.load_rules.empty() && resumed) {
    settings.load_rules_sha256 = resumed->load_rules_sha256; // the rule bases are the checkpoint's now
  } else if (!a.load_rules.empty()) {
    auto loaded = dqlcs::app::load_rules_file(a.load_rules, *model);
    for (const auto& e : loaded.errors) std::cerr << e.to_string() << '\n';
    if (!loaded.ok()) return kBadInput;
    start_rules = std::move(loaded.value);
    settings.load_rules_sha256 = start_rules->sha256;
  }
  settings.start_from = start_rules ? &*start_rules : nullptr;
  settings.load_rules_file = a.load_rules;
  settings.command = a.command;
  settings.expert = a.expert;
  settings.trajectory = a.trajectory;
  settings.path = a.path || !a.path_trials.empty();
  if (!a.path_trials.empty()) {
    settings.path_trials.clear();
    for (const auto& item : dqlcs::app::csv_split(a.path_trials)) {
      std::uint32_t t = 0;
      const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), t);
      if (item == "last") {
        t = 0;
      } else if (ec != std::errc{} || end != item.data() + item.size() || t == 0 || t > n) {
        std::cerr << fmt::format("error: --path-trials: '{}' is not a trial of this run (1-{}, or 'last')\n", item, n);
        return kBadInput;
      }
      settings.path_trials.push_back(t);
    }
  }
  if (resumed) settings.resume = &resumed->state;
  std::uint32_t goals = 0; // for the progress line; a resumed run's earlier goals are counted at the end
  Progress progress(n, settings.resume != nullptr ? settings.resume->done : 0, a.quiet);
  settings.on_trial = [&](const dqlcs::TrialRecord& t) {
    goals += t.result.outcome == dqlcs::Outcome::goal;
    progress.update(t.trial, goals, to_string(t.result.outcome), t.result.cycles);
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
  dqlcs::app::OutputSet set(out);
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
    c.load_rules_sha256 = settings.load_rules_sha256;
    settings.checkpoint_every = a.checkpoint_every;
    settings.on_checkpoint = [c, &checkpoint](const dqlcs::app::RunState& s) mutable {
      c.state = s;
      dqlcs::app::write_file_atomically(checkpoint, dqlcs::app::checkpoint_text(c));
    };
  }
  dqlcs::app::RunResult r = dqlcs::app::run_scenario(*model, settings);

  auto files = dqlcs::app::output_files(*model, r, a.expert);
  // --save-rules into --out belongs to the set; elsewhere it is a file of its own.
  const fs::path rules_path = fs::path(a.save_rules).lexically_normal();
  const bool rules_in_set = !a.save_rules.empty() && rules_path.parent_path() == fs::path(out).lexically_normal();
  if (rules_in_set) files.emplace_back(rules_path.filename().string(), dqlcs::app::save_rules(*model, *r.agent));
  for (const auto& [name, file] : r.streamed)
    if (fs::path(file).parent_path() != fs::path(set.staging())) set.adopt(file, name);
  set.write(files);
  set.commit(); // the old set, and any checkpoint in it, go
  if (rules_in_set) files.pop_back();
  if (!a.save_rules.empty() && !rules_in_set)
    dqlcs::app::write_file_atomically(a.save_rules, dqlcs::app::save_rules(*model, *r.agent));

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

struct TimingArgs {
  std::vector<std::string> sets;
  std::string scenario;
  std::optional<std::uint64_t> seed;
  std::optional<std::uint64_t> cycles;
  std::string trace;
  std::string format = "text";
  std::string vary;
  std::string seeds; ///< --vary over these seeds
  unsigned jobs = 0; ///< 0: all cores
  std::string plot;
};

/// "timing.modem_baud=1200,2400" -> key and values.
bool split_vary(const std::string& text, std::string& key, std::vector<std::string>& values) {
  const auto o = dqlcs::dsl::parse_override(text);
  if (!o) return false;
  key = o->key;
  std::string rest = o->value;
  for (std::size_t p = 0; p <= rest.size();) {
    const auto comma = rest.find(',', p);
    const std::string v = rest.substr(p, comma == std::string::npos ? std::string::npos : comma - p);
    if (v.empty()) return false;
    values.push_back(v);
    if (comma == std::string::npos) break;
    p = comma + 1;
  }
  return !values.empty();
}

using dqlcs::app::parse_format;

int timing(const TimingArgs& a) {
  const dqlcs::app::Format format = parse_format(a.format);
  if (!a.vary.empty()) {
    std::string key;
    std::vector<std::string> values;
    if (!split_vary(a.vary, key, values)) {
      std::cerr << "dqlcs timing: error: --vary takes KEY=V1,V2,... (e.g. timing.modem_baud=1200,2400,9600)\n";
      return kBadInput;
    }
    if (!a.trace.empty()) {
      std::cerr << "dqlcs timing: error: --trace records one run; it does not go with --vary\n";
      return kBadInput;
    }
    for (const auto& v : values) {
      char* end = nullptr;
      const double x = std::strtod(v.c_str(), &end);
      if (end != v.c_str() + v.size() || !std::isfinite(x)) {
        std::cerr << fmt::format("dqlcs timing: error: --vary {}: '{}' is not a number; --vary sweeps a numeric "
                                 "key (use --set for any other)\n",
                                 key, v);
        return kBadInput;
      }
    }
    auto model = load(a.scenario, a.sets, true);
    if (!model) return kBadInput;
    if (!model->robots.empty()) {
      std::cerr << fmt::format("dqlcs timing: error: {} is a group of {} robots ([[robots]]); --vary sweeps one "
                               "robot's cycle so far (time the group without --vary)\n",
                               a.scenario, model->robots.size());
      return kBadInput;
    }
    dqlcs::app::WhatIfSettings ws;
    for (const auto& text : a.sets) ws.sets.push_back(*dqlcs::dsl::parse_override(text)); // load() checked them
    if (!a.seeds.empty()) {
      std::string error;
      ws.seeds = dqlcs::app::parse_seeds(a.seeds, error);
      if (ws.seeds.empty()) {
        std::cerr << "dqlcs timing: error: " << error << '\n';
        return kBadInput;
      }
    } else if (a.seed) {
      ws.seeds = {*a.seed};
    }
    ws.max_cycles = a.cycles;
    ws.jobs = a.jobs > 0 ? a.jobs : std::max(1U, std::thread::hardware_concurrency());
    std::vector<dqlcs::dsl::Diagnostic> errors;
    const auto rows = dqlcs::app::what_if(a.scenario, key, values, ws, errors);
    for (const auto& e : errors) std::cerr << e.to_string() << '\n';
    if (!errors.empty()) return kBadInput;
    std::cout << dqlcs::app::format_what_if(key, rows, format);
    std::string plot = a.plot;
    if (plot.empty()) {
      std::string safe = key;
      std::replace(safe.begin(), safe.end(), '.', '-');
      plot = fmt::format("out/{}/whatif-{}.svg", model->name, safe);
    }
    dqlcs::app::write_file_atomically(plot, dqlcs::app::what_if_svg(model->name, key, rows));
    if (format == dqlcs::app::Format::text) std::cout << "wrote " << plot << '\n';
    return kOk;
  }
  if (!a.seeds.empty()) {
    std::cerr << "dqlcs timing: error: --seeds goes with --vary; one timing run takes one --seed\n";
    return kBadInput;
  }
  auto model = load(a.scenario, a.sets, true);
  if (!model) return kBadInput;
  if (a.seed) model->set_seed(*a.seed);
  if (!model->robots.empty()) { // a group: each robot's cycle, and the bus
    const dqlcs::app::GroupTimingRun run = dqlcs::app::run_group_timing(*model, a.cycles, !a.trace.empty());
    std::cout << dqlcs::app::format_group_report(run.report, format);
    if (!a.trace.empty()) {
      dqlcs::app::write_file_atomically(a.trace, dqlcs::app::chrome_trace_json(run, *model));
      if (format == dqlcs::app::Format::text)
        std::cout << "wrote " << a.trace << " (open it in ui.perfetto.dev or chrome://tracing)\n";
    }
    return kOk;
  }
  const dqlcs::app::TimingRun run = dqlcs::app::run_timing(*model, a.cycles, !a.trace.empty());
  std::cout << dqlcs::app::format_report(run.report, format);
  if (!a.trace.empty()) {
    dqlcs::app::write_file_atomically(a.trace,
                                      dqlcs::app::chrome_trace_json(run.trace, *model, "dqlcs " + model->name));
    if (format == dqlcs::app::Format::text)
      std::cout << "wrote " << a.trace << " (open it in ui.perfetto.dev or chrome://tracing)\n";
  }
  return kOk;
}

struct SweepArgs {
  std::vector<std::string> scenarios;
  std::string seeds = "1-30";
  std::optional<std::uint32_t> trials;
  std::vector<std::string> sets;
  std::uint32_t last = 20;
  double criterion = 15.0;
  std::uint32_t bootstrap = 1000;
  unsigned jobs = 0;
  std::string out;
  bool keep_runs = false;
  std::string format = "text";
  std::string shard; ///< I/N: run only that slice, into --out
  bool resume = false;
};

/// The scenarios of a sweep or comparison, overrides and --trials applied; names must differ,
/// since each names its output directory. A scenario given as FILE@KEY=VALUE[@KEY=VALUE...] is a
/// variant: FILE with those overrides on top of --set, named <name>-<last key>-<value>..., so that
/// one file can be compared with itself under another choice.
std::optional<std::vector<dqlcs::dsl::ScenarioModel>> load_all(const std::vector<std::string>& paths,
                                                               const std::vector<std::string>& sets,
                                                               std::optional<std::uint32_t> trials) {
  std::vector<dqlcs::dsl::ScenarioModel> models;
  for (const auto& arg : paths) {
    const std::size_t slash = arg.rfind('/');
    const std::size_t at = arg.find('@', slash == std::string::npos ? 0 : slash);
    const std::string file = arg.substr(0, at);
    std::vector<std::string> variant;
    for (std::size_t p = at; p != std::string::npos;) {
      const std::size_t next = arg.find('@', p + 1);
      variant.push_back(arg.substr(p + 1, next == std::string::npos ? std::string::npos : next - p - 1));
      p = next;
    }
    std::vector<std::string> all_sets = sets;
    all_sets.insert(all_sets.end(), variant.begin(), variant.end());
    auto m = load(file, all_sets, true); // a group is measured by its [measure] robot
    if (!m) return std::nullopt;
    // Each override is named by the shortest end of its key that no other override of the
    // variant shares ("frozen_ties"; "locate.message" beside "approach.message").
    std::vector<std::string> keys;
    for (const auto& v : variant) keys.push_back(dqlcs::dsl::parse_override(v)->key); // load() checked them
    for (std::size_t k = 0; k < variant.size(); ++k) {
      std::size_t cut = keys[k].rfind('.');
      const auto shared = [&](std::size_t from) {
        const std::string end = keys[k].substr(from);
        for (std::size_t j = 0; j < keys.size(); ++j)
          if (j != k && keys[j].size() >= end.size() &&
              keys[j].compare(keys[j].size() - end.size(), end.size(), end) == 0)
            return true;
        return false;
      };
      while (cut != std::string::npos && cut > 0 && shared(cut + 1)) cut = keys[k].rfind('.', cut - 1);
      std::string part = (cut == std::string::npos ? keys[k] : keys[k].substr(cut + 1)) + "-" +
          dqlcs::dsl::parse_override(variant[k])->value;
      std::string safe; // an array's brackets and quotes go, its commas become '_'
      for (const char c : part)
        if (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')
          safe += c;
        else if (c != '[' && c != ']' && c != '"' && c != '\'' && c != ' ')
          safe += '_';
      m->name += "-" + safe;
    }
    if (trials) m->plan.resize(*trials);
    for (const auto& other : models)
      if (other.name == m->name) {
        std::cerr << fmt::format("dqlcs: error: {} and {} are both named '{}'; each scenario's results go to a "
                                 "directory of its name\n",
                                 other.file, m->file, m->name);
        return std::nullopt;
      }
    models.push_back(std::move(*m));
  }
  return models;
}

std::optional<dqlcs::app::SweepSettings> sweep_settings(const std::string& seeds_text,
                                                        const std::vector<std::string>& sets, unsigned jobs,
                                                        std::vector<std::uint64_t>& seeds) {
  std::string error;
  seeds = dqlcs::app::parse_seeds(seeds_text, error);
  if (seeds.empty()) {
    std::cerr << "dqlcs: error: " << error << '\n';
    return std::nullopt;
  }
  dqlcs::app::SweepSettings st;
  st.seeds_text = seeds_text;
  st.jobs = jobs != 0 ? jobs : std::max(1U, std::thread::hardware_concurrency());
  for (const auto& s : sets)
    if (auto o = dqlcs::dsl::parse_override(s)) st.overrides.push_back(*o);
  return st;
}

/// A combiner's aliasing (probe.aliased_decisions, ...), for every scenario whose final
/// session's driver reads other modules; over the last-N trials of the settings as they stand.
void add_aliasing_probe(dqlcs::app::SweepSettings& st) {
  st.probe = [last = st.metrics.last](const dqlcs::dsl::ScenarioModel& m) {
    return dqlcs::app::aliasing_probe(m, last);
  };
}

/// What sweep and compare both start from: the seeds, the settings and the loaded scenarios.
struct SweepInputs {
  std::vector<std::uint64_t> seeds;
  dqlcs::app::SweepSettings settings;
  std::vector<dqlcs::dsl::ScenarioModel> models;
};
std::optional<SweepInputs> prepare_sweep(const std::vector<std::string>& scenarios, const std::string& seeds_text,
                                         const std::vector<std::string>& sets, unsigned jobs,
                                         std::optional<std::uint32_t> trials, double criterion) {
  SweepInputs in;
  auto st = sweep_settings(seeds_text, sets, jobs, in.seeds);
  if (!st) return std::nullopt;
  auto models = load_all(scenarios, sets, trials);
  if (!models) return std::nullopt;
  in.settings = std::move(*st);
  in.settings.metrics.criterion = criterion;
  in.models = std::move(*models);
  return in;
}

/// Each scenario's folder under `out`, checked and locked before any run (so that a bad --out
/// fails at once), with the set being written into it (which appears at once, at the end).
struct SweepOutputs {
  std::vector<dqlcs::app::OutputDir> dirs;
  std::vector<std::unique_ptr<dqlcs::app::OutputSet>> sets;
  SweepOutputs() = default;
  SweepOutputs(SweepOutputs&&) = default;
  SweepOutputs& operator=(SweepOutputs&&) = default;
  SweepOutputs(const SweepOutputs&) = delete;
  SweepOutputs& operator=(const SweepOutputs&) = delete;
  ~SweepOutputs() { // the sets, then the folders last opened first: a parent made for them goes last
    sets.clear();
    while (!dirs.empty()) dirs.pop_back();
  }
};
std::optional<SweepOutputs> open_sweep_outputs(const std::vector<dqlcs::dsl::ScenarioModel>& models,
                                               const std::string& out, const char* command) {
  SweepOutputs o;
  std::set<std::string> names;
  for (const auto& m : models) {
    if (!names.insert(m.name).second) {
      std::cerr << fmt::format("dqlcs {}: error: two scenarios are named '{}'; their outputs would share "
                               "{}/{}: give one a --set scenario.name or a FILE@KEY=VALUE variant\n",
                               command, m.name, out, m.name);
      return std::nullopt;
    }
    std::string error;
    auto dir = dqlcs::app::OutputDir::open(out + "/" + m.name, error);
    if (!dir) {
      std::cerr << fmt::format("dqlcs {}: error: {}\n", command, error);
      return std::nullopt;
    }
    o.dirs.push_back(std::move(*dir));
    o.sets.push_back(std::make_unique<dqlcs::app::OutputSet>(o.dirs.back().path()));
  }
  return o;
}

/// The sweep's table on stdout and, with `out`, its files: what `sweep` and `merge` both write.
void write_sweep_outputs(const std::vector<dqlcs::app::ScenarioSweep>& rows, const dqlcs::app::SweepSettings& st,
                         const std::string& format_text, const std::string& out, SweepOutputs* outputs) {
  const auto format = parse_format(format_text);
  std::cout << dqlcs::app::format_sweep(rows, st, format);
  if (outputs == nullptr) return;
  for (std::size_t i = 0; i < rows.size(); ++i) dqlcs::app::write_sweep(*outputs->sets[i], rows[i], st);
  if (format == dqlcs::app::Format::text) {
    std::cout << "wrote";
    for (const auto& r : rows)
      std::cout << ' ' << out << '/' << r.model.name << "/{curve.csv,seeds.csv,sweep.json,rules-*.csv}";
    std::cout << '\n';
  }
}

int sweep_shard(const SweepArgs& a, SweepInputs& in);

int sweep(const SweepArgs& a) {
  auto in = prepare_sweep(a.scenarios, a.seeds, a.sets, a.jobs, a.trials, a.criterion);
  if (!in) return kBadInput;
  in->settings.metrics.last = a.last;
  in->settings.bootstrap = a.bootstrap;
  add_aliasing_probe(in->settings);
  if (!a.shard.empty()) return sweep_shard(a, *in);
  if (a.resume) {
    std::cerr << "dqlcs sweep: error: --resume continues a --shard I/N; a whole sweep starts afresh\n";
    return kBadInput;
  }
  if (a.keep_runs && a.out.empty()) {
    std::cerr << "dqlcs sweep: error: --keep-runs keeps each run under --out DIR; give --out\n";
    return kBadInput;
  }
  std::optional<SweepOutputs> outputs;
  if (!a.out.empty()) {
    outputs = open_sweep_outputs(in->models, a.out, "sweep");
    if (!outputs) return kBadInput;
    if (a.keep_runs)
      for (const auto& set : outputs->sets) in->settings.keep_runs.push_back(set->staging());
  }
  const auto rows = dqlcs::app::sweep(in->models, in->seeds, in->settings);
  write_sweep_outputs(rows, in->settings, a.format, a.out, outputs ? &*outputs : nullptr);
  return kOk;
}

/// "I/N" with I < N.
std::optional<std::pair<std::uint32_t, std::uint32_t>> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) return std::nullopt;
  std::uint32_t i = 0, n = 0;
  const auto whole = [](std::string_view s, std::uint32_t& v) {
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return !s.empty() && ec == std::errc{} && end == s.data() + s.size();
  };
  if (!whole(std::string_view(text).substr(0, slash), i) || !whole(std::string_view(text).substr(slash + 1), n) ||
      n == 0 || n > 100'000 || i >= n)
    return std::nullopt;
  return std::make_pair(i, n);
}

/// `sweep ... --shard I/N --out DIR [--resume]`: the slice's runs, each into a file of its own.
int sweep_shard(const SweepArgs& a, SweepInputs& in) {
  namespace fs = std::filesystem;
  const auto shard = parse_shard(a.shard);
  if (!shard) {
    std::cerr << fmt::format("dqlcs sweep: error: --shard takes I/N, the I-th of N slices counted from 0 (0/4 to "
                             "3/4), N at most 100000, not '{}'\n",
                             a.shard);
    return kBadInput;
  }
  if (a.out.empty() || a.keep_runs) {
    std::cerr << "dqlcs sweep: error: --shard writes its runs into --out DIR (a folder a shard, for dqlcs merge), "
                 "and keeps no runs' files (--keep-runs)\n";
    return kBadInput;
  }
  dqlcs::app::ShardManifest manifest;
  manifest.tool = dqlcs::app::kToolVersion;
  manifest.cwd = fs::current_path().string();
  std::tie(manifest.index, manifest.count) = *shard;
  manifest.scenarios = a.scenarios;
  manifest.sets = a.sets;
  manifest.seeds = a.seeds;
  manifest.trials = a.trials;
  manifest.last = a.last;
  manifest.criterion = a.criterion;
  manifest.bootstrap = a.bootstrap;
  for (const auto& m : in.models)
    manifest.hashes.push_back({m.name, dqlcs::app::sha256_hex(m.source), dqlcs::app::include_hashes(m)});
  std::string error;
  const auto dir = dqlcs::app::OutputDir::open(a.out, error); // locked: one process a shard
  if (!dir) {
    std::cerr << "dqlcs sweep: error: " << error << '\n';
    return kBadInput;
  }
  const std::string manifest_file = (fs::path(a.out) / dqlcs::app::kShardManifestFile).string();
  if (fs::exists(manifest_file)) {
    const auto text = dqlcs::dsl::read_text_file(manifest_file, dqlcs::dsl::kMaxRulesBytes, error);
    const auto old = text ? dqlcs::app::parse_shard_manifest(*text, error) : std::nullopt;
    if (!old) {
      std::cerr << fmt::format("{}: error: {}\n", manifest_file, error);
      return kBadInput;
    }
    if (!a.resume) {
      std::cerr << fmt::format("dqlcs sweep: error: {} already holds shard {}/{}; add --resume to continue it, or give "
                               "an empty folder\n",
                               a.out, old->index, old->count);
      return kBadInput;
    }
    if (dqlcs::app::shard_manifest_text(*old) != dqlcs::app::shard_manifest_text(manifest)) {
      std::cerr << fmt::format("dqlcs sweep: error: {} holds shard {}/{} of another sweep (other arguments, "
                               "working directory or scenario files); give the arguments it was started with, or "
                               "another folder\n",
                               a.out, old->index, old->count);
      return kBadInput;
    }
  } else {
    dqlcs::app::write_file_atomically(manifest_file, dqlcs::app::shard_manifest_text(manifest));
  }
  // A shard killed mid-write (SIGKILL) leaves a run's temporary file, never a partial run: the
  // lock says no other process writes here, so they go.
  for (const auto& m : in.models) {
    const fs::path runs = fs::path(a.out) / "runs" / m.name;
    std::error_code ec;
    if (fs::is_directory(runs, ec))
      for (const auto& e : fs::directory_iterator(runs))
        if (e.path().filename().string().find(".dqlcs-tmp-") != std::string::npos) fs::remove(e.path(), ec);
  }
  auto rows = dqlcs::app::begin_sweep(in.models, in.seeds, in.settings);
  const auto mine = dqlcs::app::shard_runs(in.models, in.seeds.size(), manifest.index, manifest.count);
  const auto file_of = [&](std::size_t k) {
    return dqlcs::app::run_file_path(a.out, in.models[k / in.seeds.size()].name, in.seeds[k % in.seeds.size()]);
  };
  std::vector<std::size_t> todo;
  for (const std::size_t k : mine) {
    const std::string file = file_of(k);
    if (a.resume && fs::exists(file)) {
      const auto text = dqlcs::dsl::read_text_file(file, dqlcs::dsl::kMaxRulesBytes, error);
      const auto run = text ? dqlcs::app::parse_run_file(*text, error) : std::nullopt;
      if (run)
        error = dqlcs::app::run_file_mismatch(*run, rows[k / in.seeds.size()], a.sets, in.seeds[k % in.seeds.size()]);
      if (run && error.empty()) continue; // complete and verified
      std::cerr << fmt::format("{}: {}; running it again\n", file, error);
    }
    todo.push_back(k);
  }
  dqlcs::app::StopSignals stop; // before the threads start, which then hold the signals too
  std::size_t next = 0, done = 0;
  std::exception_ptr failure;
  std::mutex lock;
  dqlcs::app::run_on_threads(in.settings.jobs, todo.size(), [&] {
    for (;;) {
      std::size_t k = 0;
      {
        const std::lock_guard<std::mutex> g(lock);
        if (next >= todo.size() || failure || stop.received() != 0) return;
        k = todo[next++];
      }
      try {
        const auto& s = rows[k / in.seeds.size()];
        dqlcs::app::RunFile f;
        f.tool = dqlcs::app::kToolVersion;
        f.scenario = s.model.name;
        f.sha256 = s.sha256;
        f.sets = a.sets;
        f.seed = in.seeds[k % in.seeds.size()];
        f.digest = dqlcs::app::run_digest(s, f.seed, in.settings);
        dqlcs::app::write_file_atomically(file_of(k), dqlcs::app::run_file_text(f));
        const std::lock_guard<std::mutex> g(lock);
        ++done;
      } catch (...) {
        const std::lock_guard<std::mutex> g(lock);
        if (!failure) failure = std::current_exception();
      }
    }
  });
  if (failure) std::rethrow_exception(failure);
  const std::size_t before = mine.size() - todo.size();
  if (const int sig = stop.received(); sig != 0 && before + done < mine.size()) {
    std::cerr << fmt::format("dqlcs sweep: shard {}/{} stopped by {} after {} of its {} runs ({} were done before); "
                             "the same command with --resume goes on from there\n",
                             manifest.index, manifest.count, sig == SIGINT ? "SIGINT" : "SIGTERM", before + done,
                             mine.size(), before);
    return 128 + sig;
  }
  std::cout << fmt::format("shard {}/{}: {} runs of {} ({} ran now, {} were done); wrote {}/runs/\n", manifest.index,
                           manifest.count, mine.size(), in.models.size() * in.seeds.size(), done, before, a.out);
  return kOk;
}

struct MergeArgs {
  std::vector<std::string> dirs;
  std::string out;
  std::string format = "text";
};

/// `merge DIR... --out OUT`: the shards' runs, checked and added up in (scenario, seed) order
/// into the files one `sweep --out OUT` writes.
int merge(const MergeArgs& a) {
  namespace fs = std::filesystem;
  std::vector<std::string> errors;
  const auto report_errors = [&] {
    for (std::size_t i = 0; i < errors.size() && i < 25; ++i) std::cerr << errors[i] << '\n';
    std::cerr << fmt::format("{} error{}; nothing was written\n", errors.size(), errors.size() == 1 ? "" : "s");
    return kBadInput;
  };
  std::vector<dqlcs::app::ShardManifest> shards;
  for (const auto& d : a.dirs) {
    const std::string file = (fs::path(d) / dqlcs::app::kShardManifestFile).string();
    std::string error;
    const auto text = dqlcs::dsl::read_text_file(file, dqlcs::dsl::kMaxRulesBytes, error);
    auto m = text ? dqlcs::app::parse_shard_manifest(*text, error) : std::nullopt;
    if (!m) {
      errors.push_back(fmt::format("{}: error: {}{}", file, error, text ? "" : " (is it a shard's folder?)"));
      continue;
    }
    shards.push_back(std::move(*m));
  }
  if (!errors.empty()) return report_errors();
  const auto& first = shards.front();
  std::vector<std::string> holder(first.count);
  for (std::size_t i = 0; i < shards.size(); ++i) {
    if (!dqlcs::app::same_sweep(first, shards[i])) {
      errors.push_back(fmt::format("{}: error: a shard of another sweep than {}'s (other arguments, tool version or "
                                   "scenario files)",
                                   a.dirs[i], a.dirs[0]));
      continue;
    }
    if (!holder[shards[i].index].empty())
      errors.push_back(fmt::format("{}: error: shard {}/{} again (also {})", a.dirs[i], shards[i].index, first.count,
                                   holder[shards[i].index]));
    holder[shards[i].index] = a.dirs[i];
  }
  for (std::uint32_t i = 0; i < first.count; ++i)
    if (holder[i].empty() && errors.size() < 25)
      errors.push_back(fmt::format("error: shard {}/{} is missing: give its folder too", i, first.count));
  if (!errors.empty()) return report_errors();

  // The sweep as the shards loaded it: from their working directory, and the same bytes.
  std::vector<std::string> dirs;
  for (const auto& d : a.dirs) dirs.push_back(fs::absolute(d).string());
  const std::string out = fs::absolute(a.out).lexically_normal().string();
  std::error_code ec;
  fs::current_path(first.cwd, ec);
  if (ec) {
    std::cerr << fmt::format("dqlcs merge: error: the shards ran in {}, which is not here ({}); their scenario paths "
                             "are relative to it\n",
                             first.cwd, ec.message());
    return kBadInput;
  }
  auto in = prepare_sweep(first.scenarios, first.seeds, first.sets, 1, first.trials, first.criterion);
  if (!in) return kBadInput;
  in->settings.metrics.last = first.last;
  in->settings.bootstrap = first.bootstrap;
  add_aliasing_probe(in->settings);
  for (std::size_t i = 0; i < in->models.size(); ++i) {
    const auto& m = in->models[i];
    if (dqlcs::app::sha256_hex(m.source) != first.hashes[i].sha256 ||
        dqlcs::app::include_hashes(m) != first.hashes[i].includes)
      errors.push_back(
          fmt::format("{}: error: the scenario (or a file it includes) has changed since the shards ran", m.file));
  }
  if (!errors.empty()) return report_errors();
  auto outputs = open_sweep_outputs(in->models, out, "merge");
  if (!outputs) return kBadInput;

  auto rows = dqlcs::app::begin_sweep(in->models, in->seeds, in->settings);
  std::vector<std::vector<std::size_t>> found(dirs.size(), std::vector<std::size_t>(in->models.size(), 0));
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = 0; j < in->seeds.size(); ++j) {
      const std::uint64_t seed = in->seeds[j];
      std::string at, shown; // the file, and as the command line named its folder
      for (std::size_t d = 0; d < dirs.size(); ++d) {
        const std::string file = dqlcs::app::run_file_path(dirs[d], rows[i].model.name, seed);
        if (!fs::exists(file)) continue;
        ++found[d][i];
        const std::string named = dqlcs::app::run_file_path(a.dirs[d], rows[i].model.name, seed);
        if (!at.empty()) {
          errors.push_back(
              fmt::format("{}: error: the run of {} seed {} is also in {}", named, rows[i].model.name, seed, shown));
          continue;
        }
        at = file;
        shown = named;
      }
      if (at.empty()) {
        const std::size_t k = i * in->seeds.size() + j;
        std::uint32_t owner = 0; // whose slice it is (worked out only when one is missing)
        while (owner + 1 < first.count) {
          const auto runs = dqlcs::app::shard_runs(in->models, in->seeds.size(), owner, first.count);
          if (std::binary_search(runs.begin(), runs.end(), k)) break;
          ++owner;
        }
        errors.push_back(fmt::format("{}: error: the run of {} seed {} is missing; it is shard {}/{}'s: run that "
                                     "shard again with --resume",
                                     dqlcs::app::run_file_path(holder[owner], rows[i].model.name, seed),
                                     rows[i].model.name, seed, owner, first.count));
        continue;
      }
      std::string error;
      const auto text = dqlcs::dsl::read_text_file(at, dqlcs::dsl::kMaxRulesBytes, error);
      auto run = text ? dqlcs::app::parse_run_file(*text, error) : std::nullopt;
      if (run) error = dqlcs::app::run_file_mismatch(*run, rows[i], first.sets, seed);
      if (!error.empty()) {
        errors.push_back(fmt::format("{}: error: {}", shown, error));
        continue;
      }
      if (errors.empty()) dqlcs::app::add_run(rows[i], j, std::move(run->digest));
    }
  // A run file of no seed of the sweep is a shard of something else.
  for (std::size_t d = 0; d < dirs.size(); ++d)
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const fs::path runs = fs::path(dirs[d]) / "runs" / rows[i].model.name;
      std::size_t files = 0;
      if (fs::is_directory(runs))
        for (const auto& e : fs::directory_iterator(runs)) files += e.path().extension() == ".run";
      if (files > found[d][i])
        errors.push_back(fmt::format("{}: error: {} run files are of no seed of this sweep ({})",
                                     (fs::path(a.dirs[d]) / "runs" / rows[i].model.name).string(), files - found[d][i],
                                     first.seeds));
    }
  if (!errors.empty()) return report_errors();
  dqlcs::app::end_sweep(rows, in->settings);
  write_sweep_outputs(rows, in->settings, a.format, a.out, &*outputs);
  return kOk;
}

struct CompareArgs {
  std::vector<std::string> scenarios;
  std::string seeds = "1-300";
  std::string metric = "last20";
  std::optional<std::uint32_t> trials;
  std::vector<std::string> sets;
  double criterion = 15.0;
  std::uint32_t bootstrap = 2000;
  unsigned jobs = 0;
  std::string format = "text";
  std::string plot;
};

int compare(const CompareArgs& a) {
  if (a.scenarios.size() < 2) {
    std::cerr << "dqlcs compare: error: give two or more scenarios\n";
    return kBadInput;
  }
  auto in = prepare_sweep(a.scenarios, a.seeds, a.sets, a.jobs, a.trials, a.criterion);
  if (!in) return kBadInput;
  const auto& seeds = in->seeds;
  const auto* models = &in->models;
  auto* st = &in->settings;
  if (const std::uint32_t n = dqlcs::app::last_n_of(a.metric)) st->metrics.last = n;
  st->bootstrap = 0; // compare shows no per-trial intervals: draw none
  add_aliasing_probe(*st);
  for (const auto& m : *models)
    if (dqlcs::app::metric_column(m, st->metrics, a.metric) < 0 &&
        (a.metric.rfind("probe.", 0) != 0 || st->probe(m).names.empty())) {
      std::cerr << fmt::format("dqlcs compare: error: unknown metric '{}' for scenario '{}'; use {}\n", a.metric,
                               m.name, dqlcs::app::kMetricHelp);
      return kBadInput;
    }
  const auto sweeps = dqlcs::app::sweep(*models, seeds, *st);
  const auto c = dqlcs::app::compare(sweeps, *st, a.metric, a.bootstrap);
  const auto format = parse_format(a.format);
  std::cout << dqlcs::app::format_comparison(c, format);
  if (!a.plot.empty()) {
    dqlcs::app::write_file_atomically(a.plot, dqlcs::app::comparison_svg(sweeps, c));
    if (format == dqlcs::app::Format::text) std::cout << "wrote " << a.plot << '\n';
  }
  return kOk;
}

struct ReportArgs {
  std::string seeds = "1-200";
  std::string out;
  std::string scenarios = "scenarios/thesis";
  std::vector<std::string> sets;
  std::uint32_t bootstrap = 1000;
  unsigned jobs = 0;
};

int report(const ReportArgs& a) {
  std::vector<std::uint64_t> seeds;
  auto st = sweep_settings(a.seeds, a.sets, a.jobs, seeds);
  if (!st) return kBadInput;
  dqlcs::app::ReportSettings rs;
  rs.scenarios_dir = a.scenarios;
  rs.seeds = seeds;
  rs.seeds_text = a.seeds;
  rs.jobs = st->jobs;
  rs.bootstrap = a.bootstrap;
  rs.overrides = st->overrides;
  std::vector<std::string> errors;
  std::string out_error;
  const auto out_dir = dqlcs::app::OutputDir::open(a.out, out_error);
  if (!out_dir) {
    std::cerr << "dqlcs report: error: " << out_error << '\n';
    return kBadInput;
  }
  const auto rep = dqlcs::app::run_report(rs, errors);
  for (const auto& e : errors) std::cerr << e << '\n';
  if (!rep) return kBadInput;
  out_dir->replace(rep->files);
  std::size_t holding = 0;
  for (const auto& v : rep->verdicts) {
    holding += v.holds;
    std::cout << fmt::format("{:<5} {:<56} {}\n", v.holds ? "holds" : "FAILS", v.id, v.measured);
  }
  std::cout << fmt::format(
      "{} of {} claims of chapter 6 hold over {} seeds ({}).\nwrote {}/index.html, {}/verdicts.json, "
      "{}/figures/*.svg and {}/data/\n",
      holding, rep->verdicts.size(), seeds.size(), a.seeds, a.out, a.out, a.out, a.out);
  return kOk;
}

struct CalibrateArgs {
  std::string seeds = "1-100";
  std::string out;
  std::string scenarios = "scenarios/thesis";
  std::vector<std::string> sets;
  std::string alphas = "0.02,0.05,0.1,0.2,0.3,0.5,0.7,0.9";
  std::string gammas = "0.3,0.5,0.6,0.7,0.75,0.8,0.85,0.9,0.95,0.99";
  unsigned jobs = 0;
};

/// "0.1,0.5" -> numbers in [lo, hi]; nullopt (with a message) for anything else.
std::optional<std::vector<double>> number_list(const std::string& option, const std::string& text, double lo,
                                               double hi) {
  std::vector<double> out;
  for (const auto& item : dqlcs::app::csv_split(text)) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || !std::isfinite(v) || v < lo || v > hi) {
      std::cerr << fmt::format("dqlcs calibrate: error: {} takes numbers from {} to {} separated by commas, not '{}'\n",
                               option, lo, hi, item);
      return std::nullopt;
    }
    out.push_back(v);
  }
  return out;
}

int calibrate(const CalibrateArgs& a) {
  std::vector<std::uint64_t> seeds;
  auto st = sweep_settings(a.seeds, a.sets, a.jobs, seeds);
  if (!st) return kBadInput;
  const auto alphas = number_list("--alpha", a.alphas, 0.0, 1.0);
  const auto gammas = number_list("--gamma", a.gammas, 0.0, 1.0);
  if (!alphas || !gammas) return kBadInput;
  auto approach = load(a.scenarios + "/approach_goal.toml", a.sets);
  auto locate = load(a.scenarios + "/locate_goal.toml", a.sets);
  if (!approach || !locate) return kBadInput;
  std::vector<std::string> errors;
  const auto thesis = dqlcs::app::read_thesis_rules(a.scenarios + "/thesis-tables.csv", errors);
  for (const auto& e : errors) std::cerr << e << '\n';
  if (!errors.empty()) return kBadInput;
  std::optional<dqlcs::app::OutputDir> out_dir;
  if (!a.out.empty()) {
    std::string out_error;
    out_dir = dqlcs::app::OutputDir::open(a.out, out_error);
    if (!out_dir) {
      std::cerr << "dqlcs calibrate: error: " << out_error << '\n';
      return kBadInput;
    }
  }
  const auto c = dqlcs::app::calibrate(*approach, *locate, thesis, *alphas, *gammas, seeds, *st);
  std::cout << dqlcs::app::calibration_text(c);
  if (!a.out.empty()) {
    out_dir->replace(
        {{"calibration.csv", dqlcs::app::calibration_csv(c)}, {"residual.svg", dqlcs::app::calibration_svg(c)}});
    std::cout << fmt::format("wrote {}/calibration.csv and {}/residual.svg\n", a.out, a.out);
  }
  return kOk;
}

int check(const std::string& path, const std::vector<std::string>& sets, bool print) {
  auto model = load(path, sets, true);
  if (!model) return kBadInput;
  const auto& m = *model;
  if (print) { // the effective scenario alone, so that it can be saved and checked or run again
    std::cout << m.effective;
    return kOk;
  }
  std::cout << fmt::format("{}: ok: scenario '{}', {} trials in {} session(s) from {} start pose(s)\n", path, m.name,
                           m.plan.trials(), m.plan.sessions.size(), m.world.starts.size());
  for (const auto& inc : m.includes)
    std::cout << fmt::format("  includes {} (from {}:{})\n", inc.path, inc.from, inc.at.line);
  for (std::uint32_t u = 0; u < m.arch.modules.size(); ++u) {
    const auto& md = m.arch.modules[u];
    const std::uint64_t classifiers = std::uint64_t{1} << (m.arch.condition_bits(u) + md.output_bits);
    const dqlcs::RuleDiscovery& d = md.discovery();
    std::string discovery;
    if (md.cover && d.cover_hash > 0.0) discovery += fmt::format(" ('#' at {:g})", d.cover_hash);
    if (d.capacity != 0) discovery += fmt::format(", at most {} classifiers", d.capacity);
    if (d.ga_period != 0)
      discovery += fmt::format(", a genetic step every {} {}", d.ga_period,
                               md.learner == dqlcs::LearnerKind::bba ? "ticks" : "selections of a trial");
    if (md.learner == dqlcs::LearnerKind::bba && md.bba.economy.chaining > 0.0)
      discovery += fmt::format(", the chaining operator at {:g}{}", md.bba.economy.chaining,
                               md.bba.economy.chaining_couples ? "" : " (uncoupled: the control)");
    std::cout << fmt::format(
        "  module '{}': {}-bit condition, {}-bit action, {}{}{}{}\n", md.name, m.arch.condition_bits(u), md.output_bits,
        md.cover ? "covering" : fmt::format("{} classifiers", classifiers), discovery,
        md.actions ? ", has robot actions" : "",
        md.learner == dqlcs::LearnerKind::bba ? fmt::format(", learns by the bucket brigade ({}-bit messages)",
                                                            std::max(m.arch.condition_bits(u), md.output_bits))
                                              : "");
  }
  for (std::uint32_t s = 0; s < m.plan.sessions.size(); ++s) {
    const auto& sd = m.plan.sessions[s];
    std::string learners;
    for (std::uint32_t u = 0; u < sd.learns.size(); ++u)
      if (sd.learns[u]) learners += (learners.empty() ? "" : ", ") + m.arch.modules[u].name;
    std::cout << fmt::format("  session '{}': {} trials, driven by {}, learning: {}, credit {}\n", sd.name, sd.trials,
                             sd.driver ? m.arch.modules[*sd.driver].name : std::string("the peers"),
                             learners.empty() ? "none" : learners,
                             sd.credit == dqlcs::Credit::routed ? "routed" : "holistic");
  }
  for (std::size_t i = 0; i < m.robots.size(); ++i) {
    const auto& r = m.robots[i];
    std::string pose;
    for (const auto& st : r.starts)
      pose += fmt::format("{}'{}' at ({:.2f}, {:.2f}) m, {:.0f} deg", pose.empty() ? "" : "; ", st.name,
                          st.pose.position.x(), st.pose.position.y(), dqlcs::devices::to_deg(st.pose.heading_rad));
    std::cout << fmt::format(
        "  robot '{}' of {}: seed {}, starts {}{}{}\n", r.name, m.robots.size(), m.member_seed(i), pose,
        r.beacon_frequency ? fmt::format(", carries a beacon on {}", *r.beacon_frequency) : "",
        r.down            ? fmt::format(", down in trials {}-{}", r.down->first, r.down->second)
            : r.down_time ? fmt::format(", down from {:g} s to {:g} s of the group's clock",
                                        r.down_time->first.seconds(), r.down_time->second.seconds())
                          : "");
  }
  if (!m.robots.empty()) {
    if (!m.shared_arena) std::cout << "  arena: separate (each robot alone in the room; the bus is shared)\n";
    const auto& sh = m.sharing;
    std::string when = sh.at_trial_end ? "at each trial's end" : "";
    if (sh.every_cycles > 0) when += fmt::format("{}every {} cycles", when.empty() ? "" : " and ", sh.every_cycles);
    std::cout << (sh.on() ? fmt::format("  sharing: each robot broadcasts its {} best classifiers a module {}; "
                                        "receivers merge by {}\n",
                                        sh.best, when, dqlcs::merge_rule_name(sh.merge))
                          : std::string("  sharing: off (each robot learns alone)\n"));
    if (sh.on())
      std::cout << fmt::format("  bus: {} bit/s, {} bits of overhead a frame, {} access, loss {}; robot '{}' is "
                               "measured by sweep and compare\n",
                               m.bus.bit_rate_bps, m.bus.frame_overhead_bits, dqlcs::devices::access_name(m.bus.access),
                               m.bus.loss_probability, m.robots[m.measured].name);
    else
      std::cout << fmt::format("  robot '{}' is measured by sweep and compare\n", m.robots[m.measured].name);
  }
  return kOk;
}

} // namespace

/// `--help` without the parser's type noise ("UINT:UINT in [1 - 10000000]"): an option shows a
/// plain placeholder (N, X, TEXT) or its choices; its description gives the unit and default.
class PlainFormatter final : public CLI::Formatter {
public:
  std::string make_option_opts(const CLI::Option* opt) const override {
    if (opt->get_type_size() == 0) return {}; // a flag
    const std::string type = opt->get_type_name();
    std::string shown = type.substr(0, type.find(':'));
    if (const auto brace = type.find('{'); brace != std::string::npos)
      shown = type.substr(brace);
    else if (shown == "UINT" || shown == "INT")
      shown = "N";
    else if (shown == "FLOAT")
      shown = "X";
    if (opt->get_expected_max() == CLI::detail::expected_max_vector_size) shown += " ...";
    if (opt->get_required()) shown += " (required)";
    return " " + shown;
  }
};

/// Seeds as the scenario file allows them: 0 to 2^63 - 1 (not a negative number read modulo 2^64).
const CLI::Validator kSeedRange =
    CLI::Validator(
        [](std::string& text) -> std::string {
          std::uint64_t v = 0;
          const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
          if (ec != std::errc{} || end != text.data() + text.size() ||
              v > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
            return "a seed is a whole number from 0 to 9223372036854775807, not '" + text + "'";
          return {};
        },
        "0..2^63-1")
        .name("SEED");

/// For an ExtrasError: each argument that looks like an option but is none of the subcommand's,
/// with the nearest that is ("--seeds" on run: "did you mean '--seed'?"); else the stray words.
void print_unknown_arguments(const CLI::App& app, int argc, char** argv) {
  const auto chosen = app.get_subcommands();
  const CLI::App& sub = chosen.empty() ? app : *chosen.front();
  const std::string who = chosen.empty() ? "dqlcs" : "dqlcs " + sub.get_name();
  std::vector<std::string> names;
  for (const CLI::Option* o : sub.get_options()) {
    for (const auto& l : o->get_lnames()) names.push_back("--" + l);
    for (const auto& sn : o->get_snames()) names.push_back("-" + sn);
  }
  bool any_option = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--") break;
    if (arg.size() < 2 || arg[0] != '-') continue;
    const std::string name = arg.substr(0, arg.find('='));
    if (std::find(names.begin(), names.end(), name) != names.end()) continue;
    any_option = true;
    std::cerr << fmt::format("{}: error: unknown option '{}'{}\n", who, name, dqlcs::dsl::did_you_mean(name, names));
  }
  if (!any_option) {
    std::string words;
    for (const auto& w : app.remaining(true)) words += (words.empty() ? "'" : ", '") + w + "'";
    std::cerr << fmt::format("{}: error: unexpected argument{} {}\n", who, app.remaining_size(true) == 1 ? "" : "s",
                             words);
  }
  std::cerr << fmt::format("Run '{} --help' for the options.\n", who);
}

int main(int argc, char** argv) {
  CLI::App app{"dqlcs: a deterministic discrete-event simulator of Curly, the thesis's B12 robot, learning with a\n"
               "(distributed) Q-learning classifier system. Scenarios are TOML files: see docs/scenario-reference.md.",
               "dqlcs"}; // usage lines name the program, not the path it was started by
  app.set_version_flag("--version,-V", dqlcs::app::kToolVersion);
  app.formatter(std::make_shared<PlainFormatter>()); // before the subcommands, which take it over
  app.require_subcommand(1);
  app.footer("Exit status: 0 ok, 2 bad usage or bad scenario, 1 anything else.");

  dqlcs::app::RunArgs ra;
  ra.command = dqlcs::app::command_line(argc, argv);
  auto* run_cmd = app.add_subcommand(
      "run",
      "Run a scenario's sessions and trials; write trials.csv, rules-<module>.csv, summary.json, learning-curve.svg");
  run_cmd->add_option("scenario", ra.scenario, "Scenario file (TOML); not with --resume")->type_name("FILE");
  run_cmd->add_option("--seed", ra.seed, "Seed of every random stream (default: the scenario's [scenario] seed)")
      ->check(kSeedRange);
  run_cmd
      ->add_option("--trials", ra.trials,
                   "Number of trials (default: the scenario's; more extend its last start block)")
      ->check(CLI::Range(1U, 10'000'000U));
  run_cmd->add_option("--out", ra.out, "Output directory (default: out/<scenario name>)")->type_name("DIR");
  run_cmd->add_flag("--trajectory", ra.trajectory,
                    "Also write trajectory.csv: one row per learner update, full precision; with a learner = \"bba\" "
                    "module also economy.csv: one row per change of a classifier's strength");
  run_cmd->add_flag("--path", ra.path,
                    "Also write path.csv (the robot's true pose at each decision, its condition and action, how each "
                    "trial ended and what set off an E-stop) and path.svg (trials 1 and 17 over the room, Fig. 6.6)");
  run_cmd
      ->add_option("--path-trials", ra.path_trials,
                   "The trials path.svg draws, e.g. 1,17,last (implies --path; default 1,17)")
      ->type_name("TRIALS");
  run_cmd->add_flag("--expert", ra.expert, "Run the scenario's scripted [expert] policy instead of learning");
  run_cmd->add_flag("-q,--quiet", ra.quiet, "No progress on stderr, only the summary");
  run_cmd->add_option("--save-rules", ra.save_rules, "Save every module's rule base at the end (dqlcs-rules format)")
      ->type_name("FILE");
  run_cmd->add_option("--set", ra.sets, "Override a scenario key, KEY=VALUE (repeatable), e.g. timing.hold_s=0.5")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  run_cmd
      ->add_option("--load-rules", ra.load_rules,
                   "Warm start from a saved rule base: its modules replace the scenario's fresh ones; trial numbers "
                   "and random streams start afresh, so this is not a resume")
      ->type_name("FILE");
  run_cmd
      ->add_option("--checkpoint-every", ra.checkpoint_every,
                   "Every N trials, save all the run needs to go on to DIR/checkpoint.dqlcs (atomically; removed "
                   "when the run finishes)")
      ->check(CLI::Range(1U, 10'000'000U));
  auto* resume_opt = run_cmd
                         ->add_option("--resume", ra.resume,
                                      "Continue the checkpointed run in DIR with the arguments it was started with "
                                      "(only --quiet may be added); "
                                      "its files come out byte-identical to an uninterrupted run's")
                         ->type_name("DIR");
  for (auto* o : run_cmd->get_options())
    if (o != resume_opt && o->get_name() != "--quiet" && o->get_name() != "--help") resume_opt->excludes(o);

  std::string check_path;
  std::vector<std::string> check_sets;
  auto* check_cmd =
      app.add_subcommand("check", "Validate a scenario: report every error as file:line:col, run nothing");
  check_cmd->add_option("scenario", check_path, "Scenario file (TOML)")->type_name("FILE")->required();
  check_cmd->add_option("--set", check_sets, "Check with a key overridden, KEY=VALUE (repeatable), as run takes it")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  bool check_print = false;
  check_cmd->add_flag("--print", check_print,
                      "Print the effective scenario as TOML (includes merged, overrides applied) instead of a summary; "
                      "check accepts it again");

  std::string rules_path;
  auto* rules_cmd = app.add_subcommand(
      "rules",
      "Print rule tables as Tables 6.3/6.4 do, from a run directory, a rules-<module>.csv or a saved rule file");
  rules_cmd->add_option("path", rules_path, "Run directory, rules-<module>.csv or --save-rules file")
      ->type_name("PATH")
      ->required();
  dqlcs::app::RuleFilter rule_filter;
  rules_cmd->add_flag("--best", rule_filter.best,
                      "Only the best rule of each condition: the lowest Q, or a bucket brigade's strongest");
  rules_cmd->add_flag("--visited", rule_filter.visited, "Only rules whose Q-value was updated at least once");
  rules_cmd
      ->add_option("--condition", rule_filter.condition,
                   "Only conditions matching a pattern of 0, 1 and # (either), e.g. 0##1")
      ->type_name("PATTERN");

  TimingArgs ta;
  auto* timing_cmd = app.add_subcommand(
      "timing",
      "Time the command computer's execution cycle: per-phase table, critical path, closed-form check; for "
      "a group ([[robots]]) each robot's cycle and the bus's frames");
  timing_cmd->add_option("scenario", ta.scenario, "Scenario file (TOML)")->type_name("FILE")->required();
  timing_cmd->add_option("--seed", ta.seed, "Seed of every random stream (default: the scenario's)")->check(kSeedRange);
  timing_cmd
      ->add_option("--cycles", ta.cycles,
                   "Stop after the trial in which this many action cycles are reached (default: run every trial)")
      ->check(CLI::PositiveNumber);
  timing_cmd
      ->add_option("--trace", ta.trace,
                   "Write the run's events as Chrome trace-event JSON (Perfetto); they are held in memory, so bound "
                   "the run with --cycles")
      ->type_name("FILE");
  timing_cmd->add_option("--format", ta.format, "Table format (default text)")
      ->check(CLI::IsMember({"text", "csv", "json"}));
  timing_cmd
      ->add_option("--vary", ta.vary,
                   "What-if sweep: KEY=V1,V2,... over any numeric scenario key, e.g. timing.modem_baud=1200,2400,9600")
      ->type_name("KEY=V1,V2,...");
  timing_cmd
      ->add_option("--seeds", ta.seeds,
                   "With --vary: run each value over these seeds (e.g. 1-30) and show the median [IQR]")
      ->type_name("SEEDS");
  timing_cmd->add_option("--jobs", ta.jobs, "With --vary: threads (default: all cores); no result depends on it");
  timing_cmd->add_option("--set", ta.sets, "Override a scenario key, KEY=VALUE (repeatable)")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  timing_cmd->add_option("--plot", ta.plot, "SVG of the sweep (default: out/<scenario>/whatif-<key>.svg)")
      ->type_name("FILE");

  SweepArgs sa;
  auto* sweep_cmd = app.add_subcommand(
      "sweep", "Run scenarios over many seeds in parallel: learning curves and metrics over seeds, as median [IQR]");
  sweep_cmd->add_option("scenarios", sa.scenarios, "Scenario files (TOML)")->type_name("FILE")->required();
  sweep_cmd->add_option("--seeds", sa.seeds, "Seeds, e.g. 1-1000 or 1,4,9 (default 1-30)")->type_name("SEEDS");
  sweep_cmd
      ->add_option("--trials", sa.trials,
                   "Trials of each run (default: the scenario's; fewer cut the plan, more extend its last start block)")
      ->check(CLI::Range(1U, 10'000'000U));
  sweep_cmd
      ->add_option("--set", sa.sets,
                   "Override a scenario key in every scenario, KEY=VALUE (repeatable), e.g. "
                   "modules.locate.epsilon=0.05")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  sweep_cmd->add_option("--jobs", sa.jobs, "Threads (default: all cores); no output depends on it");
  sweep_cmd
      ->add_option(
          "--out", sa.out,
          "Write DIR/<scenario>/curve.csv (per trial over seeds), seeds.csv (per seed, every metric), "
          "sweep.json (aggregates, file hash, overrides, version) and rules-<module>.csv (each classifier over seeds)")
      ->type_name("DIR");
  sweep_cmd->add_flag("--keep-runs", sa.keep_runs, "Also keep each run's files in DIR/<scenario>/runs/seed-<N>/");
  sweep_cmd->add_option("--last", sa.last, "N of the last-N mean: trials at the end of each session (default 20)")
      ->check(CLI::Range(1U, 1'000'000U));
  sweep_cmd
      ->add_option("--criterion", sa.criterion,
                   "Cycles the 10-trial running mean must fall to for the criterion metric (default 15)")
      ->check(CLI::Range(0.0, 1e9));
  sweep_cmd->add_option("--bootstrap", sa.bootstrap, "Resamples of each bootstrap interval (default 1000)")
      ->check(CLI::Range(1U, 100'000U));
  sweep_cmd
      ->add_option("--format", sa.format, "What stdout gets: a table (text), or every metric's summary (csv, json)")
      ->check(CLI::IsMember({"text", "csv", "json"}));
  sweep_cmd
      ->add_option("--shard", sa.shard,
                   "Run only the I-th of N slices of the (scenario, seed) runs, balanced by expected cost, each run "
                   "into a file of its own under --out DIR (a folder a shard); dqlcs merge adds them up")
      ->type_name("I/N");
  sweep_cmd->add_flag("--resume", sa.resume,
                      "With --shard: keep the runs DIR already holds (each checked) and run the rest; SIGINT or "
                      "SIGTERM stop a shard after its current runs");

  MergeArgs ma;
  auto* merge_cmd = app.add_subcommand(
      "merge",
      "Add up the runs of sweep shards (sweep --shard I/N) into the files one sweep --out writes, byte for byte");
  merge_cmd->add_option("dirs", ma.dirs, "The shards' folders, every one of the N")->type_name("DIR")->required();
  merge_cmd->add_option("--out", ma.out, "Write DIR/<scenario>/curve.csv, seeds.csv, sweep.json, rules-<module>.csv")
      ->type_name("DIR")
      ->required();
  merge_cmd
      ->add_option("--format", ma.format, "What stdout gets: a table (text), or every metric's summary (csv, json)")
      ->check(CLI::IsMember({"text", "csv", "json"}));

  CompareArgs ca;
  auto* compare_cmd =
      app.add_subcommand("compare",
                         "Test scenarios against each other on one metric over the same seeds: Mann-Whitney U, A12, "
                         "bootstrap CI of the median difference; optional SVG of the median curves with IQR bands");
  compare_cmd->add_option("scenarios", ca.scenarios, "Two or more scenario files (TOML)")
      ->type_name("FILE")
      ->required();
  compare_cmd->add_option("--seeds", ca.seeds, "Seeds (default 1-300: a claim about learning needs at least 300)")
      ->type_name("SEEDS");
  compare_cmd
      ->add_option("--metric", ca.metric, std::string("What to compare (default last20): ") + dqlcs::app::kMetricHelp)
      ->type_name("METRIC");
  compare_cmd
      ->add_option("--trials", ca.trials,
                   "Trials of each run (default: the scenario's; fewer cut the plan, more extend its last start block)")
      ->check(CLI::Range(1U, 10'000'000U));
  compare_cmd->add_option("--set", ca.sets, "Override a scenario key in every scenario, KEY=VALUE (repeatable)")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  compare_cmd->add_option("--criterion", ca.criterion, "Cycles of the criterion metrics (default 15)")
      ->check(CLI::Range(0.0, 1e9));
  compare_cmd->add_option("--bootstrap", ca.bootstrap, "Resamples of the median difference's interval (default 2000)")
      ->check(CLI::Range(1U, 100'000U));
  compare_cmd->add_option("--jobs", ca.jobs, "Threads (default: all cores); no result depends on it");
  compare_cmd->add_option("--format", ca.format, "What stdout gets (default text)")
      ->check(CLI::IsMember({"text", "csv", "json"}));
  compare_cmd->add_option("--plot", ca.plot, "Write an SVG of the median learning curves with IQR bands")
      ->type_name("FILE");

  ReportArgs rpa;
  auto* report_cmd = app.add_subcommand(
      "report",
      "Run chapter 6 over many seeds: an offline HTML page with every figure, verdicts.json with one computed "
      "verdict per claim, and data/ with every number shown");
  report_cmd->add_option("--out", rpa.out, "Output directory")->type_name("DIR")->required();
  report_cmd->add_option("--seeds", rpa.seeds, "Seeds (default 1-200; a headline wants 1-1000)")->type_name("SEEDS");
  report_cmd
      ->add_option("--scenarios", rpa.scenarios,
                   "Folder with the five thesis scenarios and thesis-tables.csv (default scenarios/thesis)")
      ->type_name("DIR");
  report_cmd->add_option("--set", rpa.sets, "Override a key in every scenario, KEY=VALUE (repeatable)")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  report_cmd->add_option("--bootstrap", rpa.bootstrap, "Resamples of the curves' bootstrap intervals (default 1000)")
      ->check(CLI::Range(1U, 100'000U));
  report_cmd->add_option("--jobs", rpa.jobs, "Threads (default: all cores); no output depends on it");

  CalibrateArgs cba;
  auto* calibrate_cmd = app.add_subcommand(
      "calibrate",
      "Fit the alpha and gamma the thesis never states to the Q-values of its Tables 6.3 and 6.4: run the approach "
      "and locate experiments over a grid, print the best fit, its residual and Fig. 6.8's settling times there");
  calibrate_cmd->add_option("--seeds", cba.seeds, "Seeds of each grid point (default 1-100)")->type_name("SEEDS");
  calibrate_cmd->add_option("--alpha", cba.alphas, "The alphas of the grid (default 0.02,0.05,0.1,0.2,0.3,0.5,0.7,0.9)")
      ->type_name("X,X,...");
  calibrate_cmd
      ->add_option("--gamma", cba.gammas,
                   "The gammas of the grid (default 0.3,0.5,0.6,0.7,0.75,0.8,0.85,0.9,0.95,0.99)")
      ->type_name("X,X,...");
  calibrate_cmd
      ->add_option("--scenarios", cba.scenarios,
                   "Folder with approach_goal.toml, locate_goal.toml and thesis-tables.csv (default scenarios/thesis)")
      ->type_name("DIR");
  calibrate_cmd->add_option("--set", cba.sets, "Override a key in both scenarios, KEY=VALUE (repeatable)")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  calibrate_cmd->add_option("--out", cba.out, "Write DIR/calibration.csv (every point) and DIR/residual.svg (heat map)")
      ->type_name("DIR");
  calibrate_cmd->add_option("--jobs", cba.jobs, "Threads (default: all cores); no result depends on it");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ExtrasError& e) {
    // Arguments no option takes: name the nearest option (or subcommand) of each unknown one.
    print_unknown_arguments(app, argc, argv);
    return kBadInput;
  } catch (const CLI::ParseError& e) {
    if (app.get_subcommands().empty() && argc > 1) {
      std::vector<std::string> commands;
      for (const CLI::App* c : app.get_subcommands([](const CLI::App*) { return true; }))
        commands.push_back(c->get_name());
      const bool option = argv[1][0] == '-';
      std::cerr << fmt::format("dqlcs: error: unknown {} '{}'{}\nThe commands are {}; 'dqlcs COMMAND --help' says "
                               "what each takes.\n",
                               option ? "option" : "command", argv[1],
                               option ? "" : dqlcs::dsl::did_you_mean(argv[1], commands), fmt::join(commands, ", "));
      return kBadInput;
    }
    if (argc == 1) { // no command at all: what there is to do
      std::cerr << app.help();
      return kBadInput;
    }
    app.exit(e);
    return kBadInput;
  }
  try {
    if (*run_cmd) return run(ra);
    if (*check_cmd) return check(check_path, check_sets, check_print);
    if (*timing_cmd) return timing(ta);
    if (*sweep_cmd) return sweep(sa);
    if (*merge_cmd) return merge(ma);
    if (*compare_cmd) return compare(ca);
    if (*report_cmd) return report(rpa);
    if (*calibrate_cmd) return calibrate(cba);
    if (*rules_cmd) {
      std::vector<std::string> errors;
      const std::string text = dqlcs::app::print_rule_tables(rules_path, errors, rule_filter);
      for (const auto& e : errors) std::cerr << e << '\n';
      if (!errors.empty()) return kBadInput;
      std::cout << text;
      return kOk;
    }
  } catch (const std::exception& e) {
    std::cerr << "dqlcs: error: " << e.what() << '\n';
    return kFailure;
  }
  return kBadInput;
}
