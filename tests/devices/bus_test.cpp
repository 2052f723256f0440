#include "dqlcs/devices/bus.hpp"

#include <catch2/catch.hpp>

#include <vector>

using namespace dqlcs;
using namespace dqlcs::devices;

namespace {

/// Keeps every frame it is handed, with the time it arrived.
struct Station final : BusReceiver {
  explicit Station(Scheduler& s) : sched(s) {}
  void on_frame(std::size_t from, const SharedClassifier& c) override { got.push_back({sched.now(), from, c.module}); }
  struct Got {
    SimTime at;
    std::size_t from;
    std::uint32_t module;
  };
  Scheduler& sched;
  std::vector<Got> got;
};

/// A 3-bit condition, 2-bit action classifier of module `module`: 8 + 6 + 2 + 64 = 80 payload bits.
SharedClassifier frame(std::uint32_t module) {
  SharedClassifier c;
  c.module = module;
  c.condition = Condition::exact(5, 3);
  c.action_bits = 2;
  return c;
}

} // namespace

TEST_CASE("bus: a frame holds the medium for its bits over the bit rate and reaches every other station", "[devices]") {
  Scheduler sched;
  BusDef def; // 9600 bit/s, 48 bits of overhead
  RngStream rng(1, "bus");
  BusCounters counters;
  Bus bus(sched, def, 3, rng, counters);
  Station a(sched), b(sched), c(sched);
  bus.attach(0, &a);
  bus.attach(1, &b);
  bus.attach(2, &c);
  CHECK(frame(0).payload_bits() == 80);
  const SimTime t = def.frame_time(80);
  CHECK(t == SimTime::from_ns(13'333'334)); // 128 bits at 9600 bit/s, whole ns up
  bus.send(1, frame(7));
  CHECK_FALSE(bus.idle());
  sched.run();
  CHECK(bus.idle());
  CHECK(b.got.empty()); // not back to the sender
  REQUIRE(a.got.size() == 1);
  REQUIRE(c.got.size() == 1);
  CHECK(a.got[0].at == t);
  CHECK(a.got[0].from == 1);
  CHECK(a.got[0].module == 7);
  CHECK(counters.frames == 1);
  CHECK(counters.bytes == 16);
  CHECK(counters.delivered == 1);
  CHECK(counters.collisions == 0);
}

TEST_CASE("bus: with fixed-priority arbitration the lowest-numbered waiting station goes first", "[devices]") {
  Scheduler sched;
  BusDef def;
  RngStream rng(1, "bus");
  BusCounters counters;
  Bus bus(sched, def, 4, rng, counters);
  Station listener(sched), s0(sched), s1(sched), s2(sched);
  bus.attach(0, &s0);
  bus.attach(1, &s1);
  bus.attach(2, &s2);
  bus.attach(3, &listener);
  bus.send(2, frame(2));
  bus.send(0, frame(0));
  bus.send(1, frame(1));
  bus.send(0, frame(10)); // station 0's second frame contends again after its first
  sched.run();
  REQUIRE(listener.got.size() == 4);
  const SimTime t = def.frame_time(80);
  CHECK(listener.got[0].module == 0);
  CHECK(listener.got[1].module == 10);
  CHECK(listener.got[2].module == 1);
  CHECK(listener.got[3].module == 2);
  for (std::size_t k = 0; k < 4; ++k)
    CHECK(listener.got[k].at == SimTime::from_ns(t.ns() * static_cast<std::int64_t>(k + 1)));
  CHECK(counters.collisions == 0);
}

TEST_CASE("bus: without arbitration frames sent at once collide, back off and get through", "[devices]") {
  Scheduler sched;
  BusDef def;
  def.access = BusAccess::collide;
  RngStream rng(3, "bus");
  BusCounters counters;
  Bus bus(sched, def, 3, rng, counters);
  Station s0(sched), s1(sched), listener(sched);
  bus.attach(0, &s0);
  bus.attach(1, &s1);
  bus.attach(2, &listener);
  bus.send(0, frame(0));
  bus.send(1, frame(1));
  sched.run();
  CHECK(counters.collisions >= 1);
  REQUIRE(listener.got.size() == 2);
  CHECK(counters.frames == 2 * counters.collisions + 2);
  CHECK(listener.got[0].at > def.frame_time(80)); // the first collision's time, then a backoff
  // One sender alone never collides.
  Scheduler sched2;
  BusCounters alone;
  Bus one(sched2, def, 3, rng, alone);
  Station r(sched2), q(sched2);
  one.attach(0, &r);
  one.attach(1, &q);
  one.send(0, frame(0));
  sched2.run();
  CHECK(alone.collisions == 0);
  CHECK(q.got.size() == 1);
}

TEST_CASE("bus: a frame collided max_attempts times is dropped and counted lost", "[devices]") {
  Scheduler sched;
  BusDef def;
  def.access = BusAccess::collide;
  def.max_attempts = 1; // the first collision drops both
  RngStream rng(3, "bus");
  BusCounters counters;
  Bus bus(sched, def, 3, rng, counters);
  Station s0(sched), s1(sched), listener(sched);
  bus.attach(0, &s0);
  bus.attach(1, &s1);
  bus.attach(2, &listener);
  bus.send(0, frame(0));
  bus.send(1, frame(1));
  sched.run();
  CHECK(counters.collisions == 1);
  CHECK(counters.lost == 2);
  CHECK(listener.got.empty());
  CHECK(bus.idle());
}

TEST_CASE("bus: loss is drawn from the bus's stream, one draw a frame, none at probability 0", "[devices]") {
  Scheduler sched;
  BusDef def;
  RngStream rng(1, "bus");
  const RngStream::State before = rng.state();
  BusCounters counters;
  Bus bus(sched, def, 2, rng, counters);
  Station a(sched), b(sched);
  bus.attach(0, &a);
  bus.attach(1, &b);
  for (int k = 0; k < 5; ++k) bus.send(0, frame(0));
  sched.run();
  CHECK(b.got.size() == 5);
  CHECK(rng.state() == before);
  def.loss_probability = 1.0;
  for (int k = 0; k < 5; ++k) bus.send(0, frame(0));
  sched.run();
  CHECK(b.got.size() == 5);
  CHECK(counters.lost == 5);
  CHECK(rng.state() != before);
}

TEST_CASE("bus: a station off the bus sends nothing and hears nothing; idle is announced", "[devices]") {
  Scheduler sched;
  BusDef def;
  RngStream rng(1, "bus");
  BusCounters counters;
  Bus bus(sched, def, 3, rng, counters);
  Station a(sched), c(sched);
  bus.attach(0, &a);
  bus.attach(2, &c); // station 1 is down
  int idled = 0;
  bus.on_idle([&] { ++idled; });
  bus.send(1, frame(1));
  CHECK(bus.idle());
  bus.send(0, frame(0));
  sched.run();
  CHECK(c.got.size() == 1);
  CHECK(counters.frames == 1);
  CHECK(idled == 1);
}

TEST_CASE("bus: a station that leaves finishes the frame on the medium and gives up the rest", "[devices]") {
  Scheduler sched;
  BusDef def;
  RngStream rng(1, "bus");
  BusCounters counters;
  Bus bus(sched, def, 2, rng, counters);
  Station a(sched), b(sched);
  bus.attach(0, &a);
  bus.attach(1, &b);
  for (int k = 0; k < 3; ++k) bus.send(0, frame(0));
  sched.step(); // the first frame takes the medium
  bus.detach(0);
  sched.run();
  CHECK(b.got.size() == 1); // the frame already sent got through
  CHECK(counters.frames == 1);
  CHECK(counters.lost == 2); // the two waiting were given up
  CHECK(bus.idle());
  bus.send(0, frame(0)); // off the bus now
  CHECK(bus.idle());
}
