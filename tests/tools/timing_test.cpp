#include "dqlcs/app/measure/what_if.hpp"
#include "dqlcs/app/timing/chrome_trace.hpp"
#include "dqlcs/app/timing/cycle_timing.hpp"
#include "mini_json.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <set>

using namespace dqlcs;

TEST_CASE("timing: the critical-path shares of the phases sum to the cycle time for approach goal", "[tools]") {
  const auto m = test::shipped("scenarios/thesis/approach_goal.toml", 1);
  const auto run = app::run_timing(m, std::nullopt);
  const auto& r = run.report;
  REQUIRE(r.action_cycles > 500);
  double shares = 0.0;
  for (const auto& p : r.phases) shares += p.share;
  CHECK(shares == Approx(1.0).epsilon(1e-12));
  CHECK(r.idle == SimTime{});
  // The last acknowledgement overlaps the host's compute: the only phase off the critical path.
  for (const auto& p : r.phases) {
    INFO(p.name);
    if (p.name == "ack 6")
      CHECK(p.critical_cycles == 0);
    else
      CHECK(p.critical_cycles > 0);
  }
  CHECK(r.cycle_min <= r.cycle_median);
  CHECK(r.cycle_median <= r.cycle_max);
  CHECK(r.moving > 0.8); // the base keeps moving while the host talks
  CHECK(r.link + r.sensing + r.compute + r.holding == Approx(1.0));
}

TEST_CASE("timing: the closed form agrees with the simulated cycle time within one character time", "[tools]") {
  for (const char* f : {"scenarios/thesis/approach_goal.toml", "scenarios/thesis/locate_goal.toml"}) {
    const auto m = test::shipped(f, 2);
    const auto r = app::run_timing(m, std::nullopt).report;
    INFO(f);
    CHECK(r.analytic_max_difference <= r.modem_char);
    CHECK(r.analytic_mean_s == Approx(r.analytic_simulated_mean_s).epsilon(1e-9));
    CHECK(r.analytic_skipped * 20 < r.action_cycles); // irregular cycles are rare without link faults
  }
}

TEST_CASE("timing: a trace's decisions are the module driving in their trial's session", "[tools]") {
  // Shaping: approach drives session 1 (40 trials), locate session 2, the combiner session 3.
  const auto m = test::shipped("scenarios/thesis/seek_goal_modular.toml", 1);
  const auto run = app::run_timing(m, std::nullopt, true);
  const test::Json doc = test::JsonParser(app::chrome_trace_json(run.trace, m, "t")).parse();
  std::map<std::string, std::size_t> by_module;
  for (const auto& e : doc.at("traceEvents").array())
    if (e.at("ph").str() == "i" && e.at("name").str() == "decide") {
      const std::string module = e.at("args").at("module").str();
      const auto u = m.module_index(module);
      REQUIRE(u);
      CHECK(e.at("args").at("condition").str().size() == m.arch.condition_bits(*u));
      ++by_module[module];
    }
  std::size_t expected_drivers = 0;
  for (const auto& s : m.plan.sessions) expected_drivers += s.driver ? 1 : 0;
  CHECK(by_module.size() == expected_drivers);
  std::size_t in_session_1 = 0;
  for (const auto& t : run.report.trial_records) in_session_1 += t.session == 0 ? t.result.cycles : 0;
  CHECK(by_module.at(m.arch.modules[*m.plan.sessions[0].driver].name) == in_session_1);
}

TEST_CASE("timing: a trace's E-stop names what the robot came close to", "[tools]") {
  const auto m = test::shipped("scenarios/examples/first_day.toml", 1);
  const auto run = app::run_timing(m, 300, true);
  const test::Json doc = test::JsonParser(app::chrome_trace_json(run.trace, m, "t")).parse();
  std::size_t estops = 0;
  for (const auto& e : doc.at("traceEvents").array())
    if (e.at("ph").str() == "i" && e.at("args").has("object")) {
      const std::string object = e.at("args").at("object").str();
      CHECK((object.rfind("wall ", 0) == 0 || object.rfind("obstacle ", 0) == 0 || object.rfind("beacon ", 0) == 0));
      CHECK(e.at("args").at("detail").str().rfind(object + " at (", 0) == 0);
      ++estops;
    }
  std::size_t expected = 0;
  for (const auto& t : run.report.trial_records) expected += t.result.outcome == Outcome::estop;
  CHECK(estops >= expected); // a goal trial can trip the E-stop during its final KI too
  CHECK(expected > 0);
}

TEST_CASE("timing: --cycles stops after the trial that reaches the count", "[tools]") {
  const auto m = test::shipped("scenarios/thesis/approach_goal.toml", 1);
  const auto r = app::run_timing(m, 40).report;
  CHECK(r.counters.cycles >= 40);
  CHECK(r.trials < 100);
}

TEST_CASE("timing: the trace is trace-event JSON with a track per device and a host track that tiles the run",
          "[tools]") {
  const auto m = test::shipped("scenarios/thesis/locate_goal.toml", 1);
  const auto run = app::run_timing(m, 60, true);
  const std::string text = app::chrome_trace_json(run.trace, m, "dqlcs test");
  const test::Json doc = test::JsonParser(text).parse();
  const auto& events = doc.at("traceEvents").array();
  std::map<double, std::string> track;
  for (const auto& e : events)
    if (e.at("ph").str() == "M" && e.at("name").str() == "thread_name")
      track[e.at("tid").num()] = e.at("args").at("name").str();
  std::set<std::string> names;
  for (const auto& [tid, n] : track) names.insert(n);
  for (const char* n : {"host", "modem.down", "modem.up", "command_computer", "switch", "base_link", "base",
                        "sonar.left", "sonar.middle", "sonar.right"})
    CHECK(names.count(n) == 1);
  double host_total_us = 0.0;
  double run_end_us = 0.0;
  std::size_t decisions = 0;
  for (const auto& e : events) {
    const std::string ph = e.at("ph").str();
    if (ph == "X") {
      REQUIRE(e.has("ts"));
      REQUIRE(e.has("dur"));
      CHECK(e.at("dur").num() >= 0.0);
      run_end_us = std::max(run_end_us, e.at("ts").num() + e.at("dur").num());
      if (track[e.at("tid").num()] == "host") host_total_us += e.at("dur").num();
    }
    if (ph == "i" && e.at("name").str() == "decide") {
      // The condition as its bit string and what it reads as (locate_goal's labels), the action likewise.
      CHECK(e.at("args").at("condition").str().size() == m.arch.condition_bits(0));
      CHECK(e.at("args").at("reads").str().find("goal") != std::string::npos);
      CHECK(e.at("args").at("action").str().size() == m.arch.modules[0].output_bits);
      CHECK(e.at("args").at("detail").str().find(e.at("args").at("condition").str() + " (") == 0);
      ++decisions;
    }
  }
  double simulated_s = 0.0;
  for (const auto& t : run.report.trial_records) simulated_s += t.result.duration.seconds();
  CHECK(host_total_us == Approx(simulated_s * 1e6).epsilon(1e-12));
  CHECK(run_end_us == Approx(simulated_s * 1e6).epsilon(1e-12));
  CHECK(decisions == run.report.action_cycles); // one decision per action cycle
}

TEST_CASE("timing: halving the baud rate lengthens every modem character by bits/baud", "[tools]") {
  std::vector<dsl::Diagnostic> errors;
  const std::string file = std::string(DQLCS_SOURCE_DIR) + "/scenarios/thesis/approach_goal.toml";
  app::WhatIfSettings ws;
  ws.seeds = {1};
  ws.max_cycles = 200;
  const auto rows = app::what_if(file, "timing.modem_baud", {"2400", "1200"}, ws, errors);
  REQUIRE(errors.empty());
  REQUIRE(rows.size() == 2);
  const auto measure = [&](std::size_t row, std::string_view column) {
    for (std::size_t q = 0; q < app::kWhatIfMeasures.size(); ++q)
      if (app::kWhatIfMeasures[q].column == column) return rows[row].measures[q]->median;
    FAIL("no measure " << column);
    return 0.0;
  };
  // 27 modem characters lie on each translation cycle's critical path: request, 6 sensor
  // characters, 5 polling acks, 4 + 9 command characters and 2 readies.
  const double extra_ms = 27 * (10.0 / 1200 - 10.0 / 2400) * 1e3;
  CHECK(measure(1, "modem_ms_per_cycle") - measure(0, "modem_ms_per_cycle") == Approx(extra_ms).epsilon(1e-6));
  CHECK(measure(1, "cycle_time_ms") > measure(0, "cycle_time_ms"));
  // The base keeps moving while the host talks: a slower link carries the robot further per action.
  CHECK(measure(1, "metres_per_cycle") > measure(0, "metres_per_cycle"));
  const std::string table = app::format_what_if("timing.modem_baud", rows, app::Format::csv);
  CHECK(table.rfind("timing.modem_baud,seeds,cycle_time_ms,cycle_time_ms_q1,cycle_time_ms_q3,cycle_time_ms_n,", 0) ==
        0);
  const std::string svg = app::what_if_svg("approach_goal", "timing.modem_baud", rows);
  CHECK(svg.find("<svg") == 0);
  // A panel a unit: no axis holds cycles and seconds at once.
  CHECK(svg.find("how many cycles a trial takes") != std::string::npos);
  CHECK(svg.find("how long the robot takes to reach the goal") != std::string::npos);
  CHECK(svg.find("cycles, or simulated seconds") == std::string::npos);
  CHECK(svg.find("timing.modem_baud (log scale)") != std::string::npos); // a baud rate: log axis
}

TEST_CASE("timing: --vary over seeds gives medians and quartiles; no goal is missing, not zero", "[tools]") {
  std::vector<dsl::Diagnostic> errors;
  const std::string file = std::string(DQLCS_SOURCE_DIR) + "/scenarios/thesis/approach_goal.toml";
  app::WhatIfSettings ws;
  ws.seeds = {1, 2, 3, 4, 5};
  ws.jobs = 2;
  // Two actions a trial cannot carry the robot from 6-7 units to the goal: no trial reaches it.
  ws.sets = {{"trials.count", "3"}, {"trials.max_cycles", "2"}};
  const auto rows = app::what_if(file, "timing.hold_s", {"0.25", "0.5"}, ws, errors);
  for (const auto& e : errors) FAIL(e.to_string());
  REQUIRE(rows.size() == 2);
  CHECK(rows[0].seeds == 5);
  const auto& cycle = rows[0].measures[0];
  REQUIRE(cycle);
  CHECK(cycle->n == 5);
  CHECK(cycle->q1 <= cycle->median);
  CHECK(cycle->median <= cycle->q3);
  // --set was applied: each run has 3 trials of at most 2 cycles.
  CHECK(rows[0].measures[5]->max <= 2.0);
  CHECK_FALSE(rows[0].measures[8]); // seconds_to_goal: no seed reached the goal
  const std::string csv = app::format_what_if("timing.hold_s", rows, app::Format::csv);
  CHECK(csv.find(",,,,0\n") != std::string::npos); // empty, with n = 0
  CHECK(app::format_what_if("timing.hold_s", rows, app::Format::json).find("\"seconds_to_goal\": null") !=
        std::string::npos);
  const std::string text = app::format_what_if("timing.hold_s", rows, app::Format::text);
  CHECK(text.find("no goal") != std::string::npos);
  CHECK(text.find("median [IQR] over 5 seeds") == 0);
  CHECK_FALSE(app::what_if_log_axis("timing.hold_s", rows)); // 2x: linear
  // The same on one thread.
  ws.jobs = 1;
  const auto again = app::what_if(file, "timing.hold_s", {"0.25", "0.5"}, ws, errors);
  CHECK(app::format_what_if("timing.hold_s", again, app::Format::csv) == csv);
}

TEST_CASE("timing: a what-if value out of range is a scenario error naming the override", "[tools]") {
  std::vector<dsl::Diagnostic> errors;
  const std::string file = std::string(DQLCS_SOURCE_DIR) + "/scenarios/thesis/approach_goal.toml";
  app::WhatIfSettings ws;
  ws.max_cycles = 10;
  const auto rows = app::what_if(file, "timing.modem_baud", {"10"}, ws, errors);
  CHECK(rows.empty());
  REQUIRE(errors.size() == 1);
  CHECK(errors[0].message.find("timing.modem_baud = 10 is out of range") != std::string::npos);
  CHECK(errors[0].message.find("(with timing.modem_baud=10)") != std::string::npos);
}

TEST_CASE("link faults: a trial the link ends is written as link_failure in trials.csv", "[tools]") {
  auto m = test::shipped("scenarios/thesis/approach_goal.toml", 1);
  m.world.timing.faults.loss_probability = 0.33;
  m.plan.resize(30);
  const auto run = app::run_scenario(m);
  CHECK(app::trials_csv(run).find(",link_failure,") != std::string::npos);
}

TEST_CASE("timing: a motion segment that spans many cycles counts in each of them", "[tools]") {
  const auto m = test::shipped("scenarios/thesis/approach_goal.toml", 1);
  app::TraceRecorder t(app::group_names(m));
  const SimTime s = SimTime::from_s(1);
  using devices::Phase;
  for (std::int64_t c = 0; c < 100; ++c) {
    t.record({.phase = Phase::sense, .start = s * c, .end = s * c + SimTime::from_ms(100)});
    t.record({.phase = Phase::hold, .start = s * c + SimTime::from_ms(100), .end = s * (c + 1)});
  }
  t.record({.phase = Phase::moving, .start = SimTime{}, .end = s * 100, .translation_mps = 0.1});
  const auto r = app::analyse(m, t);
  CHECK(r.action_cycles == 100);
  CHECK(r.moving == Approx(1.0));
  CHECK(r.metres_per_cycle == Approx(0.1));
}

TEST_CASE("timing: durations counted by value give the min, median and max of the sorted values", "[tools]") {
  // Many repeats and more values than one compaction holds, in an order far from sorted.
  app::DurationCounts counts;
  std::vector<std::int64_t> all;
  RngStream rng(5, "durations");
  for (int i = 0; i < 20000; ++i) {
    const auto v = static_cast<std::int64_t>(rng.next_u64() % (i % 3 == 0 ? 7 : 50000)) - 300;
    counts.add(SimTime::from_ns(v));
    all.push_back(v);
    if (i == 0 || i == 4095 || i == 9999 || i == 19999) {
      std::vector<std::int64_t> sorted = all;
      std::sort(sorted.begin(), sorted.end());
      REQUIRE(counts.size() == sorted.size());
      CHECK(counts.min().ns() == sorted.front());
      CHECK(counts.max().ns() == sorted.back());
      CHECK(counts.median().ns() == sorted[sorted.size() / 2]);
    }
  }
}

TEST_CASE("timing: analysed a trial at a time, a run reports exactly what its whole trace does", "[tools]") {
  // The trials' last cycles are closed by the next trial's first sensing: with link faults, some
  // trials end on a lost character and the next begins with the request still in flight.
  auto modular = test::shipped("scenarios/thesis/seek_goal_modular.toml", 4);
  auto faulty = test::shipped("scenarios/thesis/approach_goal.toml", 2);
  faulty.world.timing.faults.loss_probability = 0.1;
  faulty.world.timing.faults.corruption_probability = 0.05;
  for (const auto* m : {&modular, &faulty}) {
    const auto run = app::run_timing(*m, std::nullopt, true);
    REQUIRE(run.report.trials > 50);
    auto whole = app::analyse(*m, run.trace);
    whole.counters = run.report.counters;
    whole.trials = run.report.trials;
    CHECK(app::format_report(run.report, app::Format::json) == app::format_report(whole, app::Format::json));
    // Without the trace kept, the same report.
    CHECK(app::format_report(app::run_timing(*m, std::nullopt).report, app::Format::json) ==
          app::format_report(run.report, app::Format::json));
    CHECK(app::run_timing(*m, std::nullopt).trace.events().empty());
  }
}

TEST_CASE("timing: a group's robots are each analysed on the group's clock, and the bus's frames are timed",
          "[tools]") {
  const auto m = test::shipped("scenarios/examples/gaff_three_robots.toml", 7);
  const auto run = app::run_group_timing(m, 200);
  const auto& r = run.report;
  REQUIRE(r.robots == std::vector<std::string>{"a", "b", "c"});
  REQUIRE(r.reports.size() == 3);
  CHECK(r.group_trials < 100); // --cycles stopped it
  for (std::size_t i = 0; i < 3; ++i) {
    INFO(r.robots[i]);
    const auto& t = r.reports[i];
    CHECK(t.seed == m.member_seed(i));
    CHECK(t.trials == r.group_trials); // every robot up in every group trial
    CHECK(t.action_cycles > 0);
    CHECK(t.analytic_max_difference <= t.modem_char); // the closed form holds for each robot
    CHECK(t.sim_time_s <= r.sim_time_s);
    double shares = 0.0;
    for (const auto& p : t.phases) shares += p.share;
    CHECK(shares + t.idle.seconds() / (t.cycle_mean_s * static_cast<double>(t.action_cycles)) == Approx(1.0));
  }
  CHECK(std::max({r.reports[0].counters.cycles, r.reports[1].counters.cycles, r.reports[2].counters.cycles}) >= 200);
  // Priority access, no loss: every frame holds the medium its frame time, one at a time.
  const auto& b = r.bus;
  CHECK(b.frames == b.counters.frames);
  CHECK(b.counters.delivered == b.frames);
  CHECK(b.frames > 0);
  const SimTime frame = m.bus.frame_time(8 + 2 * 6 + 4 + 64);
  CHECK(b.frame_min == frame);
  CHECK(b.frame_max == frame);
  CHECK(b.busy.ns() == static_cast<std::int64_t>(b.frames) * frame.ns());
  CHECK(b.utilisation == Approx(b.busy.seconds() / r.sim_time_s));
  // The tables: a csv row per robot's phase and one for the bus; json that parses.
  const std::string csv = app::format_group_report(r, app::Format::csv);
  CHECK(csv.rfind("robot,phase,track,cycles,min_ms,median_ms,max_ms,share,critical\na,request,", 0) == 0);
  CHECK(csv.find("\nbus,frame,bus,") != std::string::npos);
  const test::Json doc = test::JsonParser(app::format_group_report(r, app::Format::json)).parse();
  CHECK(doc.at("format").str() == "dqlcs-group-timing/1");
  CHECK(doc.at("robots").array().size() == 3);
  CHECK(doc.at("bus").at("frames").num() == static_cast<double>(b.frames));
}

TEST_CASE("timing: in separate rooms without sharing, robot a's cycle is the robot alone's", "[tools]") {
  auto group = test::shipped("scenarios/examples/gaff_three_robots.toml", 7,
                             {{"group.arena", "separate"}, {"sharing.at_trial_end", "false"}});
  const auto alone = test::shipped("scenarios/thesis/monolithic.toml", 7);
  const auto g = app::run_group_timing(group, 150).report.reports[0];
  const auto a = app::run_timing(alone, std::nullopt).report;
  // The same trials, cycles and phases; only the clock differs (a group trial lasts as long as its
  // slowest robot).
  REQUIRE(g.trials < a.trials);
  const auto b = app::run_timing(alone, g.counters.cycles).report;
  CHECK(g.trials == b.trials);
  CHECK(g.action_cycles == b.action_cycles);
  CHECK(g.cycle_median == b.cycle_median);
  CHECK(g.cycle_mean_s == b.cycle_mean_s);
  REQUIRE(g.phases.size() == b.phases.size());
  for (std::size_t i = 0; i < g.phases.size(); ++i) {
    CHECK(g.phases[i].name == b.phases[i].name);
    CHECK(g.phases[i].median == b.phases[i].median);
    CHECK(g.phases[i].share == b.phases[i].share);
  }
  CHECK(g.sim_time_s >= b.sim_time_s);
}

TEST_CASE("timing: a group's trace has a process per robot and one for the bus, whose frames name their sender",
          "[tools]") {
  const auto m = test::shipped("scenarios/examples/gaff_three_robots.toml", 7);
  const auto run = app::run_group_timing(m, 200, true);
  const test::Json doc = test::JsonParser(app::chrome_trace_json(run, m)).parse();
  std::map<double, std::string> process;
  std::size_t frames = 0, robot_events = 0, robot_estops = 0;
  for (const auto& e : doc.at("traceEvents").array())
    if (e.at("ph").str() == "M" && e.at("name").str() == "process_name")
      process[e.at("pid").num()] = e.at("args").at("name").str();
  CHECK(process == std::map<double, std::string>{{1, "robot a"}, {2, "robot b"}, {3, "robot c"}, {4, "bus"}});
  for (const auto& e : doc.at("traceEvents").array()) {
    if (e.at("ph").str() == "i" && e.at("name").str() == "E-stop") {
      // What it came close to: a map object, or another robot by name (robots a and b meet at 185 s).
      const std::string object = e.at("args").at("object").str();
      CHECK_FALSE(object.empty());
      CHECK(object != "robot " + process[e.at("pid").num()].substr(6));
      robot_estops += object.rfind("robot ", 0) == 0;
    }
    if (e.at("ph").str() != "X") continue;
    if (e.at("pid").num() == 4) {
      CHECK(e.at("name").str().rfind("frame from robot ", 0) == 0);
      ++frames;
    } else {
      CHECK(e.at("cat").str() != "bus");
      ++robot_events;
    }
  }
  CHECK(frames == run.report.bus.frames);
  CHECK(robot_events > 0);
  CHECK(robot_estops >= 2); // both robots of a meeting trip, each naming the other
}

TEST_CASE("timing: a robot that is down records nothing in its down trials", "[tools]") {
  const auto m = test::shipped("scenarios/examples/gaff_three_robots.toml", 7,
                               {{"robots.b.down.from_trial", "2"}, {"robots.b.down.to_trial", "3"}});
  const auto r = app::run_group_timing(m, 150).report;
  REQUIRE(r.group_trials > 3);
  CHECK(r.reports[0].trials == r.group_trials);
  CHECK(r.reports[1].trials == r.group_trials - 2);
  CHECK(r.reports[1].analytic_max_difference <= r.reports[1].modem_char);
}
