#include "dqlcs/app/measure/what_if.hpp"

#include "dqlcs/app/figures/charts.hpp"
#include "dqlcs/app/measure/threads.hpp"
#include "dqlcs/app/output/json.hpp"
#include "dqlcs/app/output/text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <set>

namespace dqlcs::app {

const std::array<WhatIfMeasure, 10> kWhatIfMeasures = {{
    {"cycle_time_ms", "cycle ms", 1},
    {"modem_ms_per_cycle", "modem ms", 1},
    {"moving", "moving", 3},
    {"metres_per_cycle", "m/cycle", 3},
    {"degrees_per_cycle", "deg/cycle", 2},
    {"mean_cycles", "cycles/trial", 2},
    {"mean_cycles_last10", "cycles/trial last 10", 2},
    {"goal_rate", "goal rate", 3},
    {"seconds_to_goal", "s to goal", 2},
    {"seconds_to_goal_last10", "s to goal last 10", 2},
}};

namespace {

/// One run's measures, in kWhatIfMeasures order.
std::vector<std::optional<double>> measures_of(const TimingReport& r) {
  double modem_share = 0.0;
  for (const auto& p : r.phases)
    if (p.track.starts_with("modem")) modem_share += p.share;
  const auto& t = r.trial_records;
  const auto n = static_cast<std::uint32_t>(t.size());
  double goals = 0, secs = 0, goals10 = 0, secs10 = 0;
  for (const auto& x : t)
    if (x.result.outcome == Outcome::goal) {
      goals += 1;
      secs += x.result.duration.seconds();
      if (x.trial + 10 > n) {
        goals10 += 1;
        secs10 += x.result.duration.seconds();
      }
    }
  return {r.cycle_mean_s * 1e3,
          modem_share * r.cycle_mean_s * 1e3,
          r.moving,
          r.metres_per_cycle,
          r.degrees_per_cycle,
          mean_cycles(t, 1, n),
          mean_cycles(t, n > 10 ? n - 9 : 1, n),
          n == 0 ? 0.0 : goals / n,
          goals > 0 ? std::optional(secs / goals) : std::nullopt,
          goals10 > 0 ? std::optional(secs10 / goals10) : std::nullopt};
}

} // namespace

std::vector<WhatIfRow> what_if(const std::string& scenario_path, const std::string& key,
                               const std::vector<std::string>& values, const WhatIfSettings& settings,
                               std::vector<dsl::Diagnostic>& errors) {
  std::vector<dsl::ScenarioModel> models;
  for (const auto& v : values) {
    std::vector<dsl::Override> overrides = settings.sets;
    overrides.push_back({key, v});
    auto loaded = dsl::load_scenario_file(scenario_path, overrides);
    if (!loaded.ok()) {
      for (auto& e : loaded.errors) {
        e.message += fmt::format(" (with {}={})", key, v);
        errors.push_back(e);
      }
      continue;
    }
    models.push_back(std::move(*loaded.value));
  }
  if (!errors.empty()) return {};
  const std::vector<std::uint64_t> seeds =
      settings.seeds.empty() ? std::vector<std::uint64_t>{models.front().seed} : settings.seeds;
  // Every (value, seed) run in its own slot: the threads only decide the order they run in.
  std::vector<std::vector<std::optional<double>>> runs(models.size() * seeds.size());
  std::atomic<std::size_t> next{0};
  std::mutex lock;
  std::exception_ptr failure;
  const auto worker = [&] {
    for (std::size_t k = next++; k < runs.size(); k = next++) {
      try {
        dsl::ScenarioModel m = models[k / seeds.size()];
        m.set_seed(seeds[k % seeds.size()]);
        runs[k] = measures_of(run_timing(m, settings.max_cycles).report);
      } catch (...) {
        const std::lock_guard<std::mutex> g(lock);
        if (!failure) failure = std::current_exception();
      }
    }
  };
  run_on_threads(settings.jobs, runs.size(), worker);
  if (failure) std::rethrow_exception(failure);

  std::vector<WhatIfRow> rows;
  for (std::size_t i = 0; i < models.size(); ++i) {
    WhatIfRow row;
    row.value = values[i];
    row.seeds = seeds.size();
    for (std::size_t q = 0; q < kWhatIfMeasures.size(); ++q) {
      std::vector<double> xs;
      for (std::size_t j = 0; j < seeds.size(); ++j)
        if (const auto& x = runs[i * seeds.size() + j][q]) xs.push_back(*x);
      row.measures.push_back(xs.empty() ? std::nullopt : std::optional(summarize(xs)));
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string format_what_if(const std::string& key, const std::vector<WhatIfRow>& rows, Format f) {
  std::string out;
  if (f == Format::csv) {
    out = key + ",seeds";
    for (const auto& q : kWhatIfMeasures) out += fmt::format(",{0},{0}_q1,{0}_q3,{0}_n", q.column);
    out += '\n';
    for (const auto& r : rows) {
      out += fmt::format("{},{}", csv_field(r.value), r.seeds);
      for (const auto& m : r.measures)
        out += m ? fmt::format(",{},{},{},{}", m->median, m->q1, m->q3, m->n) : std::string(",,,,0");
      out += '\n';
    }
    return out;
  }
  if (f == Format::json) {
    Json j = {{"format", "dqlcs-whatif/2"}, {"key", key}, {"rows", Json::array()}};
    for (const auto& r : rows) {
      Json row = {{"value", r.value}, {"seeds", r.seeds}};
      for (std::size_t q = 0; q < kWhatIfMeasures.size(); ++q) {
        const auto& m = r.measures[q];
        row[kWhatIfMeasures[q].column] = m ? Json{{"median", json_number(m->median)},
                                                  {"q1", json_number(m->q1)},
                                                  {"q3", json_number(m->q3)},
                                                  {"n", m->n}}
                                           : Json(nullptr);
      }
      j["rows"].push_back(std::move(row));
    }
    return json_text(j, 1, {"rows"}); // a row a line
  }
  // Text: a column per measure, each as wide as its widest cell.
  std::vector<std::vector<std::string>> cells;
  std::vector<std::string> head{key};
  for (const auto& q : kWhatIfMeasures) head.emplace_back(q.heading);
  cells.push_back(head);
  for (const auto& r : rows) {
    std::vector<std::string> line{r.value};
    for (std::size_t q = 0; q < kWhatIfMeasures.size(); ++q) {
      const auto& m = r.measures[q];
      const int d = kWhatIfMeasures[q].decimals;
      line.push_back(!m                 ? std::string("no goal")
                         : r.seeds == 1 ? fmt::format("{:.{}f}", m->median, d)
                                        : fmt::format("{:.{}f} [{:.{}f}-{:.{}f}]", m->median, d, m->q1, d, m->q3, d));
    }
    cells.push_back(line);
  }
  std::vector<std::size_t> width(head.size(), 0);
  for (const auto& line : cells)
    for (std::size_t c = 0; c < line.size(); ++c) width[c] = std::max(width[c], line[c].size());
  if (!rows.empty() && rows.front().seeds > 1)
    out = fmt::format("median [IQR] over {} seeds; s to goal over the seeds that reached it\n", rows.front().seeds);
  for (const auto& line : cells) {
    for (std::size_t c = 0; c < line.size(); ++c)
      out += c == 0 ? fmt::format("{:<{}}", line[c], width[c]) : fmt::format("  {:>{}}", line[c], width[c]);
    out += '\n';
  }
  return out;
}

bool what_if_log_axis(const std::string& key, const std::vector<WhatIfRow>& rows) {
  double lo = 0, hi = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double v = std::strtod(rows[i].value.c_str(), nullptr);
    if (!(v > 0)) return false;
    lo = i == 0 ? v : std::min(lo, v);
    hi = i == 0 ? v : std::max(hi, v);
  }
  return !rows.empty() && (key.find("baud") != std::string::npos || hi >= 16 * lo);
}

std::string what_if_svg(const std::string& scenario, const std::string& key, const std::vector<WhatIfRow>& rows) {
  // Measure index, legend name, colour; a measure no seed has at a value leaves a gap there.
  const auto series = [&](std::size_t q, std::string name, std::string color) {
    Series s{std::move(name), {}, std::move(color), true, true};
    s.id = std::string(kWhatIfMeasures[q].column);
    const bool bands = !rows.empty() && rows.front().seeds > 1;
    for (const auto& r : rows)
      if (const auto& m = r.measures[q]) {
        s.points.emplace_back(std::strtod(r.value.c_str(), nullptr), m->median);
        if (bands) s.band.emplace_back(m->q1, m->q3);
      }
    return s;
  };
  const bool log_x = what_if_log_axis(key, rows);
  const std::string x_label = log_x ? key + " (log scale)" : key;
  // A panel a unit: milliseconds of the cycle, cycles a trial, simulated seconds to the goal.
  return stack_charts(
      {line_chart(fmt::format("{}: how long the execution cycle takes, against {}", scenario, key), x_label,
                  "milliseconds", {series(0, "cycle time", "#1f77b4"), series(1, "modem time a cycle", "#ff7f0e")}, {},
                  log_x),
       line_chart(fmt::format("{}: how many cycles a trial takes, against {}", scenario, key), x_label,
                  "cycles a trial", {series(5, "all trials", "#2ca02c"), series(6, "last 10 trials", "#98df8a")}, {},
                  log_x),
       line_chart(fmt::format("{}: how long the robot takes to reach the goal, against {}", scenario, key), x_label,
                  "simulated seconds", {series(8, "all trials", "#d62728"), series(9, "last 10 trials", "#ff9896")}, {},
                  log_x)});
}

} // namespace dqlcs::app
