#include "app/timing.hpp"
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

TEST_CASE("timing: --cycles stops after the trial that reaches the count", "[tools]") {
  const auto m = test::shipped("scenarios/thesis/approach_goal.toml", 1);
  const auto r = app::run_timing(m, 40).report;
  CHECK(r.counters.cycles >= 40);
  CHECK(r.trials < 100);
}

TEST_CASE("timing: the trace is trace-event JSON with a track per device and a host track that tiles the run",
          "[tools]") {
  const auto m = test::shipped("scenarios/thesis/locate_goal.toml", 1);
  const auto run = app::run_timing(m, 60);
  const std::string text = app::chrome_trace_json(run.trace, "dqlcs test");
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
      CHECK(e.at("args").has("state"));
      CHECK(e.at("args").has("action"));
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
  const auto rows = app::what_if(file, "timing.modem_baud", {"2400", "1200"}, 1, 200, errors);
  REQUIRE(errors.empty());
  REQUIRE(rows.size() == 2);
  // 27 modem characters lie on each translation cycle's critical path: request, 6 sensor
  // characters, 5 polling acks, 4 + 9 command characters and 2 readies.
  const double extra_ms = 27 * (10.0 / 1200 - 10.0 / 2400) * 1e3;
  CHECK(rows[1].modem_ms_per_cycle - rows[0].modem_ms_per_cycle == Approx(extra_ms).epsilon(1e-6));
  CHECK(rows[1].cycle_time_s > rows[0].cycle_time_s);
  // The base keeps moving while the host talks: a slower link carries the robot further per action.
  CHECK(rows[1].metres_per_cycle > rows[0].metres_per_cycle);
  const std::string table = app::format_what_if("timing.modem_baud", rows, app::Format::csv);
  CHECK(table.rfind("timing.modem_baud,cycle_time_ms,modem_ms_per_cycle", 0) == 0);
  const std::string svg = app::what_if_svg("approach_goal", "timing.modem_baud", rows);
  CHECK(svg.find("<svg") == 0);
  CHECK(svg.find("how learning responds") != std::string::npos);
}

TEST_CASE("timing: a what-if value out of range is a scenario error naming the override", "[tools]") {
  std::vector<dsl::Diagnostic> errors;
  const std::string file = std::string(DQLCS_SOURCE_DIR) + "/scenarios/thesis/approach_goal.toml";
  const auto rows = app::what_if(file, "timing.modem_baud", {"10"}, 1, 10, errors);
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
  CHECK(app::trials_csv(m, run).find(",link_failure,") != std::string::npos);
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
