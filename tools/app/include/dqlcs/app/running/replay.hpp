#pragma once
// `dqlcs replay`: one trial of a finished run, run again from what its summary.json records (the
// scenario file, whose bytes must hash as they did, the seed, the overrides) with the devices'
// trace kept for that trial, and drawn as a page (figures/replay.hpp). The run is deterministic,
// so the trial is the one the run had; its cycles and outcome are checked against trials.csv.
#include <cstdint>
#include <optional>
#include <string>

namespace dqlcs::app {

/// The page of trial `trial` of the run in `run_dir`; nullopt with the reason in `error` when the
/// folder holds no run summary, the scenario is missing or changed, the run was a group's or
/// started from a rule file (not replayed yet), the trial is not in the run, or the trial run
/// again differs from trials.csv's row.
std::optional<std::string> replay_run(const std::string& run_dir, std::uint32_t trial, std::string& error);

} // namespace dqlcs::app
