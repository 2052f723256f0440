#include "dqlcs/devices/robot_world.hpp"
#include "world_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>

using namespace dqlcs;
using namespace dqlcs::devices;

namespace {
/// An open arena: Curly wanders, a wall far off on every side.
WorldModel arena(std::uint64_t seed) {
  WorldModel m = test::curly_facing_beacon(3.0);
  m.seed = seed;
  for (const auto& [a, b] : {std::pair{Vec2(-6, -6), Vec2(6, -6)},
                             {Vec2(6, -6), Vec2(6, 6)},
                             {Vec2(6, 6), Vec2(-6, 6)},
                             {Vec2(-6, 6), Vec2(-6, -6)}})
    m.map.walls.push_back({"wall", a, b});
  return m;
}
} // namespace

TEST_CASE("link faults: 1% loss and corruption over 10,000 cycles - nothing misdecoded, every character counted",
          "[devices]") {
  WorldModel m = arena(3);
  m.timing.faults.loss_probability = 0.01;
  m.timing.faults.corruption_probability = 0.01;
  RobotWorld w(m);
  test::WanderingAgent agent(3, 50);
  LinkCounters c;
  const auto outcomes = test::run_trials(w, agent, 220, c);
  CHECK(c.cycles >= 10000);
  CHECK(c.packets_mismatched == 0);
  CHECK(c.chars_lost > 0);
  CHECK(c.chars_corrupted > 0);
  CHECK(c.chars_retransmitted > 0);
  CHECK(c.modem_chars_up + c.modem_chars_down == c.chars_delivered + c.chars_lost);
  CHECK(c.base_errors == 0); // damaged commands never reach the base
  CHECK(std::count(outcomes.begin(), outcomes.end(), Outcome::link_failure) == 0);
}

TEST_CASE("link faults: a link that loses a third of its characters ends some trials as link_failure", "[devices]") {
  WorldModel m = arena(1);
  m.timing.faults.loss_probability = 0.33;
  RobotWorld w(m);
  test::WanderingAgent agent(1, 30);
  LinkCounters c;
  const auto outcomes = test::run_trials(w, agent, 30, c);
  const auto failures = static_cast<std::uint64_t>(std::count(outcomes.begin(), outcomes.end(), Outcome::link_failure));
  CHECK(failures > 0);
  CHECK(c.cycles_abandoned >= failures * m.timing.faults.link_failure_after);
  CHECK(c.packets_mismatched == 0);
}

TEST_CASE("link faults: recovery armed on a link that never fails changes nothing", "[devices]") {
  // A loss probability of 1e-300 turns the fault machinery on - the modem draws from its stream,
  // the host arms timeouts of ack_timeout and would give up after max_retransmissions - but no
  // character is ever lost: every event must be that of the perfect link, whatever those are.
  auto trace_of = [](const WorldModel& m) {
    test::EventLog log;
    RobotWorld w(m, &log);
    test::WanderingAgent agent(4, 25);
    LinkCounters c;
    test::run_trials(w, agent, 20, c);
    CHECK(c.chars_lost == 0);
    CHECK(c.chars_retransmitted == 0);
    return log.events;
  };
  const WorldModel perfect = arena(4);
  const auto expected = trace_of(perfect);
  REQUIRE(expected.size() > 10000);
  for (const auto& [timeout, retries] : {std::pair{SimTime::from_ms(1), 0U}, {SimTime::from_ms(500), 9U}}) {
    WorldModel m = perfect;
    m.timing.faults.loss_probability = 1e-300;
    m.timing.faults.ack_timeout = timeout;
    m.timing.faults.max_retransmissions = retries;
    REQUIRE(m.timing.faults.enabled());
    const auto got = trace_of(m);
    REQUIRE(got.size() == expected.size());
    bool same = true;
    for (std::size_t i = 0; i < got.size() && same; ++i)
      same = got[i].phase == expected[i].phase && got[i].start == expected[i].start && got[i].end == expected[i].end &&
          got[i].character == expected[i].character;
    CHECK(same);
  }
}
