#include "dqlcs/devices/base_link.hpp"
#include "world_support.hpp"

#include <catch2/catch.hpp>

using namespace dqlcs;
using namespace dqlcs::devices;

namespace {
struct Listener final : BaseListener, MotionListener {
  void on_base_sent() override { ++sent; }
  void on_motion_changed() override { ++changes; }
  int sent = 0;
  int changes = 0;
};
struct Bench {
  Bench() : link(sched, line, base, counters, Tracer(&log)) { link.connect(listener, listener); }
  Scheduler sched;
  SerialDef line{9600, 10, SimTime{}};
  B12Base base{B12Def{}, Pose{}, SimTime{}};
  LinkCounters counters;
  test::EventLog log;
  Listener listener;
  BaseLink link;
};
} // namespace

TEST_CASE("base link: a command reaches the base after its characters and terminator", "[devices]") {
  Bench b;
  b.link.transmit("TV 00C8"); // 0.2 m/s
  b.sched.run_until(b.line.char_time() * 8 - SimTime::from_ns(1));
  CHECK(b.base.translation_velocity() == 0.0); // still on the line
  b.sched.run();
  CHECK(b.sched.now() == b.line.char_time() * 8);
  CHECK(b.base.translation_velocity() == Approx(0.2));
  CHECK(b.listener.sent == 1);
  CHECK(b.counters.base_commands == 1);
  REQUIRE(b.log.events.size() == 1);
  CHECK(b.log.events[0].command_text() == "TV 00C8");
  CHECK(b.log.events[0].command == CommandKind::translation_velocity);
}

TEST_CASE("base link: the base track gets one moving span per stretch of constant velocities", "[devices]") {
  Bench b;
  b.link.transmit("TV 00C8");
  b.sched.run();
  const SimTime started = b.sched.now();
  b.sched.run_until(SimTime::from_s(2));
  b.link.kill_now();
  b.link.close_motion(); // nothing more: the base stands still
  const auto moving = b.log.of(Phase::moving);
  REQUIRE(moving.size() == 1);
  CHECK(moving[0].start == started);
  CHECK(moving[0].end == SimTime::from_s(2));
  CHECK(moving[0].translation_mps == Approx(0.2));
  CHECK(detail(moving[0]) == "0.2 m/s 0 deg/s");
  CHECK(b.counters.base_commands == 2);
  CHECK(b.listener.changes == 2); // moving, then still
}

TEST_CASE("base link: a command the base does not know is counted as a base error", "[devices]") {
  Bench b;
  b.link.transmit("TV zz");
  b.sched.run();
  CHECK(b.counters.base_errors == 1);
  CHECK(b.listener.sent == 1); // the command computer carries on: the base ignores it
}
