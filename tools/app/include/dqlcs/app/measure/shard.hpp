#pragma once
// Sweeps beyond one machine: `dqlcs sweep ... --shard I/N --out DIR` runs the I-th of N disjoint
// slices of the sweep's (scenario, seed) runs and writes each finished run's digest into DIR as a
// file of its own; `dqlcs merge DIR... --out OUT` adds the digests up, in (scenario, seed) order,
// into exactly the files one `dqlcs sweep --out OUT` writes. The cluster (Slurm, GNU parallel)
// decides where the shards run; dqlcs only makes them independent and their merge exact.
//
// A shard's folder holds `shard.dqlcs`, which says what sweep it is a slice of, and
// runs/<scenario>/seed-<N>.run, one a run, each written atomically (a temporary name, then a
// rename) in the records format (output/records.hpp) with a header naming the tool, the scenario's
// hash, the overrides and the seed, so that a run of another sweep is never merged.
#include "dqlcs/app/measure/sweep.hpp"
#include "dqlcs/app/output/output_dir.hpp"

#include "dqlcs/dsl/scenario.hpp"

#include <csignal>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace dqlcs::app {

/// The sweep a shard is a slice of: its arguments, as the command line gave them, and the hashes
/// of the scenario files they named.
struct ShardManifest {
  std::string tool;
  std::string cwd; ///< where the sweep's paths are relative to
  std::uint32_t index = 0, count = 1;
  std::vector<std::string> scenarios; ///< as given (FILE or FILE@KEY=VALUE...)
  std::vector<std::string> sets;
  std::string seeds;
  std::optional<std::uint32_t> trials;
  std::uint32_t last = 20;
  double criterion = 15.0;
  std::uint32_t bootstrap = 1000;
  /// Per scenario, in order: its name, its file's hash and its includes' (include_hashes).
  struct Scenario {
    std::string name, sha256;
    std::vector<std::pair<std::string, std::string>> includes;
  };
  std::vector<Scenario> hashes;
};

std::string shard_manifest_text(const ShardManifest& m);
std::optional<ShardManifest> parse_shard_manifest(std::string_view text, std::string& error);
/// Whether two manifests describe the same sweep (all but the shard's index).
bool same_sweep(const ShardManifest& a, const ShardManifest& b);

/// What a run's expected cost is taken to be, for balancing shards: its most cycles (every
/// session's trials at its max_cycles) times its modules plus one (the world's share).
double expected_cost(const dsl::ScenarioModel& m);

/// The runs shard `index` of `count` owns, as k = scenario × seeds + seed index, ascending. The
/// runs are dealt in order of expected cost, dearest first, each to the shard with the least cost
/// so far (the lowest index on ties): every shard computes the same deal.
std::vector<std::size_t> shard_runs(const std::vector<dsl::ScenarioModel>& models, std::size_t seeds,
                                    std::uint32_t index, std::uint32_t count);

/// A run's file: its header (what it is a run of) and its digest.
struct RunFile {
  std::string tool;
  std::string scenario; ///< the scenario's name
  std::string sha256;   ///< of its file
  std::vector<std::string> sets;
  std::uint64_t seed = 0;
  RunDigest digest;
};

/// Where a run's file goes in a shard's folder.
std::string run_file_path(const std::string& dir, const std::string& scenario, std::uint64_t seed);
std::string run_file_text(const RunFile& f);
/// Reads a run's file; nullopt with `error` when it is not one, or is damaged.
std::optional<RunFile> parse_run_file(std::string_view text, std::string& error);
/// Whether `f` is the run (scenario `s`, its seed `seed`) of the sweep with overrides `sets`:
/// empty when so, otherwise what differs.
std::string run_file_mismatch(const RunFile& f, const ScenarioSweep& s, const std::vector<std::string>& sets,
                              std::uint64_t seed);

/// SIGINT and SIGTERM, held while a shard runs and asked for between runs, so that a stop loses
/// no finished run. Blocked in the creating thread (so in the threads it starts after) and read
/// from a signalfd: no handler, nothing global.
class StopSignals {
public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  /// 0, or the first of the signals that has arrived (SIGINT, SIGTERM).
  int received();

private:
  int fd_ = -1;
  int got_ = 0;
  sigset_t old_mask_{}; ///< the mask to restore
};

} // namespace dqlcs::app
