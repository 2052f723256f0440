#pragma once
// `dqlcs benchmark`: XCS on its benchmark worlds (core/xcs_benchmarks.hpp) over many seeds, the
// median curve with its IQR beside the published result, so that a reader can see that our XCS is
// the one the literature measured (#28). The published points come from a data file that names
// each point's source (docs/data/xcs-published.csv).
#include "dqlcs/core/stats.hpp"
#include "dqlcs/core/xcs_benchmarks.hpp"

#include <functional>

#include <cstdint>
#include <string>
#include <vector>

namespace dqlcs::app {

/// A published result: at `problems` problems the performance was `performance` (a
/// multiplexer's share right, 1: 100%; Woods2's steps to food).
struct PublishedPoint {
  std::string benchmark; ///< "multiplexer6", "multiplexer11", "multiplexer20", "woods2"
  double problems = 0.0;
  double performance = 0.0;
  std::string source;
};

/// The rows of a published-results file (`benchmark,problems,performance,runs,source,note`);
/// a malformed row (an unknown benchmark, a share outside 0-1, steps not above 0, no source) is
/// an error "file:line: ..." in `error`, and nothing is returned.
std::vector<PublishedPoint> read_published(const std::string& text, const std::string& file, std::string& error);

struct BenchmarkCurve {
  std::string benchmark;                 ///< as PublishedPoint::benchmark
  double optimum = 0.0;                  ///< woods2: the shortest paths' mean steps to food (0: none drawn)
  std::vector<double> problems;          ///< the x of each sample
  std::vector<Summary> performance;      ///< over seeds, at each sample
  std::vector<Summary> macroclassifiers; ///< over seeds, at each sample
  std::vector<std::uint32_t> solved;     ///< per seed: the problem of 100% over the last 50 exploit problems (0: never)
  std::vector<double> final_performance; ///< per seed: the performance at the last sample
};

/// `run` (one seed's run of `problems` problems sampled every `every`) over `seeds` on `jobs`
/// threads (no result depends on them), summarised at each sample.
BenchmarkCurve benchmark_over_seeds(std::string benchmark, const std::vector<std::uint64_t>& seeds,
                                    std::uint32_t problems, std::uint32_t every, unsigned jobs,
                                    const std::function<XcsBenchmarkRun(std::uint64_t seed)>& run);

/// curve.csv: problem, the performance's median, q1, q3, the macroclassifiers' median, q1, q3.
std::string benchmark_csv(const BenchmarkCurve& c);
/// summary.md, for a document (tools/regen-results.py): `text` (benchmark.txt) as a paragraph,
/// then the curve's median [IQR] and macroclassifiers at every doubling of the first sample's
/// problems and at the last sample, as a Markdown table.
std::string benchmark_markdown(const BenchmarkCurve& c, const std::string& text);
/// The median performance with its IQR band and the published points of its benchmark, over
/// the macroclassifiers' median curve (a second chart).
std::string benchmark_svg(const BenchmarkCurve& c, const std::vector<PublishedPoint>& published, std::size_t seeds);

} // namespace dqlcs::app
