#include "dqlcs/app/timing/cycle_timing.hpp"

#include "dqlcs/app/running/group.hpp"

#include "dqlcs/app/figures/charts.hpp"
#include "dqlcs/app/output/json.hpp"
#include "dqlcs/app/output/text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <set>
#include <thread>

namespace dqlcs::app {
namespace {

/// Host timeline phases other than these are waits that other tracks explain.
bool host_phase_counts(devices::Phase p) {
  return p == devices::Phase::compute || p == devices::Phase::hold || p == devices::Phase::stall_extension;
}

} // namespace

void DurationCounts::add(SimTime t) {
  fresh_.push_back(t.ns());
  ++n_;
  if (fresh_.size() >= std::max<std::size_t>(4096, counts_.size())) compact();
}

void DurationCounts::compact() const {
  if (fresh_.empty()) return;
  std::sort(fresh_.begin(), fresh_.end());
  std::vector<std::pair<std::int64_t, std::uint64_t>> merged;
  merged.reserve(counts_.size() + fresh_.size());
  std::size_t i = 0, j = 0;
  while (i < counts_.size() || j < fresh_.size()) {
    std::pair<std::int64_t, std::uint64_t> next;
    if (j == fresh_.size() || (i < counts_.size() && counts_[i].first <= fresh_[j])) {
      next = counts_[i++];
    } else {
      next = {fresh_[j++], 1};
    }
    if (!merged.empty() && merged.back().first == next.first)
      merged.back().second += next.second;
    else
      merged.push_back(next);
  }
  counts_ = std::move(merged);
  fresh_.clear();
}

SimTime DurationCounts::min() const {
  compact();
  return SimTime::from_ns(counts_.front().first);
}

SimTime DurationCounts::max() const {
  compact();
  return SimTime::from_ns(counts_.back().first);
}

SimTime DurationCounts::median() const {
  compact();
  std::uint64_t seen = 0;
  for (const auto& [value, count] : counts_) {
    seen += count;
    if (seen > n_ / 2) return SimTime::from_ns(value);
  }
  return SimTime::from_ns(counts_.back().first);
}

void TraceRecorder::record(const devices::TraceEvent& e) {
  devices::TraceEvent shifted = e;
  shifted.start += offset_;
  shifted.end += offset_;
  if (keep_) events_.push_back(shifted);
  if (analysis_ != nullptr) trial_.push_back(shifted);
}

void TraceRecorder::begin_trial(SimTime offset) {
  if (analysis_ != nullptr) analysis_->add_trial(std::exchange(trial_, {}));
  offset_ = offset;
}

std::vector<std::string> group_names(const dsl::ScenarioModel& m) {
  std::vector<std::string> names;
  for (const auto& g : m.world.robot.groups) names.push_back(g.name);
  return names;
}

TimingRun run_timing(const dsl::ScenarioModel& m, std::optional<std::uint64_t> max_cycles, bool keep_trace) {
  TimingAnalysis analysis(m);
  TimingRun run{TimingReport{}, TraceRecorder(group_names(m), keep_trace, &analysis)};
  DqlcsAgent agent = make_agent(m);
  devices::RobotWorld world(m.world, &run.trace);
  devices::LinkCounters total;
  SimTime elapsed{};
  auto records = run_experiment(
      world, agent, m.plan,
      [&](const TrialRecord& t) {
        elapsed += t.result.duration;
        run.trace.begin_trial(elapsed); // the next trial's times follow this one's
        total += world.last_counters();
      },
      [&] { return max_cycles && total.cycles >= *max_cycles; });
  run.report = analysis.finish();
  run.trace.end_analysis();
  run.report.counters = total;
  run.report.trials = records.size();
  run.report.trial_records = std::move(records);
  return run;
}

void BusRecorder::record(const devices::TraceEvent& e) {
  devices::TraceEvent shifted = e;
  shifted.start += offset_;
  shifted.end += offset_;
  if (keep_) events_.push_back(shifted);
  // The medium carries one frame, or one collision with its garbled frames, at a time, and they
  // are recorded as they end: in time order.
  if (e.phase == devices::Phase::bus_frame) frame_times_.add(e.duration());
  const std::int64_t from = std::max(shifted.start.ns(), busy_until_ns_);
  if (shifted.end.ns() > from) busy_ns_ += shifted.end.ns() - from;
  busy_until_ns_ = std::max(busy_until_ns_, shifted.end.ns());
}

BusTiming BusRecorder::timing(SimTime sim_time) const {
  BusTiming t;
  t.frames = frame_times_.size();
  if (t.frames > 0) {
    t.frame_min = frame_times_.min();
    t.frame_median = frame_times_.median();
    t.frame_max = frame_times_.max();
  }
  t.busy = SimTime::from_ns(busy_ns_);
  t.utilisation = sim_time.ns() > 0 ? static_cast<double>(busy_ns_) / static_cast<double>(sim_time.ns()) : 0.0;
  return t;
}

GroupTimingRun run_group_timing(const dsl::ScenarioModel& m, std::optional<std::uint64_t> max_cycles, bool keep_trace) {
  const std::size_t n = m.robots.size();
  std::vector<std::unique_ptr<TimingAnalysis>> analyses;
  GroupTimingRun run;
  run.bus_trace = BusRecorder(keep_trace);
  GroupHooks hooks;
  for (std::size_t i = 0; i < n; ++i) {
    analyses.push_back(std::make_unique<TimingAnalysis>(m.member(i)));
    run.traces.push_back(std::make_unique<TraceRecorder>(group_names(m.member(i)), keep_trace, analyses.back().get()));
    hooks.traces.push_back(run.traces.back().get());
  }
  hooks.bus_trace = &run.bus_trace;
  std::uint64_t most_cycles = 0; // of any robot, so far
  SimTime elapsed{};
  std::uint32_t group_trials = 0;
  hooks.on_trial = [&](const MemberRun& r, const MemberTrial&) {
    most_cycles = std::max(most_cycles, r.counters.cycles);
  };
  hooks.on_group_trial = [&](std::uint32_t g, SimTime duration) {
    group_trials = g;
    elapsed += duration;
    for (auto& t : run.traces) t->begin_trial(elapsed); // the next group trial's times follow this one's
    run.bus_trace.begin_trial(elapsed);
  };
  hooks.stop = [&] { return max_cycles && most_cycles >= *max_cycles; };
  GroupRun group = run_group(m, hooks);
  GroupTimingReport& rep = run.report;
  rep.scenario = m.name;
  rep.seed = m.seed;
  rep.group_trials = group_trials;
  rep.sim_time_s = elapsed.seconds();
  rep.bus_access = devices::access_name(m.bus.access);
  rep.bit_rate_bps = m.bus.bit_rate_bps;
  for (std::size_t i = 0; i < n; ++i) {
    TimingReport r = analyses[i]->finish();
    run.traces[i]->end_analysis();
    const MemberRun& member = group.members[i];
    r.seed = member.seed;
    r.counters = member.counters;
    r.trials = member.trials.size();
    for (const auto& t : member.trials) r.trial_records.push_back(t.record);
    rep.robots.push_back(member.name);
    rep.reports.push_back(std::move(r));
  }
  rep.bus = run.bus_trace.timing(elapsed);
  rep.bus.counters = group.bus;
  return run;
}

TimingReport analyse(const dsl::ScenarioModel& m, const TraceRecorder& trace) {
  TimingAnalysis a(m);
  a.add_trial(trace.events());
  return a.finish();
}

TimingAnalysis::TimingAnalysis(const dsl::ScenarioModel& m) : m_(&m), groups_(group_names(m)) {}

void TimingAnalysis::add_trial(std::vector<devices::TraceEvent> events) {
  // The trial's first sensing closes the open trials' last cycle; what the trial recorded before
  // it still belongs to that cycle (the request that starts it, in flight on the modem).
  std::optional<std::int64_t> first_sense;
  for (const auto& e : events) {
    if (devices::is_instant(e.phase)) continue;
    run_end_ = std::max(run_end_, e.end.ns());
    if (e.phase == devices::Phase::sense && (!first_sense || e.start.ns() < *first_sense)) first_sense = e.start.ns();
  }
  if (!first_sense) { // no cycle begins here: the open cycle goes on through it
    open_.insert(open_.end(), events.begin(), events.end());
    return;
  }
  if (!open_.empty()) {
    for (const auto& e : events)
      if (e.start.ns() < *first_sense) open_.push_back(e);
    analyse_cycles(open_, *first_sense);
  }
  open_ = std::move(events);
}

void TimingAnalysis::analyse_cycles(const std::vector<devices::TraceEvent>& ev, std::int64_t end_ns) {
  using devices::Phase;
  using devices::Track;
  // Spans in time order (stable: emission order among equal starts); instants in emission order.
  std::vector<std::size_t> order;
  std::vector<std::size_t> instants;
  for (std::size_t i = 0; i < ev.size(); ++i) (devices::is_instant(ev[i].phase) ? instants : order).push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return ev[a].start < ev[b].start; });

  std::vector<std::int64_t> cycle_starts;
  std::vector<const devices::TraceEvent*> motion_segments; // the base track: in time order, never overlapping
  for (const std::size_t i : order) {
    const auto& s = ev[i];
    if (s.phase == Phase::sense) cycle_starts.push_back(s.start.ns());
    if (s.phase == Phase::moving) motion_segments.push_back(&s);
  }

  std::size_t cursor = 0;
  std::size_t instant_cursor = 0;
  std::size_t motion_cursor = 0;
  for (std::size_t c = 0; c < cycle_starts.size(); ++c) {
    const std::int64_t c0 = cycle_starts[c];
    const std::int64_t c1 = c + 1 < cycle_starts.size() ? cycle_starts[c + 1] : end_ns;
    // The spans that start inside the cycle.
    while (cursor < order.size() && ev[order[cursor]].start.ns() < c0) ++cursor;
    std::vector<const devices::TraceEvent*> in;
    bool has_hold = false;
    std::int64_t moving = 0;
    double metres = 0.0;
    double degrees = 0.0;
    for (std::size_t k = cursor; k < order.size() && ev[order[k]].start.ns() < c1; ++k) {
      const auto& s = ev[order[k]];
      const Track track = devices::track_of(s.phase);
      if (track == Track::base) continue; // motion is summed below
      if (s.phase == Phase::hold) has_hold = true;
      if (track == Track::host && !host_phase_counts(s.phase)) continue;
      in.push_back(&s);
    }
    // The base's motion segments that overlap the cycle, however long ago they began.
    while (motion_cursor < motion_segments.size() && motion_segments[motion_cursor]->end.ns() <= c0) ++motion_cursor;
    for (std::size_t k = motion_cursor; k < motion_segments.size() && motion_segments[k]->start.ns() < c1; ++k) {
      const auto& s = *motion_segments[k];
      const std::int64_t from = std::max(c0, s.start.ns());
      const std::int64_t to = std::min(c1, s.end.ns());
      moving += to - from;
      metres += std::abs(s.translation_mps) * static_cast<double>(to - from) * 1e-9;
      degrees += std::abs(devices::to_deg(s.rotation_radps)) * static_cast<double>(to - from) * 1e-9;
    }
    std::uint32_t stall = 0;
    while (instant_cursor < instants.size() && ev[instants[instant_cursor]].start.ns() < c0) ++instant_cursor;
    for (std::size_t k = instant_cursor; k < instants.size() && ev[instants[k]].start.ns() < c1; ++k)
      if (ev[instants[k]].phase == Phase::decide) stall = ev[instants[k]].stall_counter;
    if (!has_hold) continue; // the last cycle of a trial (kill) or an abandoned one

    // Critical path: walk back from the cycle's end through the span that ends there.
    std::set<const devices::TraceEvent*> critical;
    std::int64_t at = c1;
    while (at > c0) {
      const devices::TraceEvent* best = nullptr;
      std::int64_t latest_end = c0;
      for (const auto* s : in) {
        if (s->end.ns() == at && s->start.ns() < at && (best == nullptr || s->start < best->start)) best = s;
        if (s->end.ns() < at) latest_end = std::max(latest_end, s->end.ns());
      }
      if (best == nullptr) {
        idle_ns_ += at - latest_end;
        at = latest_end;
        continue;
      }
      critical.insert(best);
      at = best->start.ns();
    }

    std::map<std::string, std::pair<std::int64_t, std::int64_t>> cycle_phase; // duration, critical
    std::map<std::string, std::int64_t> first_start;
    SimTime tof{};
    std::size_t motor_commands = 0;           // direction commands executed by the base this cycle
    std::set<devices::CommandKind> commanded; // commands the host sent (an E-stop discards them)
    std::set<devices::CommandKind> executed;  // commands that reached the base
    bool retransmitted = false;
    for (const auto* s : in) {
      const std::string name = devices::phase_name(*s, groups_);
      const Track track = devices::track_of(s->phase);
      const std::int64_t d = s->duration().ns();
      auto& [dur, crit] = cycle_phase[name];
      dur += d;
      if (critical.count(s) != 0) {
        crit += d;
        if (track == Track::modem_down || track == Track::modem_up || track == Track::serial_switch ||
            track == Track::base_link)
          link_ns_ += d;
        else if (track == Track::sonar || track == Track::command_computer)
          sensing_ns_ += d;
        else if (s->phase == Phase::compute)
          compute_ns_ += d;
        else if (s->phase == Phase::hold || s->phase == Phase::stall_extension)
          hold_ns_ += d;
      }
      if (!first_start.count(name)) first_start[name] = s->start.ns() - c0;
      if (track == Track::sonar) tof += s->duration();
      if (s->phase == Phase::command_to_base && devices::is_direction(s->command)) ++motor_commands;
      if (s->phase == Phase::command_to_base) executed.insert(s->command);
      if (s->phase == Phase::frame_char) commanded.insert(s->command);
      retransmitted = retransmitted || s->retransmission;
      if (acc_.find(name) == acc_.end()) acc_[name].track = devices::track_name(*s, groups_);
    }
    for (const auto& [name, dc] : cycle_phase) {
      Acc& a = acc_[name];
      a.per_cycle.add(SimTime::from_ns(dc.first));
      a.critical_ns += dc.second;
      a.critical_cycles += dc.second > 0;
      a.offset_sum += static_cast<double>(first_start[name]);
    }
    const SimTime cycle = SimTime::from_ns(c1 - c0);
    cycle_times_.add(cycle);
    total_ns_ += c1 - c0;
    moving_ns_ += moving;
    metres_sum_ += metres;
    degrees_sum_ += degrees;
    // The closed form is the regular cycle: one with retransmissions, or whose commands the E-stop
    // discarded, is left out of the cross-check (and counted).
    if (executed != commanded || retransmitted) {
      ++analytic_skipped_;
    } else {
      const SimTime analytic =
          devices::closed_form_cycle(m_->world.timing, m_->world.robot.groups.size(), tof, motor_commands, stall);
      analytic_sum_ += analytic.seconds();
      simulated_sum_ += cycle.seconds();
      analytic_max_diff_ = std::max(analytic_max_diff_, std::abs((analytic - cycle).ns()));
    }
  }
}

TimingReport TimingAnalysis::finish() {
  if (!open_.empty()) analyse_cycles(open_, run_end_);
  open_.clear();
  TimingReport r;
  r.scenario = m_->name;
  r.seed = m_->seed;
  r.modem_char = m_->world.timing.modem.char_time();
  r.sim_time_s = static_cast<double>(run_end_) * 1e-9;
  r.analytic_skipped = analytic_skipped_;
  r.action_cycles = cycle_times_.size();
  for (auto& [name, a] : acc_) {
    if (a.per_cycle.size() == 0) continue;
    PhaseStats p;
    p.name = name;
    p.track = a.track;
    p.cycles = a.per_cycle.size();
    p.min = a.per_cycle.min();
    p.max = a.per_cycle.max();
    p.median = a.per_cycle.median();
    p.share = total_ns_ == 0 ? 0.0 : static_cast<double>(a.critical_ns) / static_cast<double>(total_ns_);
    p.critical_cycles = a.critical_cycles;
    p.mean_offset_ns = a.offset_sum / static_cast<double>(a.per_cycle.size());
    r.phases.push_back(p);
  }
  std::sort(r.phases.begin(), r.phases.end(), [](const PhaseStats& a, const PhaseStats& b) {
    return a.mean_offset_ns != b.mean_offset_ns ? a.mean_offset_ns < b.mean_offset_ns : a.name < b.name;
  });
  r.idle = SimTime::from_ns(idle_ns_);
  if (cycle_times_.size() > 0) {
    r.cycle_min = cycle_times_.min();
    r.cycle_max = cycle_times_.max();
    r.cycle_median = cycle_times_.median();
    const double n = static_cast<double>(cycle_times_.size());
    r.cycle_mean_s = static_cast<double>(total_ns_) * 1e-9 / n;
    const double regular = n - static_cast<double>(r.analytic_skipped);
    r.analytic_mean_s = regular > 0 ? analytic_sum_ / regular : 0.0;
    r.analytic_simulated_mean_s = regular > 0 ? simulated_sum_ / regular : 0.0;
    r.metres_per_cycle = metres_sum_ / n;
    r.degrees_per_cycle = degrees_sum_ / n;
    r.analytic_max_difference = SimTime::from_ns(analytic_max_diff_);
    const double total = static_cast<double>(total_ns_);
    r.moving = static_cast<double>(moving_ns_) / total;
    r.link = static_cast<double>(link_ns_) / total;
    r.sensing = static_cast<double>(sensing_ns_) / total;
    r.compute = static_cast<double>(compute_ns_) / total;
    r.holding = static_cast<double>(hold_ns_) / total;
  }
  r.cycles_per_second = r.sim_time_s > 0 ? static_cast<double>(r.action_cycles) / r.sim_time_s : 0.0;
  return r;
}

namespace {
std::string critical_word(const PhaseStats& p) {
  return p.critical_cycles == 0 ? "no" : p.critical_cycles == p.cycles ? "yes" : "partly";
}
std::string ms3(SimTime t) { return fmt::format("{:.3f}", t.milliseconds()); }

} // namespace

namespace {

/// dqlcs-timing/1: the report as a JSON object (a group's timing nests one a robot).
Json timing_json(const TimingReport& r) {
  const auto ms = [](SimTime t) { return json_number(t.milliseconds()); };
  Json phases = Json::array();
  for (const auto& p : r.phases)
    phases.push_back({{"phase", p.name},
                      {"track", p.track},
                      {"cycles", p.cycles},
                      {"min_ms", ms(p.min)},
                      {"median_ms", ms(p.median)},
                      {"max_ms", ms(p.max)},
                      {"share", json_number(p.share)},
                      {"critical", critical_word(p)}});
  return {{"format", "dqlcs-timing/1"},
          {"scenario", r.scenario},
          {"seed", r.seed},
          {"trials", r.trials},
          {"action_cycles", r.action_cycles},
          {"phases", std::move(phases)},
          {"idle_ms", ms(r.idle)},
          {"cycle_ms",
           {{"min", ms(r.cycle_min)},
            {"median", ms(r.cycle_median)},
            {"max", ms(r.cycle_max)},
            {"mean", json_number(r.cycle_mean_s * 1e3)}}},
          {"analytic_cycle_ms",
           {{"mean", json_number(r.analytic_mean_s * 1e3)},
            {"simulated_mean", json_number(r.analytic_simulated_mean_s * 1e3)},
            {"max_difference", ms(r.analytic_max_difference)},
            {"cycles_left_out", r.analytic_skipped}}},
          {"modem_char_ms", ms(r.modem_char)},
          {"sim_time_s", json_number(r.sim_time_s)},
          {"cycles_per_second", json_number(r.cycles_per_second)},
          {"metres_per_cycle", json_number(r.metres_per_cycle)},
          {"degrees_per_cycle", json_number(r.degrees_per_cycle)},
          {"fractions",
           {{"moving", json_number(r.moving)},
            {"link", json_number(r.link)},
            {"sensing", json_number(r.sensing)},
            {"compute", json_number(r.compute)},
            {"hold", json_number(r.holding)}}},
          {"link", counters_json(r.counters)}};
}

} // namespace

std::string format_report(const TimingReport& r, Format f) {
  std::string out;
  if (f == Format::csv) {
    out = "phase,track,cycles,min_ms,median_ms,max_ms,share,critical\n";
    for (const auto& p : r.phases)
      out += fmt::format("{},{},{},{},{},{},{:.6f},{}\n", csv_field(p.name), p.track, p.cycles, ms3(p.min),
                         ms3(p.median), ms3(p.max), p.share, critical_word(p));
    out += fmt::format("cycle time,,{},{},{},{},1.000000,\n", r.action_cycles, ms3(r.cycle_min), ms3(r.cycle_median),
                       ms3(r.cycle_max));
    return out;
  }
  if (f == Format::json) return json_text(timing_json(r), 1, {"phases"}); // a phase a line
  out = fmt::format("Execution cycle of {} (seed {}): {} action cycles in {} trials, {:.3f} s simulated\n\n",
                    r.scenario, r.seed, r.action_cycles, r.trials, r.sim_time_s);
  out += fmt::format("{:<38} {:<17} {:>6} {:>10} {:>10} {:>10} {:>7}  {}\n", "phase", "track", "cycles", "min ms",
                     "median ms", "max ms", "share", "critical path");
  double shares = 0.0;
  for (const auto& p : r.phases) {
    out += fmt::format("{:<38} {:<17} {:>6} {:>10} {:>10} {:>10} {:>6.2f}%  {}\n", p.name, p.track, p.cycles,
                       ms3(p.min), ms3(p.median), ms3(p.max), 100.0 * p.share, critical_word(p));
    shares += p.share;
  }
  out += fmt::format("{:<38} {:<17} {:>6} {:>10} {:>10} {:>10} {:>6.2f}%\n", "total of the critical path", "",
                     r.action_cycles, "", "", "", 100.0 * shares);
  out += fmt::format("{:<38} {:<17} {:>6} {:>10} {:>10} {:>10}\n\n", "cycle time", "", r.action_cycles,
                     ms3(r.cycle_min), ms3(r.cycle_median), ms3(r.cycle_max));
  out += fmt::format("cycles per simulated second: {:.4f} (mean cycle {:.3f} ms)\n", r.cycles_per_second,
                     r.cycle_mean_s * 1e3);
  out += fmt::format("each action carried the robot {:.3f} m and turned it {:.2f}° on average\n", r.metres_per_cycle,
                     r.degrees_per_cycle);
  out += fmt::format("of each cycle: robot moving {:.1f}%; critical path on the link {:.1f}%, sensing {:.1f}%, host "
                     "compute {:.1f}%, hold {:.1f}%\n",
                     100 * r.moving, 100 * r.link, 100 * r.sensing, 100 * r.compute, 100 * r.holding);
  out += fmt::format("closed form (baud, characters, latency, toggles, compute, hold, time of flight at the measured "
                     "ranges): mean {:.3f} ms vs simulated {:.3f} ms; largest difference in a cycle {} ns (one modem "
                     "character is {:.3f} ms)",
                     r.analytic_mean_s * 1e3, r.analytic_simulated_mean_s * 1e3, r.analytic_max_difference.ns(),
                     r.modem_char.milliseconds());
  if (r.analytic_skipped > 0)
    out += fmt::format("; {} irregular cycles (retransmissions, commands discarded after an E-stop) left out",
                       r.analytic_skipped);
  out += "\n";
  const auto& c = r.counters;
  out += fmt::format("link: {} characters sent ({} up, {} down), {} lost, {} corrupted, {} retransmitted; {} cycles "
                     "abandoned; {} packets decoded, {} differing from what was sensed\n",
                     c.modem_chars_up + c.modem_chars_down, c.modem_chars_up, c.modem_chars_down, c.chars_lost,
                     c.chars_corrupted, c.chars_retransmitted, c.cycles_abandoned, c.cycles, c.packets_mismatched);
  return out;
}

std::string format_group_report(const GroupTimingReport& r, Format f) {
  const BusTiming& b = r.bus;
  std::string out;
  if (f == Format::csv) {
    out = "robot,phase,track,cycles,min_ms,median_ms,max_ms,share,critical\n";
    for (std::size_t i = 0; i < r.reports.size(); ++i) {
      const std::string rows = format_report(r.reports[i], Format::csv);
      std::size_t at = rows.find('\n') + 1; // past the header
      while (at < rows.size()) {
        const std::size_t end = rows.find('\n', at);
        out += csv_field(r.robots[i]) + "," + rows.substr(at, end + 1 - at);
        at = end + 1;
      }
    }
    out += fmt::format("bus,frame,bus,{},{},{},{},{:.6f},\n", b.frames, ms3(b.frame_min), ms3(b.frame_median),
                       ms3(b.frame_max), b.utilisation);
    return out;
  }
  const auto& c = b.counters;
  if (f == Format::json) {
    Json robots = Json::array();
    for (std::size_t i = 0; i < r.reports.size(); ++i)
      robots.push_back({{"name", r.robots[i]}, {"timing", timing_json(r.reports[i])}});
    Json j = {{"format", "dqlcs-group-timing/1"},
              {"scenario", r.scenario},
              {"seed", r.seed},
              {"group_trials", r.group_trials},
              {"sim_time_s", json_number(r.sim_time_s)},
              {"robots", std::move(robots)},
              {"bus",
               {{"access", r.bus_access},
                {"bit_rate_bps", json_number(r.bit_rate_bps)},
                {"frames", b.frames},
                {"frame_ms",
                 {{"min", json_number(b.frame_min.milliseconds())},
                  {"median", json_number(b.frame_median.milliseconds())},
                  {"max", json_number(b.frame_max.milliseconds())}}},
                {"busy_s", json_number(b.busy.seconds())},
                {"utilisation", json_number(b.utilisation)},
                {"bytes", c.bytes},
                {"collisions", c.collisions},
                {"lost", c.lost},
                {"delivered", c.delivered}}}};
    return json_text(j, 1, {"robots"}); // a robot a line
  }
  out = fmt::format("Execution cycles of the group {} (seed {}): {} robots, {} group trials, {:.3f} s simulated\n",
                    r.scenario, r.seed, r.robots.size(), r.group_trials, r.sim_time_s);
  for (std::size_t i = 0; i < r.reports.size(); ++i)
    out += fmt::format("\n== robot {} ==\n{}", r.robots[i], format_report(r.reports[i], Format::text));
  out += fmt::format("\n== bus ==\n{} bit/s, {} access: {} frames ({} delivered, {} collisions, {} lost), {} bytes\n",
                     r.bit_rate_bps, r.bus_access, b.frames, c.delivered, c.collisions, c.lost, c.bytes);
  if (b.frames > 0)
    out += fmt::format("a frame held the medium {} ms (min), {} ms (median), {} ms (max); the medium was busy {:.3f} s "
                       "of {:.3f} s simulated ({:.3f}%)\n",
                       ms3(b.frame_min), ms3(b.frame_median), ms3(b.frame_max), b.busy.seconds(), r.sim_time_s,
                       100.0 * b.utilisation);
  return out;
}

} // namespace dqlcs::app
