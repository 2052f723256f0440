#pragma once
// `dqlcs sweep`: the same scenarios over many seeds, in parallel, for numbers a comparison can
// stand on. Each (scenario, seed) run is independent and writes its result into its own slot,
// so the output does not depend on the number of threads.
#include "dqlcs/dsl/scenario.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace dqlcs::app {

struct SeedResult {
  std::uint64_t seed = 0;
  double mean_last = 0.0;  ///< mean cycles of the last N trials of the final session
  double goal_rate = 0.0;  ///< over those trials
};

struct SweepRow {
  std::string scenario;
  std::string final_session;
  std::vector<SeedResult> seeds;
  double median = 0.0, q1 = 0.0, q3 = 0.0, mean = 0.0, goal_rate = 0.0;
};

/// Runs every scenario with every seed on `jobs` threads; `last` trials of each final session.
std::vector<SweepRow> sweep(const std::vector<dsl::ScenarioModel>& models, const std::vector<std::uint64_t>& seeds,
                            std::uint32_t last, unsigned jobs);

enum class Format : std::uint8_t;
std::string format_sweep(const std::vector<SweepRow>& rows, std::uint32_t last, Format f);

/// "1-30", "1,2,5", "3": the seeds; empty on bad text.
std::vector<std::uint64_t> parse_seeds(const std::string& text);

} // namespace dqlcs::app
