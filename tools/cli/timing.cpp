// `dqlcs timing`: the execution cycle of §5.1.6 timed, traced, or swept over a key (--vary).
#include "cli/command.hpp"
#include "cli/scenarios.hpp"
#include "dqlcs/app/measure/sweep.hpp"
#include "dqlcs/app/measure/what_if.hpp"
#include "dqlcs/app/output/format.hpp"
#include "dqlcs/app/output/output_dir.hpp"
#include "dqlcs/app/timing/chrome_trace.hpp"
#include "dqlcs/app/timing/cycle_timing.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace dqlcs::cli {
namespace {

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

int timing(const TimingArgs& a) {
  const dqlcs::app::Format format = dqlcs::app::parse_format(a.format);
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
    std::string plot = a.plot;
    if (plot.empty()) {
      std::string safe = key;
      std::replace(safe.begin(), safe.end(), '.', '-');
      plot = fmt::format("out/{}/whatif-{}.svg", model->name, safe);
      if (const auto why = dqlcs::app::output_file_problem(plot)) { // before the sweep, as --plot's own check
        std::cerr << fmt::format("dqlcs timing: error: the plot's default {}: {}; give --plot FILE\n", plot, *why);
        return kBadInput;
      }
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
    dqlcs::app::write_output_file(plot, dqlcs::app::what_if_svg(model->name, key, rows));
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
      dqlcs::app::write_output_file(a.trace, dqlcs::app::chrome_trace_json(run, *model));
      if (format == dqlcs::app::Format::text)
        std::cout << "wrote " << a.trace << " (open it in ui.perfetto.dev or chrome://tracing)\n";
    }
    return kOk;
  }
  const dqlcs::app::TimingRun run = dqlcs::app::run_timing(*model, a.cycles, !a.trace.empty());
  std::cout << dqlcs::app::format_report(run.report, format);
  if (!a.trace.empty()) {
    dqlcs::app::write_output_file(a.trace, dqlcs::app::chrome_trace_json(run.trace, *model, "dqlcs " + model->name));
    if (format == dqlcs::app::Format::text)
      std::cout << "wrote " << a.trace << " (open it in ui.perfetto.dev or chrome://tracing)\n";
  }
  return kOk;
}

} // namespace

Command add_timing(CLI::App& parent, const Invocation& /*invocation*/) {
  auto a = std::make_shared<TimingArgs>();
  auto* cmd = parent.add_subcommand(
      "timing",
      "Time the command computer's execution cycle: per-phase table, critical path, closed-form check; for "
      "a group ([[robots]]) each robot's cycle and the bus's frames");
  cmd->add_option("scenario", a->scenario, "Scenario file (TOML)")->type_name("FILE")->required();
  cmd->add_option("--seed", a->seed, "Seed of every random stream (default: the scenario's)")->check(seed_range());
  cmd->add_option("--cycles", a->cycles,
                  "Stop after the trial in which this many action cycles are reached (default: run every trial)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--trace", a->trace,
                  "Write the run's events as Chrome trace-event JSON (Perfetto); they are held in memory, so bound "
                  "the run with --cycles")
      ->check(writable_file())
      ->type_name("FILE");
  add_format_option(*cmd, a->format, "Table format (default text)");
  cmd->add_option("--vary", a->vary,
                  "What-if sweep: KEY=V1,V2,... over any numeric scenario key, e.g. timing.modem_baud=1200,2400,9600")
      ->type_name("KEY=V1,V2,...");
  cmd->add_option("--seeds", a->seeds,
                  "With --vary: run each value over these seeds (e.g. 1-30) and show the median [IQR]")
      ->type_name("SEEDS");
  cmd->add_option("--jobs", a->jobs, "With --vary: threads (default: all cores); no result depends on it");
  add_set_option(*cmd, a->sets, "Override a scenario key, KEY=VALUE (repeatable)");
  cmd->add_option("--plot", a->plot, "SVG of the sweep (default: out/<scenario>/whatif-<key>.svg)")
      ->check(writable_file())
      ->type_name("FILE");
  return {cmd, [a] { return timing(*a); }};
}

} // namespace dqlcs::cli
