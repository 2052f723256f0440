#include "sweep.hpp"

#include "run.hpp"
#include "text.hpp"
#include "timing.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <exception>
#include <mutex>
#include <thread>

namespace dqlcs::app {
namespace {
/// The p-quantile (0..1) of sorted values, by linear interpolation between order statistics.
double quantile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return 0.0;
  const double pos = p * static_cast<double>(sorted.size() - 1);
  const auto i = static_cast<std::size_t>(pos);
  const double frac = pos - static_cast<double>(i);
  return i + 1 < sorted.size() ? sorted[i] * (1.0 - frac) + sorted[i + 1] * frac : sorted[i];
}
} // namespace

std::vector<std::uint64_t> parse_seeds(const std::string& text) {
  std::vector<std::uint64_t> out;
  std::size_t p = 0;
  while (p <= text.size()) {
    const auto comma = text.find(',', p);
    const std::string part = text.substr(p, comma == std::string::npos ? std::string::npos : comma - p);
    const auto dash = part.find('-');
    std::uint64_t a = 0, b = 0;
    const auto read = [](const std::string& s, std::uint64_t& v) {
      const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
      return !s.empty() && ec == std::errc{} && end == s.data() + s.size();
    };
    if (dash == std::string::npos) {
      if (!read(part, a)) return {};
      b = a;
    } else if (!read(part.substr(0, dash), a) || !read(part.substr(dash + 1), b) || b < a || b - a > 1'000'000) {
      return {};
    }
    for (std::uint64_t s = a; s <= b; ++s) out.push_back(s);
    if (comma == std::string::npos) break;
    p = comma + 1;
  }
  return out;
}

std::vector<SweepRow> sweep(const std::vector<dsl::ScenarioModel>& models, const std::vector<std::uint64_t>& seeds,
                            std::uint32_t last, unsigned jobs) {
  std::vector<SweepRow> rows(models.size());
  for (std::size_t i = 0; i < models.size(); ++i) {
    rows[i].scenario = models[i].name;
    rows[i].final_session = models[i].plan.sessions.back().name;
    rows[i].seeds.resize(seeds.size());
  }
  const std::size_t tasks = models.size() * seeds.size();
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_lock;
  auto worker = [&] {
    for (std::size_t k = next++; k < tasks; k = next++) {
      const std::size_t i = k / seeds.size();
      const std::size_t j = k % seeds.size();
      try {
        dsl::ScenarioModel m = models[i];
        m.set_seed(seeds[j]);
        const RunResult r = run_scenario(m);
        const auto s = static_cast<std::uint32_t>(m.plan.sessions.size() - 1);
        const auto [first, end] = m.plan.span(s);
        const std::uint32_t from = end + 1 > first + last ? end + 1 - last : first;
        double goals = 0;
        for (std::uint32_t t = from; t <= end; ++t) goals += r.trials[t - 1].result.outcome == Outcome::goal;
        rows[i].seeds[j] = SeedResult{seeds[j], mean_cycles(r.trials, from, end), goals / (end - from + 1)};
      } catch (...) {
        const std::lock_guard<std::mutex> g(failure_lock);
        if (!failure) failure = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < std::max(1U, jobs); ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  for (auto& row : rows) {
    std::vector<double> v;
    double sum = 0.0, goals = 0.0;
    for (const auto& s : row.seeds) {
      v.push_back(s.mean_last);
      sum += s.mean_last;
      goals += s.goal_rate;
    }
    std::sort(v.begin(), v.end());
    row.median = quantile(v, 0.5);
    row.q1 = quantile(v, 0.25);
    row.q3 = quantile(v, 0.75);
    row.mean = v.empty() ? 0.0 : sum / static_cast<double>(v.size());
    row.goal_rate = row.seeds.empty() ? 0.0 : goals / static_cast<double>(row.seeds.size());
  }
  return rows;
}

std::string format_sweep(const std::vector<SweepRow>& rows, std::uint32_t last, Format f) {
  std::string out;
  if (f == Format::csv) {
    out = "scenario,session,seed,mean_cycles_last,goal_rate_last\n";
    for (const auto& r : rows)
      for (const auto& s : r.seeds)
        out += fmt::format("{},{},{},{},{}\n", csv_field(r.scenario), csv_field(r.final_session), s.seed, s.mean_last, s.goal_rate);
    return out;
  }
  if (f == Format::json) {
    out = fmt::format("{{\"format\": \"dqlcs-sweep/1\", \"last\": {}, \"scenarios\": [\n", last);
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const auto& r = rows[i];
      std::string per;
      for (const auto& s : r.seeds) per += fmt::format("{}{}", per.empty() ? "" : ", ", s.mean_last);
      out += fmt::format("  {{\"scenario\": {}, \"session\": {}, \"seeds\": {}, \"median\": {}, \"q1\": {}, \"q3\": {}, "
                         "\"mean\": {}, \"goal_rate\": {}, \"per_seed\": [{}]}}{}\n",
                         json_string(r.scenario), json_string(r.final_session), r.seeds.size(), r.median, r.q1, r.q3, r.mean, r.goal_rate, per,
                         i + 1 < rows.size() ? "," : "");
    }
    return out + "]}\n";
  }
  out = fmt::format("Mean cycles of the last {} trials of each scenario's final session, over seeds:\n", last);
  out += fmt::format("{:<22} {:<12} {:>6} {:>8} {:>8} {:>8} {:>8} {:>10}\n", "scenario", "session", "seeds", "median", "q1",
                     "q3", "mean", "goal rate");
  for (const auto& r : rows)
    out += fmt::format("{:<22} {:<12} {:>6} {:>8.2f} {:>8.2f} {:>8.2f} {:>8.2f} {:>9.1f}%\n", r.scenario, r.final_session,
                       r.seeds.size(), r.median, r.q1, r.q3, r.mean, 100.0 * r.goal_rate);
  return out;
}

} // namespace dqlcs::app
