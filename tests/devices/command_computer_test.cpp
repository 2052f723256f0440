#include "dqlcs/devices/command_computer.hpp"
#include "dqlcs/devices/robot_world.hpp"
#include "world_support.hpp"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using namespace dqlcs;
using namespace dqlcs::devices;

namespace {

/// One expected event: what it is and when it runs.
struct Step {
  Phase phase;
  CommandKind command = CommandKind::none;
  std::uint8_t index = 0;
  SimTime start{}, end{};
};

std::string describe(const Step& s) {
  TraceEvent e{.phase = s.phase, .start = s.start, .end = s.end, .command = s.command, .index = s.index};
  return phase_name(e, test::kGroupNames) + " [" + std::to_string(s.start.ns()) + ", " + std::to_string(s.end.ns()) +
      "] ns";
}

} // namespace

TEST_CASE("command computer: one execution cycle runs the steps of §5.1.6 in order, event by event", "[devices]") {
  WorldModel m = test::curly_facing_beacon(3.0);
  m.timing.stall_factor = 1.5;
  test::EventLog log;
  RobotWorld w(m, &log);
  const MotorCommand forward{Axis::translation, true, 0x0010};
  test::FixedAgent agent(forward, 1, {2}); // one translation, stall counter 2: hold × 3
  w.run_trial({1, 0}, agent);

  const TimingDef& t = m.timing;
  const SimTime cm = t.modem.char_time();
  const SimTime cb = t.base_link.char_time();
  std::vector<Step> expected;
  SimTime at{};
  auto next = [&](Phase p, SimTime d, CommandKind c = CommandKind::none, std::uint8_t k = 0) {
    expected.push_back({p, c, k, at, at + d});
    at += d;
  };
  auto alongside = [&](Phase p, SimTime d, CommandKind c = CommandKind::none, std::uint8_t k = 0) {
    expected.push_back({p, c, k, at, at + d}); // starts now, and something else sets the pace
  };
  // The pings' times of flight are the sensors' business: take them from the trace, in group order.
  const auto pings = log.of(Phase::time_of_flight);
  REQUIRE(pings.size() >= 3);

  const SimTime sense_start = at;
  next(Phase::request, cm); // step 2
  for (std::uint8_t g = 0; g < 3; ++g)
    next(Phase::time_of_flight, pings[g].duration(), CommandKind::none, g); // step 3: read
  next(Phase::package, t.package_time);                                     // step 3: package
  for (std::uint8_t k = 1; k <= 6; ++k) {                                   // step 3: transmit, a character per ack
    next(Phase::sensor_char, cm, CommandKind::none, k);
    if (k < 6) next(Phase::ack, cm, CommandKind::none, k);
  }
  const SimTime sense_end = at;
  alongside(Phase::ack, cm, CommandKind::none, 6); // the final ack, during the compute
  next(Phase::compute, t.host_compute);
  alongside(Phase::decide, SimTime{});
  const SimTime command_start = at;
  SimTime moving_start{};
  for (const CommandKind c : {CommandKind::translation_direction, CommandKind::translation_velocity}) {
    const std::size_t chars = c == CommandKind::translation_direction ? 2 : 7;
    for (std::size_t i = 0; i < chars + 2; ++i) next(Phase::frame_char, cm, c); // step 4 / 8: '<' command '>'
    next(Phase::toggle_to_base, t.toggle_time, c);                              // step 5 / 9
    next(Phase::command_to_base, cb * static_cast<std::int64_t>(chars + 1), c); // step 6 / 10
    if (c == CommandKind::translation_velocity) moving_start = at;
    next(Phase::toggle_to_host, t.toggle_time, c); // step 7 / 11
    next(Phase::ready, cm, c);                     // step 1: ready again
  }
  const SimTime command_end = at;
  next(Phase::hold, t.hold);                // the host holds the action
  next(Phase::stall_extension, t.hold * 2); // §5.3.5: × max(1, 1.5 × 2)
  const SimTime cycle_end = at;

  // The host's timeline phases of the cycle, and the base's motion from the velocity command on.
  expected.insert(expected.begin() + 1, Step{Phase::sense, CommandKind::none, 0, sense_start, sense_end});
  std::vector<Step> actual;
  bool moving_seen = false;
  for (const auto& e : log.by_start()) {
    if (e.start >= cycle_end) break;
    if (e.phase == Phase::moving) { // recorded when the motion changes: checked apart
      CHECK(e.start == moving_start);
      CHECK(e.translation_mps == Approx(0.016));
      moving_seen = true;
      continue;
    }
    if (e.phase == Phase::command) {
      CHECK(e.start == command_start);
      CHECK(e.end == command_end);
      continue;
    }
    actual.push_back({e.phase, e.command, e.index, e.start, e.end});
  }
  CHECK(moving_seen);
  // compute ends where the first frame starts; the host's sense phase sits beside the request.
  REQUIRE(actual.size() == expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    INFO("step " << i << ": expected " << describe(expected[i]) << ", got " << describe(actual[i]));
    CHECK(actual[i].phase == expected[i].phase);
    CHECK(actual[i].command == expected[i].command);
    CHECK(actual[i].index == expected[i].index);
    CHECK(actual[i].start == expected[i].start);
    CHECK(actual[i].end == expected[i].end);
  }
  // And the closed form beside the framing agrees with the cycle, nanosecond for nanosecond.
  SimTime tof{};
  for (std::size_t g = 0; g < 3; ++g) tof += pings[g].duration();
  CHECK(closed_form_cycle(t, 3, tof, 1, 2) == cycle_end);
}

TEST_CASE("command computer: after an E-stop a request is answered by the E-stop character, not sensor data",
          "[devices]") {
  WorldModel m = test::curly_facing_beacon(9.0);
  m.map.walls.push_back({"wall", Vec2(0.6, -2), Vec2(0.6, 2)});
  test::EventLog log;
  RobotWorld w(m, &log);
  test::FixedAgent agent(test::kForward, 40);
  CHECK(w.run_trial({1, 0}, agent).outcome == Outcome::estop);
  const auto estops = log.of(Phase::estop);
  REQUIRE(estops.size() == 1);
  CHECK(object_name(m.map, estops[0].object) == "wall wall"); // what set it off
  CHECK(estops[0].x_m ==
        Approx(0.6 - m.robot.radius_m - m.robot.estop.clearance_m).margin(1e-9)); // at the exact contact
  const auto kills = log.of(Phase::estop_kill);
  REQUIRE(kills.size() == 1);
  CHECK(kills[0].start == estops[0].start); // the interrupt acts at once
  CHECK(kills[0].duration() == m.timing.toggle_time + m.timing.base_link.char_time() * 3);
  CHECK(kills[0].command_text() == "KI");
  const auto answers = log.of(Phase::estop_char);
  REQUIRE(answers.size() == 1);
  CHECK(answers[0].character == protocol::estop);
  CHECK(answers[0].start > estops[0].start);
  for (const auto& c : log.of(Phase::sensor_char)) CHECK(c.start < estops[0].start); // none after
}

TEST_CASE("protocol: the worst-case trial is every cycle at its longest with the stall counter rising", "[devices]") {
  TimingDef t;
  t.hold = SimTime::from_ms(1000);
  t.stall_factor = 0.5;
  const SimTime tof = SimTime::from_ms(50);
  const double protocol = (closed_form_cycle(t, 3, tof, 2, 0) - t.hold).seconds();
  // Cycles 0..3 hold 1 × max(1, 0.5 k): 1, 1, 1, 1.5 s.
  CHECK(worst_case_trial_seconds(t, 3, tof, 4) == Approx(4 * protocol + 4.5));
  // With link faults, each of the 1 + 6 + 4 items may be sent again max_retransmissions times,
  // each after the acknowledgement timeout.
  t.faults.loss_probability = 0.1;
  CHECK(worst_case_trial_seconds(t, 3, tof, 4) >
        4 * protocol + 4.5 + 4 * 11 * t.faults.max_retransmissions * t.faults.ack_timeout.seconds());
  // A stall counter that rises every cycle makes the holds grow with the square of max_cycles.
  t.faults.loss_probability = 0.0;
  CHECK(worst_case_trial_seconds(t, 3, tof, 1000) > 0.5 * 1000.0 * 999.0 / 2.0);
}
