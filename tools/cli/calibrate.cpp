// `dqlcs calibrate`: the alpha and gamma the thesis never states, fitted to its Tables 6.3 and 6.4.
#include "dqlcs/app/measure/calibrate.hpp"
#include "cli/command.hpp"
#include "cli/progress.hpp"
#include "cli/scenarios.hpp"
#include "dqlcs/app/output/output_dir.hpp"
#include "dqlcs/app/output/text.hpp"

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
#include <vector>

namespace dqlcs::cli {
namespace {

struct CalibrateArgs {
  bool quiet = false; ///< no progress on stderr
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
  st->on_run = run_progress(a.quiet);
  const auto c = dqlcs::app::calibrate(*approach, *locate, thesis, *alphas, *gammas, seeds, *st);
  std::cout << dqlcs::app::calibration_text(c);
  if (!a.out.empty()) {
    out_dir->replace({{"calibration.csv", dqlcs::app::calibration_csv(c)},
                      {"residual.svg", dqlcs::app::calibration_svg(c)},
                      {"summary.md", dqlcs::app::calibration_markdown(c)}});
    std::cout << fmt::format("wrote {0}/calibration.csv, {0}/residual.svg and {0}/summary.md\n", a.out);
  }
  return kOk;
}

} // namespace

Command add_calibrate(CLI::App& parent, const Invocation& /*invocation*/) {
  auto a = std::make_shared<CalibrateArgs>();
  auto* cmd = parent.add_subcommand(
      "calibrate",
      "Fit the alpha and gamma the thesis never states to the Q-values of its Tables 6.3 and 6.4: run the approach "
      "and locate experiments over a grid, print the best fit, its residual and Fig. 6.8's settling times there");
  cmd->add_option("--seeds", a->seeds, "Seeds of each grid point (default 1-100)")->type_name("SEEDS");
  cmd->add_option("--alpha", a->alphas, "The alphas of the grid (default 0.02,0.05,0.1,0.2,0.3,0.5,0.7,0.9)")
      ->type_name("X,X,...");
  cmd->add_option("--gamma", a->gammas, "The gammas of the grid (default 0.3,0.5,0.6,0.7,0.75,0.8,0.85,0.9,0.95,0.99)")
      ->type_name("X,X,...");
  cmd->add_option("--scenarios", a->scenarios,
                  "Folder with approach_goal.toml, locate_goal.toml and thesis-tables.csv (default scenarios/thesis)")
      ->type_name("DIR");
  add_set_option(*cmd, a->sets, "Override a key in both scenarios, KEY=VALUE (repeatable)");
  cmd->add_option("--out", a->out,
                  "Write DIR/calibration.csv (every point), DIR/residual.svg (heat map) and DIR/summary.md (the fit, "
                  "for a document)")
      ->type_name("DIR");
  cmd->add_option("--jobs", a->jobs, "Threads (default: all cores); no result depends on it");
  cmd->add_flag("-q,--quiet", a->quiet, "No progress on stderr");
  return {cmd, [a] { return calibrate(*a); }};
}

} // namespace dqlcs::cli
