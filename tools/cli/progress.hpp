#pragma once
// `run`'s progress, on stderr (stdout keeps the summary): wall-clock time appears here only,
// never in an output file.
#include <chrono>
#include <cstdint>
#include <string_view>

namespace dqlcs::cli {

/// On a terminal one line redrawn in place, at most ten times a second, cut to the terminal's
/// width; otherwise a plain line at every tenth of the run.
class Progress {
public:
  /// `first`: trials done before this process started (a resumed run's), not in its rate.
  Progress(std::uint32_t total, std::uint32_t first, bool quiet);
  void update(std::uint32_t trial, std::uint32_t goals, std::string_view last, std::uint32_t cycles);

private:
  using Clock = std::chrono::steady_clock;
  std::uint32_t total_;
  std::uint32_t first_;
  bool quiet_;
  bool tty_;
  Clock::time_point start_;
  Clock::time_point drawn_;
};

} // namespace dqlcs::cli
