#include "dqlcs/app/figures/room.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace dqlcs;

namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

} // namespace

TEST_CASE("draw: the room shows what each sensor reads at the start, in metres and channels", "[tools]") {
  // approach_goal: Curly at (-2.39, 0) facing the goal beacon (radius 0.1 m) at the origin. The
  // middle sonar sits 0.16 m ahead of the centre: 2.39 - 0.16 - 0.10 = 2.13 m to the housing,
  // range 6 (of 0.3048 m units); the side groups look 35° away and hear nothing.
  const auto m = test::shipped("scenarios/thesis/approach_goal.toml", 1);
  const std::string svg = app::draw_scenario(m, 0, 0);
  CHECK(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0) == 0);
  CHECK(svg.find("middle sonar: an echo from 2.13 m, range 6") != std::string::npos);
  CHECK(svg.find("left sonar: no echo within 9.144 m") != std::string::npos);
  CHECK(svg.find("right sonar: no echo within 9.144 m") != std::string::npos);
  CHECK(svg.find("middle goal detectors: #1 (IR 1) sees none, #2 (IR 2) sees its beacon") != std::string::npos);
  CHECK(svg.find("left goal detectors: #1 (IR 1) sees none, #2 (IR 2) sees none") != std::string::npos);
  CHECK(svg.find("middle bumper: clear") != std::string::npos);
  CHECK(svg.find("goal (beacon, IR 2)") != std::string::npos);
  CHECK(svg.find(">6-7 units: trials 1-100, jitter ±0.15 m, ±2°</text>") != std::string::npos);
  CHECK(count(svg, "<g class=\"start\">") == 1);
  // Ticks a metre apart across the room, which spans x from about -2.8 to 0.4 m.
  for (const char* tick : {">-2</text>", ">-1</text>", ">0</text>"}) CHECK(svg.find(tick) != std::string::npos);
  CHECK(svg.find("E-stop: trips within 0.05 m of the footprint (radius 0.165 m)") != std::string::npos);
}

TEST_CASE("draw: a bumper against an object is filled, and names stay text", "[tools]") {
  // The start moved to 0.055 m (the footprint) and 0.06 m (the middle bumper) from the beacon's housing, ahead of the
  // middle bumper's 0.127 m.
  const auto m = test::shipped(
      "scenarios/thesis/approach_goal.toml", 1,
      {{"trials.starts",
        R"([{ name = "<nose & \"co\">", trials = [1, 100], position_m = [-0.32, 0.0], heading_deg = 0 }])"}});
  const std::string svg = app::draw_scenario(m, 0, 0);
  CHECK(svg.find("middle bumper: touches something") != std::string::npos);
  CHECK(svg.find("&lt;nose &amp; &quot;co&quot;&gt;: trial") != std::string::npos);
  CHECK(svg.find("<nose") == std::string::npos);
}

TEST_CASE("draw: a group's robots stand at their starts, and the drawn robot's sensors see them", "[tools]") {
  // gaff_three_robots: robot a's middle sonar meets robot c, and nothing of the map, on its way.
  const auto m = test::shipped("scenarios/examples/gaff_three_robots.toml", 1);
  REQUIRE(m.robots.size() == 3);
  const std::string svg = app::draw_scenario(m, 0, 0);
  CHECK(count(svg, "<g class=\"start\">") == 3);
  for (const auto& r : m.robots) CHECK(svg.find(">" + r.name + ": ") != std::string::npos);
  CHECK(svg.find("with the other robots at their starts") != std::string::npos);
  auto alone = m;
  alone.shared_arena = false; // separate arenas: the others are not there to see
  CHECK(app::draw_scenario(alone, 0, 0).find("with the other robots") == std::string::npos);
  CHECK(app::draw_scenario(alone, 0, 0) != svg);
}

TEST_CASE("draw: a start's trials are the runs of trials that start there, across sessions", "[tools]") {
  ExperimentPlan plan;
  plan.sessions.push_back({"a", 100, {{1, 50, 0}, {51, 100, 1}}});
  plan.sessions.push_back({"b", 20, {{1, 20, 0}}});
  plan.sessions.push_back({"c", 1, {{1, 1, 1}}});
  CHECK(app::start_trials(plan, 0) == "trials 1-50, 101-120");
  CHECK(app::start_trials(plan, 1) == "trials 51-100, 121");
  CHECK(app::start_trials(plan, 2) == "no trial");
  ExperimentPlan one;
  one.sessions.push_back({"a", 1, {{1, 1, 0}}});
  CHECK(app::start_trials(one, 0) == "trial 1");
}
