#pragma once
// dqlcs as a library: the one header a program needs to load a scenario, run seeded trials of
// Curly learning to reach the beacon, and read their results, without the command line.
// Link dqlcs::dqlcs (find_package(dqlcs); docs/examples/cpp/ is a whole program):
//
//   auto loaded = dqlcs::dsl::load_scenario_file("approach_goal.toml");   // errors as values
//   if (!loaded.ok()) { for (const auto& e : loaded.errors) std::cerr << e.to_string() << '\n'; return 2; }
//   dqlcs::dsl::ScenarioModel model = std::move(*loaded.value);          // the read-only model
//   model.set_seed(7);                                                   // every random stream
//   model.plan.resize(50);                                               // 50 trials
//   const dqlcs::app::RunResult run = dqlcs::app::run_scenario(model);    // the timed world runs
//   for (const dqlcs::TrialRecord& t : run.trials) ...                   // cycles, outcome, cost
//
// Same scenario and seed, same results, byte for byte, in any build and on any thread: a run
// owns all its state (no globals), so runs may go on several threads at once.
#include "dqlcs/app/measure/sweep.hpp" // many seeds: sweep(), metrics over seeds
#include "dqlcs/app/output/format.hpp" // text, csv or json tables
#include "dqlcs/app/running/group.hpp" // a group of robots ([[robots]]): run_group()
#include "dqlcs/app/running/run.hpp"   // one robot: run_scenario(), its output files
#include "dqlcs/app/version.hpp"       // kVersion, kToolVersion
#include "dqlcs/core/experiment.hpp"   // TrialRecord, Outcome, mean_cycles()
#include "dqlcs/dsl/scenario.hpp"      // load_scenario_file(), ScenarioModel, Diagnostic
