#include "dqlcs/app/measure/sweep.hpp"

#include "dqlcs/app/running/group.hpp"

#include "dqlcs/app/measure/threads.hpp"

#include "dqlcs/app/output/json.hpp"
#include "dqlcs/app/output/provenance.hpp"
#include "dqlcs/app/output/sha256.hpp"
#include "dqlcs/app/output/text.hpp"
#include "dqlcs/app/running/run.hpp"
#include "dqlcs/app/timing/cycle_timing.hpp"
#include "dqlcs/dsl/names.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <exception>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace dqlcs::app {

namespace {} // namespace

void add_run(ScenarioSweep& s, std::size_t seed_index, RunDigest&& d) {
  if (seed_index != s.per_seed.rows()) throw std::logic_error("sweep: runs merged out of seed order");
  s.per_seed.append(d.metrics);
  std::string rows;
  const std::string scenario = csv_field(s.model.name) + ",";
  for (std::size_t at = 0; at < d.trial_rows.size();) {
    const std::size_t end = d.trial_rows.find('\n', at);
    const std::size_t next = end == std::string::npos ? d.trial_rows.size() : end + 1;
    rows += scenario;
    rows.append(d.trial_rows, at, next - at);
    at = next;
  }
  s.long_trials.append(rows);
  if (seed_index == 0)
    for (const auto& t : d.trials) s.example_cycles.push_back(t.first);
  for (std::size_t t = 0; t < d.trials.size(); ++t) {
    CurvePoint& p = s.curve[t];
    const auto [cycles, outcome] = d.trials[t];
    if (cycles == kTrialLeftOut) { // its robot was down: the point is over the other seeds
      ++s.left_out;
      continue;
    }
    p.cycles.add(cycles);
    p.goal += outcome == Outcome::goal;
    p.timeout += outcome == Outcome::timeout;
    p.estop += outcome == Outcome::estop;
    p.link_failure += outcome == Outcome::link_failure;
  }
  for (std::size_t k = 0; k < s.rules.size(); ++k) {
    auto& mod = s.rules[k];
    const auto& rules = d.rules[k];
    for (std::size_t i = 0; i < mod.classifiers.size() && i < rules.size(); ++i) {
      auto& c = mod.classifiers[i];
      c.best += d.best[k][i];
      c.never_tried += rules[i].visits == 0;
      c.q1.add(rules[i].q);
      c.q_median.add(rules[i].q);
      c.q3.add(rules[i].q);
      c.visits_median.add(static_cast<double>(rules[i].visits));
      c.q_sum += rules[i].q;
    }
  }
}

namespace {

/// "p [q1–q3]" of a column, "never" for infinite values.
std::string cell(const std::vector<double>& values, bool rate = false) {
  std::vector<double> v;
  for (const double x : values)
    if (!std::isnan(x)) v.push_back(x);
  const Summary s = summarize(v);
  const auto num = [&](double x) {
    if (std::isinf(x)) return std::string("never");
    return rate ? fmt::format("{:.1f}%", 100.0 * x) : fmt::format("{:.1f}", x);
  };
  if (v.empty()) return "-";
  return fmt::format("{} [{}-{}]", num(s.median), num(s.q1), num(s.q3));
}

struct ColumnSummary {
  std::size_t n = 0;     ///< values that apply (not NaN)
  std::size_t never = 0; ///< of those, never reached (+inf)
  Summary s;             ///< median and quartiles rank "never" last; the mean is of the reached values
};
ColumnSummary column_summary(const std::vector<double>& values) {
  ColumnSummary c;
  std::vector<double> v, finite;
  for (const double x : values) {
    if (std::isnan(x)) continue;
    v.push_back(x);
    if (std::isinf(x))
      ++c.never;
    else
      finite.push_back(x);
  }
  c.n = v.size();
  c.s = summarize(v);
  c.s.mean = summarize(finite).mean;
  return c;
}

Json column_json(const std::vector<double>& values) {
  const ColumnSummary c = column_summary(values);
  return {{"n", c.n},
          {"never", c.never},
          {"median", json_number(c.s.median)},
          {"q1", json_number(c.s.q1)},
          {"q3", json_number(c.s.q3)},
          {"mean", c.n > c.never ? json_number(c.s.mean) : Json(nullptr)}};
}

} // namespace

std::string compact_seeds(const std::vector<std::uint64_t>& seeds) {
  std::string out;
  for (std::size_t i = 0; i < seeds.size();) {
    std::size_t j = i;
    while (j + 1 < seeds.size() && seeds[j + 1] == seeds[j] + 1) ++j;
    out += (out.empty() ? "" : ",") + (j > i ? fmt::format("{}-{}", seeds[i], seeds[j]) : fmt::format("{}", seeds[i]));
    i = j + 1;
  }
  return out;
}

std::string shared_seeds(const std::vector<std::uint64_t>& a, std::string_view a_name, std::string_view a_text,
                         const std::vector<std::uint64_t>& b, std::string_view b_name, std::string_view b_text) {
  const std::set<std::uint64_t> in_b(b.begin(), b.end());
  std::vector<std::uint64_t> shared;
  for (const auto s : a)
    if (in_b.count(s) != 0) shared.push_back(s);
  if (shared.empty()) return {};
  std::sort(shared.begin(), shared.end());
  std::string listed = compact_seeds(shared);
  if (listed.size() > 60) listed = listed.substr(0, listed.rfind(',', 60)) + ",...";
  return fmt::format("{} {} and {} {} share {} seed{} ({})", a_name, a_text, b_name, b_text, shared.size(),
                     shared.size() == 1 ? "" : "s", listed);
}

std::vector<std::uint64_t> parse_seeds(const std::string& text, std::string& error, std::string_view what) {
  const auto fail = [&](std::string why) {
    error = fmt::format("{} takes seeds like 1-30 or 1,4,9 (each a whole number from 0 to {}, at most {} in "
                        "all, none twice), not {}: {}",
                        what, kMaxSeed, kMaxSeeds, dsl::quoted(text, 60), why);
    return std::vector<std::uint64_t>{};
  };
  struct Part {
    std::uint64_t a = 0, b = 0; ///< the seeds a..b
    std::string text;           ///< as written
  };
  std::vector<Part> parts;
  std::uint64_t count = 0;
  std::size_t p = 0;
  while (p <= text.size()) {
    const auto comma = text.find(',', p);
    Part part{0, 0, text.substr(p, comma == std::string::npos ? std::string::npos : comma - p)};
    const auto dash = part.text.find('-');
    const auto read = [](const std::string& s, std::uint64_t& v) {
      const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
      return !s.empty() && ec == std::errc{} && end == s.data() + s.size() && v <= kMaxSeed;
    };
    if (dash == std::string::npos) {
      if (!read(part.text, part.a)) return fail(fmt::format("'{}' is not a seed", part.text));
      part.b = part.a;
    } else if (!read(part.text.substr(0, dash), part.a) || !read(part.text.substr(dash + 1), part.b)) {
      return fail(fmt::format("'{}' is not a range of seeds", part.text));
    } else if (part.b < part.a) {
      return fail(fmt::format("{} ends before it starts", part.text));
    }
    if (part.b - part.a >= kMaxSeeds - count) return fail("too many seeds");
    count += part.b - part.a + 1;
    parts.push_back(std::move(part));
    if (comma == std::string::npos) break;
    p = comma + 1;
  }
  // A seed list is a set: each seed is one independent run, and a seed counted twice is one run
  // counted twice. The parts in seed order; two that share a seed are named, with what they share.
  std::vector<std::size_t> order(parts.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return parts[x].a < parts[y].a; });
  std::vector<std::uint64_t> repeated; // each seed given more than once, once, while they are few
  std::string first_overlap, first_seeds;
  std::size_t reach = order.empty() ? 0 : order.front(); // the part that reaches furthest so far
  for (std::size_t k = 1; k < order.size(); ++k) {
    const Part& x = parts[reach];
    const Part& y = parts[order[k]];
    if (y.a <= x.b) {
      const std::uint64_t hi = std::min(x.b, y.b);
      if (first_overlap.empty()) {
        first_seeds = hi > y.a ? fmt::format("{}-{}", y.a, hi) : fmt::format("{}", y.a);
        if (x.a == x.b && y.a == y.b) {
          std::size_t times = 0;
          for (const Part& q : parts) times += q.a <= y.a && y.a <= q.b;
          first_overlap = fmt::format("seed {} is given {} times", y.a, times);
        } else {
          first_overlap = fmt::format("'{}' and '{}' overlap in seed{} {}", parts[std::min(reach, order[k])].text,
                                      parts[std::max(reach, order[k])].text, hi > y.a ? "s" : "", first_seeds);
        }
      }
      for (std::uint64_t s = y.a; repeated.size() < 20; ++s) {
        if (repeated.empty() || repeated.back() < s) repeated.push_back(s);
        if (s == hi) break;
      }
    }
    if (y.b > x.b) reach = order[k];
  }
  if (!first_overlap.empty()) {
    std::sort(repeated.begin(), repeated.end());
    repeated.erase(std::unique(repeated.begin(), repeated.end()), repeated.end());
    const std::string all = compact_seeds(repeated) + (repeated.size() >= 20 ? ",..." : "");
    return fail(fmt::format("{}: a seed list is a set, each seed one independent run, and a repeated seed would count "
                            "one run as several{}",
                            first_overlap,
                            all == first_seeds ? "" : fmt::format(" (seeds given more than once: {})", all)));
  }
  std::vector<std::uint64_t> out;
  out.reserve(static_cast<std::size_t>(count));
  for (const Part& part : parts)
    for (std::uint64_t s = part.a;; ++s) { // never past b, so no wrap at the top of the range
      out.push_back(s);
      if (s == part.b) break;
    }
  return out;
}

SeedTable::SeedTable(std::size_t columns) : columns_(columns) {
  std::FILE* f = std::tmpfile();
  if (f == nullptr) throw std::runtime_error("sweep: cannot open a temporary file for the per-seed metrics");
  file_.reset(f, Close{});
}

void SeedTable::append(const std::vector<double>& row) {
  if (row.size() != columns_) throw std::logic_error("sweep: a metric row of the wrong width");
  if (std::fseek(file_.get(), 0, SEEK_END) != 0 ||
      std::fwrite(row.data(), sizeof(double), row.size(), file_.get()) != row.size())
    throw std::runtime_error("sweep: cannot write the per-seed metrics' temporary file");
  ++rows_;
}

std::vector<double> SeedTable::row(std::size_t r) const {
  std::vector<double> v(columns_);
  if (std::fseek(file_.get(), static_cast<long>(r * columns_ * sizeof(double)), SEEK_SET) != 0 ||
      std::fread(v.data(), sizeof(double), columns_, file_.get()) != columns_)
    throw std::runtime_error("sweep: cannot read the per-seed metrics' temporary file");
  return v;
}

std::vector<double> SeedTable::column(std::size_t c) const {
  std::vector<double> v(rows_);
  for (std::size_t r = 0; r < rows_; ++r)
    if (std::fseek(file_.get(), static_cast<long>((r * columns_ + c) * sizeof(double)), SEEK_SET) != 0 ||
        std::fread(&v[r], sizeof(double), 1, file_.get()) != 1)
      throw std::runtime_error("sweep: cannot read the per-seed metrics' temporary file");
  return v;
}

void RowSpool::append(std::string_view rows) {
  if (rows.empty()) return;
  if (!file_) {
    std::FILE* f = std::tmpfile();
    if (f == nullptr) throw std::runtime_error("sweep: cannot open a temporary file for the long-form trials table");
    file_.reset(f, Close{});
  }
  if (std::fseek(file_.get(), 0, SEEK_END) != 0 || std::fwrite(rows.data(), 1, rows.size(), file_.get()) != rows.size())
    throw std::runtime_error("sweep: cannot write the long-form trials table's temporary file");
  bytes_ += rows.size();
}

void RowSpool::copy_to(std::ostream& out) const {
  if (bytes_ == 0) return;
  if (std::fseek(file_.get(), 0, SEEK_SET) != 0)
    throw std::runtime_error("sweep: cannot read the long-form trials table's temporary file");
  std::string buffer(1 << 16, '\0');
  for (std::uint64_t left = bytes_; left > 0;) {
    const std::size_t n = std::fread(buffer.data(), 1, std::min<std::uint64_t>(left, buffer.size()), file_.get());
    if (n == 0) throw std::runtime_error("sweep: cannot read the long-form trials table's temporary file");
    out.write(buffer.data(), static_cast<std::streamsize>(n));
    left -= n;
  }
}

std::vector<double> column_values(const ScenarioSweep& s, int column) {
  return s.per_seed.column(static_cast<std::size_t>(column));
}

void write_seeds_csv(std::ostream& out, const ScenarioSweep& s) {
  out << "seed";
  for (const auto& c : s.columns.names) out << ',' << csv_field(c);
  out << '\n';
  for (std::size_t j = 0; j < s.per_seed.rows(); ++j) {
    out << s.seeds[j];
    for (const double v : s.per_seed.row(j)) out << ',' << csv_number(v);
    out << '\n';
  }
}

std::vector<ScenarioSweep> begin_sweep(const std::vector<dsl::ScenarioModel>& models,
                                       const std::vector<std::uint64_t>& seeds, const SweepSettings& settings) {
  std::vector<ScenarioSweep> out(models.size());
  for (std::size_t i = 0; i < models.size(); ++i) {
    ScenarioSweep& s = out[i];
    s.model = models[i];
    s.sha256 = sha256_hex(s.model.source);
    s.include_sha256 = include_hashes(s.model);
    s.columns = metric_columns(s.model, settings.metrics);
    if (settings.probe) {
      const ProbeSpec spec = settings.probe(s.model);
      for (std::size_t k = 0; k < spec.names.size(); ++k) {
        s.columns.names.push_back("probe." + spec.names[k]);
        s.columns.higher_is_better.push_back(k < spec.higher_is_better.size() && spec.higher_is_better[k]);
      }
    }
    s.seeds = seeds;
    s.per_seed = SeedTable(s.columns.names.size());
    s.curve.resize(s.model.plan.trials());
    const Architecture& arch = s.model.member(s.model.measured).arch; // a group's: its measured robot's
    for (std::uint32_t u = 0; u < arch.modules.size(); ++u) {
      // A covering or evolving rule base differs in layout from seed to seed; a bucket brigade's
      // strengths are not Q-values (its rule tables are in each kept run's rules-<module>.csv).
      if (!arch.modules[u].enumerated() || arch.modules[u].learner == LearnerKind::bba) continue;
      ModuleOverSeeds mod;
      mod.module = u;
      const RuleBase rb = RuleBase::enumerate_all(arch.condition_bits(u), arch.modules[u].output_bits, 0.0);
      mod.layout = rb.rules();
      mod.classifiers.resize(rb.size());
      s.rules.push_back(std::move(mod));
    }
  }
  return out;
}

namespace {

/// A group's run, as a sweep measures it: the trials of its [measure] robot (numbered by group
/// trial; a trial it was down for is missing), its rule bases, and no probe values (NaN).
RunDigest group_digest(const ScenarioSweep& s, const dsl::ScenarioModel& m, const ProbeSpec& spec,
                       const SweepSettings& settings, const std::string& keep_run) {
  const GroupRun g = run_group(m);
  const MemberRun& robot = g.members[m.measured];
  std::vector<TrialRecord> trials;
  for (const auto& t : robot.trials) trials.push_back(t.record);
  RunDigest d;
  d.metrics = run_metrics(m, trials, settings.metrics); // the trials it was down for left out
  d.metrics.insert(d.metrics.end(), spec.names.size(), std::numeric_limits<double>::quiet_NaN());
  d.trials.assign(m.plan.trials(), {kTrialLeftOut, Outcome::breakdown});
  for (const auto& t : trials) d.trials[t.trial - 1] = {t.result.cycles, t.result.outcome};
  if (settings.long_trials)
    for (const auto& t : robot.trials) d.trial_rows += trial_row(m, t.record, t.estop);
  for (const auto& mod : s.rules) {
    const RuleBase& rb = robot.agent->learners()[mod.module].rules();
    d.rules.push_back(rb.rules());
    d.best.push_back(best_of_condition(robot.agent->learners()[mod.module]));
  }
  if (!keep_run.empty()) write_output_set(keep_run, group_output_files(m, g));
  return d;
}

} // namespace

RunDigest run_digest(const ScenarioSweep& s, std::uint64_t seed, const SweepSettings& settings,
                     const std::string& keep_run) {
  dsl::ScenarioModel m = s.model;
  m.set_seed(seed);
  const ProbeSpec spec = settings.probe ? settings.probe(m) : ProbeSpec{};
  std::unique_ptr<RunProbe> probe = spec.make ? spec.make() : nullptr;
  if (!m.robots.empty()) return group_digest(s, m, spec, settings, keep_run);
  RunSettings rs;
  rs.observer = probe.get();
  const RunResult r = run_scenario(m, rs);
  RunDigest d;
  d.metrics = run_metrics(m, r.trials, settings.metrics);
  if (probe) {
    const auto extra = probe->values(m, r);
    if (extra.size() != spec.names.size()) throw std::logic_error("sweep: a probe gave the wrong number of values");
    d.metrics.insert(d.metrics.end(), extra.begin(), extra.end());
  }
  d.trials.reserve(r.trials.size());
  for (const auto& t : r.trials) d.trials.emplace_back(t.result.cycles, t.result.outcome);
  if (settings.long_trials) d.trial_rows = r.trials_csv.substr(std::min(r.trials_csv.size(), kTrialsCsvHeader.size()));
  for (const auto& mod : s.rules) {
    const RuleBase& rb = r.agent->learners()[mod.module].rules();
    d.rules.push_back(rb.rules());
    d.best.push_back(best_of_condition(r.agent->learners()[mod.module]));
  }
  if (!keep_run.empty()) write_output_set(keep_run, output_files(m, r, false));
  return d;
}

void end_sweep(std::vector<ScenarioSweep>& out, const SweepSettings& settings) {
  // Each scenario's intervals draw from its own stream, so the scenarios share the --jobs threads
  // and the intervals stay the same with any number of them (#32).
  std::atomic<std::size_t> next{0};
  run_on_threads(settings.jobs, out.size(), [&] {
    for (std::size_t i = next++; i < out.size(); i = next++) {
      ScenarioSweep& s = out[i];
      RngStream rng(0, "bootstrap.curve." + s.model.name);
      for (auto& p : s.curve) p.median_ci = bootstrap_median_ci(p.cycles, settings.bootstrap, rng);
    }
  });
}

std::vector<ScenarioSweep> sweep(const std::vector<dsl::ScenarioModel>& models, const std::vector<std::uint64_t>& seeds,
                                 const SweepSettings& settings) {
  std::vector<ScenarioSweep> out = begin_sweep(models, seeds, settings);
  const std::size_t tasks = models.size() * seeds.size();
  std::size_t next = 0, merged = 0;
  std::map<std::size_t, RunDigest> pending; // finished runs waiting for their turn to merge
  std::exception_ptr failure;
  std::mutex lock;
  auto worker = [&] {
    for (;;) {
      std::size_t k = 0;
      {
        const std::lock_guard<std::mutex> g(lock);
        if (next >= tasks || failure) return;
        k = next++;
      }
      const std::size_t i = k / seeds.size();
      const std::size_t j = k % seeds.size();
      try {
        RunDigest d =
            run_digest(out[i], seeds[j], settings,
                       settings.keep_runs.empty() ? std::string()
                                                  : fmt::format("{}/runs/seed-{}", settings.keep_runs.at(i), seeds[j]));
        const std::lock_guard<std::mutex> g(lock);
        pending.emplace(k, std::move(d));
        for (auto it = pending.find(merged); it != pending.end(); it = pending.find(merged)) {
          add_run(out[merged / seeds.size()], merged % seeds.size(), std::move(it->second));
          pending.erase(it);
          ++merged;
          if (settings.on_run) settings.on_run(merged, tasks);
        }
      } catch (...) {
        const std::lock_guard<std::mutex> g(lock);
        if (!failure) failure = std::current_exception();
      }
    }
  };
  run_on_threads(settings.jobs, tasks, worker);
  if (failure) std::rethrow_exception(failure);
  end_sweep(out, settings);
  return out;
}

namespace {
/// sweep.json: the aggregates and how they were made (also each element of sweep --format json).
Json sweep_value(const ScenarioSweep& s, const SweepSettings& settings) {
  const dsl::ScenarioModel& m = s.model;
  Json j = {{"format", "dqlcs-sweep/2"},
            {"tool", kToolVersion},
            {"scenario", m.name},
            {"file", m.file},
            {"sha256", s.sha256},
            {"includes", Json::array()},
            {"overrides", overrides_json(settings.overrides)},
            {"seeds", compact_seeds(s.seeds)},
            {"seed_count", s.seeds.size()},
            {"trials", m.plan.trials()},
            {"sessions", Json::array()},
            {"settings",
             {{"last", settings.metrics.last},
              {"criterion", json_number(settings.metrics.criterion)},
              {"window", settings.metrics.window},
              {"settle", settings.metrics.settle},
              {"bootstrap_resamples", settings.bootstrap}}},
            {"better", "fewer cycles, except goal_rate (higher)"},
            {"metrics", Json::object()},
            {"curve_columns", {"trial", "median", "q1", "q3", "mean", "goal_rate"}},
            {"curve", Json::array()}};
  for (const auto& [path, hash] : s.include_sha256) j["includes"].push_back({{"file", path}, {"sha256", hash}});
  for (std::uint32_t k = 0; k < m.plan.sessions.size(); ++k) {
    const auto [first, last] = m.plan.span(k);
    j["sessions"].push_back({{"name", m.plan.sessions[k].name}, {"first", first}, {"last", last}});
  }
  for (std::size_t c = 0; c < s.columns.names.size(); ++c)
    j["metrics"][s.columns.names[c]] = column_json(column_values(s, static_cast<int>(c)));
  if (s.left_out > 0) j["trials_left_out"] = {{"robot", m.robots[m.measured].name}, {"trials", s.left_out}};
  for (std::size_t t = 0; t < s.curve.size(); ++t) {
    const CurvePoint& p = s.curve[t];
    const double none = std::numeric_limits<double>::quiet_NaN(); // no seed measured it: null
    const bool any = p.cycles.n() > 0;
    j["curve"].push_back({t + 1, json_number(any ? p.cycles.quantile(0.5) : none),
                          json_number(any ? p.cycles.quantile(0.25) : none),
                          json_number(any ? p.cycles.quantile(0.75) : none), json_number(any ? p.cycles.mean() : none),
                          json_number(static_cast<double>(p.goal) / static_cast<double>(p.cycles.n()))});
  }
  return j;
}

std::vector<std::pair<std::string, std::string>> files_of(const ScenarioSweep& s, const SweepSettings& settings,
                                                          bool with_seeds) {
  const dsl::ScenarioModel& m = s.model;
  const double runs = static_cast<double>(s.seeds.size());
  // curve.csv: one row per trial index.
  std::string curve =
      "trial,session,start,n,median,q1,q3,mean,median_ci_lo,median_ci_hi,goal_rate,timeout_rate,estop_rate,"
      "link_failure_rate\n";
  for (std::uint32_t t = 1; t <= s.curve.size(); ++t) {
    const CurvePoint& p = s.curve[t - 1];
    const auto [session, within] = m.plan.locate(t);
    const auto& pose = m.world.starts[m.plan.sessions[session].start_for(within)];
    const double n = static_cast<double>(p.cycles.n()); // fewer than the seeds where a group's robot was down
    if (p.cycles.n() == 0) { // down at this trial in every seed: nothing measured, the cells empty
      curve += fmt::format("{},{},{},0,,,,,,,,,,\n", t, csv_field(m.plan.sessions[session].name), csv_field(pose.name));
      continue;
    }
    curve += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", t, csv_field(m.plan.sessions[session].name),
                         csv_field(pose.name), p.cycles.n(), p.cycles.quantile(0.5), p.cycles.quantile(0.25),
                         p.cycles.quantile(0.75), p.cycles.mean(), p.median_ci.lo, p.median_ci.hi,
                         static_cast<double>(p.goal) / n, static_cast<double>(p.timeout) / n,
                         static_cast<double>(p.estop) / n, static_cast<double>(p.link_failure) / n);
  }
  // seeds.csv: one row per seed, every metric.
  std::ostringstream seeds;
  if (with_seeds) write_seeds_csv(seeds, s);
  const std::string sweep_json = json_text(sweep_value(s, settings), 1, {"metrics"}); // a metric a line
  // trials.csv: the long-form table (whole only when asked for, like seeds.csv).
  std::ostringstream trials;
  if (with_seeds && settings.long_trials) {
    trials << kLongTrialsCsvHeader;
    s.long_trials.copy_to(trials);
  }
  std::vector<std::pair<std::string, std::string>> files = {
      {"curve.csv", curve}, {"seeds.csv", seeds.str()}, {"sweep.json", sweep_json}};
  if (settings.long_trials) files.emplace_back("trials.csv", trials.str());
  // rules-<module>.csv: each classifier over seeds (Tables 6.3 and 6.4 as frequencies).
  const dsl::ScenarioModel& learner = m.member(m.measured); // a group's: its measured robot's
  for (const auto& mod : s.rules) {
    const ModuleDef& md = learner.arch.modules[mod.module];
    std::string csv = "classifier,condition,action,best_rate,never_tried_rate,q_median,q_q1,q_q3,q_mean,visits_median,"
                      "interpretation\n";
    for (std::size_t i = 0; i < mod.classifiers.size(); ++i) {
      const auto& c = mod.classifiers[i];
      const Classifier& rule = mod.layout[i];
      csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", i + 1, rule.condition.to_string(),
                         bit_string(rule.action, md.output_bits), static_cast<double>(c.best) / runs,
                         static_cast<double>(c.never_tried) / runs, c.q_median.value(), c.q1.value(), c.q3.value(),
                         c.q_sum / runs, c.visits_median.value(),
                         csv_field(learner.interpretation(mod.module, rule.condition.bits, rule.action)));
    }
    files.emplace_back("rules-" + md.name + ".csv", csv);
  }
  return files;
}

} // namespace

std::vector<std::pair<std::string, std::string>> sweep_files(const ScenarioSweep& s, const SweepSettings& settings) {
  return files_of(s, settings, true);
}

void write_sweep(OutputSet& set, const ScenarioSweep& s, const SweepSettings& settings) {
  std::vector<OutputFile> files;
  for (auto& [name, text] : files_of(s, settings, false)) {
    if (name == "seeds.csv")
      files.push_back({name, [&s](std::ostream& out) { write_seeds_csv(out, s); }});
    else if (name == "trials.csv")
      files.push_back({name, [&s](std::ostream& out) {
                         out << kLongTrialsCsvHeader;
                         s.long_trials.copy_to(out);
                       }});
    else
      files.push_back({name, [t = std::move(text)](std::ostream& out) { out << t; }});
  }
  set.write(files);
  set.commit();
}

std::string format_sweep(const std::vector<ScenarioSweep>& rows, const SweepSettings& settings, Format f) {
  const MetricSettings& ms = settings.metrics;
  std::string out;
  if (f == Format::csv) {
    out = "scenario,metric,n,never,median,q1,q3,mean\n";
    for (const auto& r : rows)
      for (std::size_t c = 0; c < r.columns.names.size(); ++c) {
        const ColumnSummary s = column_summary(column_values(r, static_cast<int>(c)));
        out += fmt::format("{},{},{},{},{},{},{},{}\n", csv_field(r.model.name), csv_field(r.columns.names[c]), s.n,
                           s.never, csv_number(s.s.median), csv_number(s.s.q1), csv_number(s.s.q3),
                           s.n > s.never ? csv_number(s.s.mean) : "");
      }
    return out;
  }
  if (f == Format::json) {
    Json all = Json::array(); // each scenario's sweep.json
    for (const auto& r : rows) all.push_back(sweep_value(r, settings));
    return json_text(all, 3);
  }
  const std::size_t n_seeds = rows.empty() ? 0 : rows.front().seeds.size();
  out = fmt::format("{} scenario(s) over {} seeds ({}). Each cell: median [q1-q3] over seeds.\n"
                    "Cycles: fewer is better. Goal rate: higher is better.\n\n",
                    rows.size(), n_seeds, rows.empty() ? "" : compact_seeds(rows.front().seeds));
  out += fmt::format("{:<20} {:>7}  {:<22} {:<18} {:<18} {:<20} {:<20} {:<22}\n", "scenario", "budget", "final session",
                     fmt::format("last {}", ms.last), "whole curve", fmt::format("criterion <= {}", ms.criterion),
                     "goal rate", "total cycles");
  for (const auto& r : rows) {
    const auto& m = r.model;
    const auto fin = static_cast<std::uint32_t>(m.plan.sessions.size() - 1);
    const auto [first, last] = m.plan.span(fin);
    const auto col = [&](const std::string& metric) { return column_values(r, metric_column(m, ms, metric)); };
    out += fmt::format("{:<20} {:>7}  {:<22} {:<18} {:<18} {:<20} {:<20} {:<22}\n", m.name, m.plan.trials(),
                       fmt::format("{} ({}-{})", m.plan.sessions[fin].name, first, last),
                       cell(col(fmt::format("last{}", ms.last))), cell(col("auc")), cell(col("criterion")),
                       cell(col("goal_rate"), true), cell(col("total_cycles")));
  }
  out += fmt::format(
      "\nbudget: trials in all sessions, training included. last {0}: mean cycles of the final session's last {0} "
      "trials. whole curve: mean cycles over all the final session's trials. criterion: trials from the run's first "
      "(training included) until the running mean of {1} trials in the final session first falls to {2} cycles; "
      "'never' ranks last. goal rate: of the final session's trials. total cycles: every session's.\n",
      ms.last, ms.window, ms.criterion);
  for (const auto& r : rows)
    if (const std::string note = left_out_note(r); !note.empty()) out += note + '\n';
  return out;
}

std::string left_out_note(const ScenarioSweep& s) {
  if (s.left_out == 0) return {};
  const auto& m = s.model;
  return fmt::format("{}: robot '{}', the one measured, was down for {} of its {} trials over {} seeds; they are left "
                     "out of its metrics (each counts the trials it ran) and of the curve (a point counts the seeds "
                     "it ran in: curve.csv's n).",
                     m.name, m.robots[m.measured].name, s.left_out,
                     static_cast<std::uint64_t>(m.plan.trials()) * s.seeds.size(), s.seeds.size());
}

} // namespace dqlcs::app
