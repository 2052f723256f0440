#include "run.hpp"

#include "svg.hpp"

#include "dqlcs/devices/robot_world.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <unistd.h>

namespace dqlcs::app {
namespace {

/// Seconds with all nine decimals of the nanosecond clock: exact, locale-free.
std::string exact_seconds(SimTime t) {
  const std::int64_t ns = t.ns();
  return fmt::format("{}{}.{:09}", ns < 0 ? "-" : "", std::abs(ns) / 1'000'000'000, std::abs(ns) % 1'000'000'000);
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
    case '"': out += "\\\""; break;
    case '\\': out += "\\\\"; break;
    case '\n': out += "\\n"; break;
    case '\t': out += "\\t"; break;
    default:
      if (static_cast<unsigned char>(c) < 0x20)
        out += fmt::format("\\u{:04x}", static_cast<unsigned>(c));
      else
        out += c;
    }
  }
  return out + "\"";
}

} // namespace

MonolithicAgent make_agent(const dsl::ScenarioModel& m, bool expert) {
  const std::uint8_t cbits = m.task.inputs.bits();
  const std::uint8_t abits = m.task.actions.bits();
  QlcsParams params = m.qlcs;
  RuleBase rules = m.cover && !expert ? RuleBase(cbits, abits) : RuleBase::enumerate_all(cbits, abits, params.q_init);
  if (expert) {
    params.learning = false;
    params.epsilon = 0.0;
    for (std::size_t i = 0; i < rules.size(); ++i) {
      Classifier& c = rules[i];
      for (const auto& [cond, action] : m.expert)
        if (cond.matches(c.condition.bits)) {
          c.q = c.action == action ? 0.0 : 1.0;
          break;
        }
    }
  }
  Qlcs learner(m.module, std::move(rules), params, RngStream(m.seed, "learner." + m.module));
  return MonolithicAgent(m.task, std::move(learner));
}

void TrajectoryRecorder::on_update(const UpdateRecord& r) {
  if (rows == 0) csv = "trial,cycle,module,condition,action,cost,next_condition,terminal,q_before,q_after\n";
  csv += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", r.trial, r.cycle, *r.module, r.condition, r.action, r.cost,
                     r.next_condition.empty() ? "estop" : r.next_condition, r.terminal ? 1 : 0, r.q_before, r.q_after);
  ++rows;
}

RunResult run_scenario(const dsl::ScenarioModel& m, const RunSettings& settings) {
  RunResult r;
  r.agent = std::make_unique<MonolithicAgent>(make_agent(m, settings.expert));
  TrajectoryRecorder recorder;
  if (settings.trajectory) r.agent->set_observer(&recorder);
  devices::RobotWorld world(m.world);
  r.trials = run_experiment(world, *r.agent, m.plan, [&](const TrialRecord& t) {
    r.counters += world.last_counters();
    if (settings.on_trial) settings.on_trial(t);
  });
  r.agent->set_observer(nullptr);
  if (settings.trajectory)
    r.trajectory_csv = recorder.rows == 0
                           ? "trial,cycle,module,condition,action,cost,next_condition,terminal,q_before,q_after\n"
                           : std::move(recorder.csv);
  return r;
}

std::string trials_csv(const dsl::ScenarioModel& m, const std::vector<TrialRecord>& trials) {
  std::string s = "trial,start,cycles,outcome,sim_time_s,cost\n";
  for (const auto& t : trials) {
    const auto& start = m.world.starts[t.start_index];
    s += fmt::format("{},{},{},{},{},{}\n", t.trial, csv_field(start.name.empty() ? std::to_string(t.start_index + 1) : start.name),
                     t.result.cycles, to_string(t.result.outcome), exact_seconds(t.result.duration), t.result.cost);
  }
  return s;
}

std::string rules_csv(const dsl::ScenarioModel& m, const Qlcs& learner) {
  const RuleBase& rb = learner.rules();
  // Best = the first classifier of lowest Q among those with the same condition.
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::size_t> best_of;
  for (std::size_t i = 0; i < rb.size(); ++i) {
    const auto key = std::make_pair(rb[i].condition.care, rb[i].condition.bits);
    auto [it, fresh] = best_of.try_emplace(key, i);
    if (!fresh && rb[i].q < rb[it->second].q) it->second = i;
  }
  std::string s = "classifier,condition,action,q,visits,best,interpretation\n";
  for (std::size_t i = 0; i < rb.size(); ++i) {
    const Classifier& c = rb[i];
    const bool best = best_of.at({c.condition.care, c.condition.bits}) == i;
    const std::string interp = c.condition.care == ((1U << c.condition.length) - 1U)
                                   ? m.interpretation(c.condition.bits, c.action)
                                   : "If " + c.condition.to_string() + ", " + m.task.actions.label(c.action);
    s += fmt::format("{},{},{},{},{},{},{}\n", i + 1, c.condition.to_string(), bit_string(c.action, rb.action_bits()), c.q,
                     c.visits, best ? 1 : 0, csv_field(interp));
  }
  return s;
}

std::string counters_json(const devices::LinkCounters& c) {
  return fmt::format("{{\"chars_sent_up\": {}, \"chars_sent_down\": {}, \"chars_delivered\": {}, \"chars_lost\": {}, "
                     "\"chars_corrupted\": {}, \"chars_retransmitted\": {}, \"cycles_abandoned\": {}, "
                     "\"packets_mismatched\": {}, \"base_commands\": {}, \"base_errors\": {}, \"sonar_pings\": {}}}",
                     c.modem_chars_up, c.modem_chars_down, c.chars_delivered, c.chars_lost, c.chars_corrupted,
                     c.chars_retransmitted, c.cycles_abandoned, c.packets_mismatched, c.base_commands, c.base_errors,
                     c.sonar_pings);
}

std::string summary_json(const dsl::ScenarioModel& m, const RunResult& r, bool expert) {
  std::uint32_t goal = 0, timeout = 0, estop = 0, link_failure = 0;
  SimTime total{};
  double cost = 0.0;
  for (const auto& t : r.trials) {
    goal += t.result.outcome == Outcome::goal;
    timeout += t.result.outcome == Outcome::timeout;
    estop += t.result.outcome == Outcome::estop;
    link_failure += t.result.outcome == Outcome::link_failure;
    total += t.result.duration;
    cost += t.result.cost;
  }
  const auto n = static_cast<std::uint32_t>(r.trials.size());
  const std::uint32_t k = std::min<std::uint32_t>(10, n);
  std::string starts = "[";
  for (const auto& b : m.plan.starts) {
    const auto& sp = m.world.starts[b.start_index];
    starts += fmt::format("{}{{\"name\": {}, \"first\": {}, \"last\": {}, \"mean_cycles\": {}}}", starts.size() > 1 ? ", " : "",
                          json_string(sp.name), b.first, b.last, mean_cycles(r.trials, b.first, b.last));
  }
  starts += "]";
  return fmt::format(
      "{{\n"
      "  \"format\": \"dqlcs-summary/1\",\n"
      "  \"scenario\": {},\n"
      "  \"file\": {},\n"
      "  \"seed\": {},\n"
      "  \"policy\": {},\n"
      "  \"trials\": {},\n"
      "  \"outcomes\": {{\"goal\": {}, \"timeout\": {}, \"estop\": {}, \"link_failure\": {}}},\n"
      "  \"mean_cycles\": {},\n"
      "  \"mean_cycles_first_10\": {},\n"
      "  \"mean_cycles_last_10\": {},\n"
      "  \"starts\": {},\n"
      "  \"total_cost\": {},\n"
      "  \"sim_time_s\": {},\n"
      "  \"link\": {},\n"
      "  \"modules\": [{{\"name\": {}, \"classifiers\": {}, \"condition_bits\": {}, \"action_bits\": {}}}]\n"
      "}}\n",
      json_string(m.name), json_string(m.file), m.seed, expert ? "\"expert\"" : "\"qlcs\"", n, goal, timeout, estop, link_failure,
      mean_cycles(r.trials, 1, n), mean_cycles(r.trials, 1, k), mean_cycles(r.trials, n - k + 1, n), starts, cost,
      exact_seconds(total), counters_json(r.counters), json_string(m.module), r.agent->learner().rules().size(), m.task.inputs.bits(),
      m.task.actions.bits());
}

std::string learning_curve_svg(const dsl::ScenarioModel& m, const std::vector<TrialRecord>& trials) {
  Series cycles{"cycles a trial", {}, "#1f77b4", true, false};
  Series average{"mean of last 10", {}, "#ff7f0e", true, false};
  Series timeouts{"timeout", {}, "#d62728", false, true};
  Series estops{"E-stop", {}, "#000000", false, true};
  Series link_failures{"link failure", {}, "#9467bd", false, true};
  double window = 0.0;
  for (std::size_t i = 0; i < trials.size(); ++i) {
    const auto& t = trials[i];
    const double x = t.trial;
    const double y = t.result.cycles;
    cycles.points.emplace_back(x, y);
    window += y;
    if (i >= 10) window -= trials[i - 10].result.cycles;
    average.points.emplace_back(x, window / static_cast<double>(std::min<std::size_t>(i + 1, 10)));
    if (t.result.outcome == Outcome::timeout) timeouts.points.emplace_back(x, y);
    if (t.result.outcome == Outcome::estop) estops.points.emplace_back(x, y);
    if (t.result.outcome == Outcome::link_failure) link_failures.points.emplace_back(x, y);
  }
  std::vector<Series> all{cycles, average};
  if (!timeouts.points.empty()) all.push_back(timeouts);
  if (!estops.points.empty()) all.push_back(estops);
  if (!link_failures.points.empty()) all.push_back(link_failures);
  return line_chart(fmt::format("{} (seed {}): learning curve", m.name, m.seed), "trial", "cycles to the end of the trial", all);
}

std::vector<std::pair<std::string, std::string>> output_files(const dsl::ScenarioModel& m, const RunResult& r,
                                                              bool expert) {
  std::vector<std::pair<std::string, std::string>> files = {
      {"trials.csv", trials_csv(m, r.trials)},
      {"rules-" + m.module + ".csv", rules_csv(m, r.agent->learner())},
      {"summary.json", summary_json(m, r, expert)},
      {"learning-curve.svg", learning_curve_svg(m, r.trials)},
  };
  if (!r.trajectory_csv.empty()) files.emplace_back("trajectory.csv", r.trajectory_csv);
  return files;
}

void write_outputs_atomically(const std::string& dir, const std::vector<std::pair<std::string, std::string>>& files) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  const std::string tag = fmt::format(".dqlcs-tmp-{}", static_cast<long>(::getpid()));
  std::vector<fs::path> written;
  try {
    for (const auto& [name, contents] : files) {
      const fs::path tmp = fs::path(dir) / (name + tag);
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      written.push_back(tmp);
      out << contents;
      out.close();
      if (!out) throw std::runtime_error("cannot write " + tmp.string());
    }
    for (std::size_t i = 0; i < files.size(); ++i) fs::rename(written[i], fs::path(dir) / files[i].first);
  } catch (...) {
    std::error_code ec;
    for (const auto& p : written) fs::remove(p, ec);
    throw;
  }
}

} // namespace dqlcs::app
