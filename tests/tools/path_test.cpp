#include "dqlcs/app/figures/robot_path.hpp"
#include "dqlcs/app/output/text.hpp"
#include "dqlcs/app/running/run.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <sstream>

#include <cmath>

using namespace dqlcs;

TEST_CASE("path: a row per decision and an end row per trial, with the trial's outcome and what set off an E-stop",
          "[tools]") {
  auto m = test::shipped("scenarios/thesis/approach_goal.toml", 3);
  m.plan.resize(40);
  app::RunSettings s;
  s.path = true;
  const auto run = app::run_scenario(m, s);
  std::size_t expected_rows = 0;
  for (const auto& t : run.trials) expected_rows += t.result.cycles + 1;
  REQUIRE(run.path_points.size() == expected_rows);
  std::size_t i = 0;
  bool estop_seen = false;
  for (const auto& t : run.trials) {
    const auto& start = m.world.starts[t.start_index];
    INFO("trial " << t.trial);
    for (std::uint32_t c = 1; c <= t.result.cycles; ++c, ++i) {
      const auto& p = run.path_points[i];
      CHECK(p.trial == t.trial);
      CHECK(p.cycle == c);
      CHECK(p.outcome.empty());
      CHECK(p.condition.size() == 3); // the middle sonar's 3-bit range
      if (c == 1)
        CHECK((Eigen::Vector2d(p.x_m, p.y_m) - start.pose.position).norm() <= start.jitter_m * std::sqrt(2.0) + 1e-9);
      if (c > 1) CHECK(p.time > run.path_points[i - 1].time);
    }
    const auto& end = run.path_points[i++];
    CHECK(end.outcome == to_string(t.result.outcome));
    CHECK(end.time == t.result.duration);
    if (t.result.outcome == Outcome::estop) CHECK(!end.estop_cause.empty()); // (a goal trial may graze it too)
    estop_seen = estop_seen || !end.estop_cause.empty();
  }
  CHECK(estop_seen); // seed 3 drives into the beacon once in its first 40 trials
}

TEST_CASE("path: recording the path changes no result", "[tools]") {
  auto m = test::shipped("scenarios/thesis/approach_goal.toml", 5);
  m.plan.resize(25);
  app::RunSettings with;
  with.path = true;
  CHECK(app::trials_csv(app::run_scenario(m, with)) == app::trials_csv(app::run_scenario(m)));
}

TEST_CASE("path: the figure draws the room and trials 1 and 17", "[tools]") {
  auto m = test::shipped("scenarios/thesis/approach_goal.toml", 3);
  m.plan.resize(20);
  app::RunSettings s;
  s.path = true;
  const auto run = app::run_scenario(m, s);
  const auto files = app::output_files(m, run, false);
  std::string svg, csv;
  for (const auto& [name, text] : files) {
    if (name == "path.svg") svg = text;
    if (name == "path.csv") csv = text;
  }
  REQUIRE(!svg.empty());
  CHECK(csv.rfind("trial,cycle,time_s,x_m,y_m,heading_deg,condition,action,outcome,estop_cause\n", 0) == 0);
  CHECK(svg.find("data-trial=\"1\"") != std::string::npos);
  CHECK(svg.find("data-trial=\"17\"") != std::string::npos);
  CHECK(svg.find("data-trial=\"2\"") == std::string::npos);
  CHECK(svg.find("goal (beacon") != std::string::npos);
}

TEST_CASE("trials.csv: the seed, and for an E-stop what it came close to, where, and the robot's heading", "[tools]") {
  auto m = test::shipped("scenarios/thesis/approach_goal.toml", 3);
  m.plan.resize(40);
  app::RunSettings with_path;
  with_path.path = true; // the end row of each trial: where the robot stopped
  const auto run = app::run_scenario(m, with_path);
  const std::string csv = app::trials_csv(run);
  CHECK(
      csv.rfind(
          "trial,session,start,cycles,outcome,sim_time_s,cost,seed,estop_cause,estop_x_m,estop_y_m,estop_heading_deg\n",
          0) == 0);
  std::istringstream rows(csv);
  std::string row;
  std::getline(rows, row);
  std::size_t estops = 0;
  for (std::size_t i = 0; i < run.trials.size(); ++i) {
    REQUIRE(std::getline(rows, row));
    const auto f = app::csv_split(row);
    REQUIRE(f.size() == 12);
    CHECK(f[7] == "3");
    if (run.trials[i].result.outcome != Outcome::estop) {
      CHECK(f[8].empty());
      continue;
    }
    ++estops;
    CHECK(f[8] == "beacon goal"); // approach goal's room holds nothing else
    // The contact point lies on the beacon's housing (to the csv's millimetre), and the robot,
    // where its trial ended, within the clearance of it.
    const auto& b = m.world.map.beacons[0];
    const devices::Vec2 point(std::stod(f[9]), std::stod(f[10]));
    CHECK((point - b.position).norm() == Approx(b.radius_m).margin(1e-3));
    const auto end = std::find_if(run.path_points.begin(), run.path_points.end(), [&](const app::PathPoint& p) {
      return p.trial == run.trials[i].trial && !p.outcome.empty();
    });
    REQUIRE(end != run.path_points.end());
    CHECK(end->estop_cause == "beacon goal");
    CHECK((devices::Vec2(end->x_m, end->y_m) - point).norm() <=
          m.world.robot.radius_m + m.world.robot.estop.clearance_m + 2e-3);
  }
  CHECK(estops > 0);
  CHECK(csv.find(",3,beacon goal,") != std::string::npos);
  CHECK(csv.find(",goal,") != std::string::npos);
}

TEST_CASE("path: a delegated cycle shows the condition and action of the module that moved the robot", "[tools]") {
  // reward_vector: the combiner (4 condition bits, 4 action bits) drives; the thinkers approach
  // and locate (3 condition bits, 2 action bits each) move the robot in half the cycles.
  const auto m = test::shipped("scenarios/examples/reward_vector.toml", 1, {{"sessions.routed.delegate", "0.5"}});
  app::RunSettings s;
  s.path = true;
  auto mm = m;
  mm.plan.resize(5);
  const auto r = app::run_scenario(mm, s);
  std::size_t by_thinker = 0, by_combiner = 0;
  for (const auto& p : r.path_points) {
    if (!p.outcome.empty()) continue; // a trial's end row
    if (p.action.size() == 2) {
      CHECK(p.condition.size() == 3);
      ++by_thinker;
    } else {
      CHECK(p.action.size() == 4);
      CHECK(p.condition.size() == 4);
      ++by_combiner;
    }
  }
  CHECK(by_thinker > 0);
  CHECK(by_combiner > 0);
}
