// libFuzzer on the scenario loader (#13): any bytes either compile into a model or give located
// errors; nothing crashes, hangs, leaks or reaches undefined behaviour. An accepted model is also
// checked for the invariants a run relies on.
//   cmake --preset fuzz && cmake --build --preset fuzz
//   tests/fuzz/run.sh [SECONDS]     (corpus: scenarios/ and tests/fuzz/regressions/)
#include "dqlcs/dsl/scenario.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto r = dqlcs::dsl::load_scenario(text, "fuzz.toml");
  for (const auto& e : r.errors)
    if (e.to_string().empty()) std::abort();
  if (!r.ok()) return 0;
  const auto& m = *r.value;
  // What check accepts must lead to a sane run: a trial limit, finite start poses, some trials.
  if (m.plan.sessions.empty() || m.plan.trials() == 0) std::abort();
  if (!(m.world.timing.trial_limit.seconds() > 0.0)) std::abort();
  for (const auto& s : m.world.starts)
    if (!std::isfinite(s.pose.position.x()) || !std::isfinite(s.pose.position.y())) std::abort();
  return 0;
}
