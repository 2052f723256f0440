#include "dqlcs/devices/radio_modem.hpp"
#include "world_support.hpp"

#include <catch2/catch.hpp>

#include <bit>
#include <vector>

using namespace dqlcs;
using namespace dqlcs::devices;

namespace {

struct Received {
  char c;
  bool parity_ok;
  SimTime at;
};

struct End final : CharacterReceiver {
  explicit End(Scheduler& s) : sched(s) {}
  void receive(char c, bool parity_ok) override { got.push_back({c, parity_ok, sched.now()}); }
  Scheduler& sched;
  std::vector<Received> got;
};

struct Bench {
  explicit Bench(LinkFaultDef f = {}) : faults(f), modem(sched, line, faults, rng, counters, Tracer(&log)) {
    modem.connect(robot, host);
  }
  Scheduler sched;
  SerialDef line{2400, 10, SimTime::from_ms(5)};
  LinkFaultDef faults;
  RngStream rng{7, "modem"};
  LinkCounters counters;
  test::EventLog log;
  End robot{sched};
  End host{sched};
  RadioModem modem;
};

} // namespace

TEST_CASE("radio modem: characters queue in FIFO order, each a character time after the last", "[devices]") {
  Bench b;
  const SimTime c = b.line.char_time();
  b.modem.send(Direction::down, 'S', {.phase = Phase::request});
  b.modem.send(Direction::up, '7', {.phase = Phase::sensor_char, .index = 1});
  CHECK(b.modem.idle_at() == c * 2);
  b.sched.run();
  REQUIRE(b.robot.got.size() == 1);
  REQUIRE(b.host.got.size() == 1);
  CHECK(b.robot.got[0].c == 'S');
  CHECK(b.robot.got[0].at == c);    // down first
  CHECK(b.host.got[0].at == c * 2); // then up: one half-duplex channel
  CHECK(b.host.got[0].parity_ok);
  CHECK(b.counters.modem_chars_down == 1);
  CHECK(b.counters.modem_chars_up == 1);
  CHECK(b.counters.chars_delivered == 2);
  REQUIRE(b.log.events.size() == 2);
  CHECK(b.log.events[1].start == c);
  CHECK(b.log.events[1].character == '7');
}

TEST_CASE("radio modem: a corrupted character arrives one bit off and fails its parity", "[devices]") {
  Bench b(LinkFaultDef{.loss_probability = 0.0, .corruption_probability = 1.0});
  for (char ch : std::string("0123456789ABCDEF"))
    b.modem.send(Direction::up, ch, {.phase = Phase::sensor_char, .index = 1});
  b.sched.run();
  REQUIRE(b.host.got.size() == 16);
  for (std::size_t i = 0; i < 16; ++i) {
    const auto sent = static_cast<unsigned char>("0123456789ABCDEF"[i]);
    const auto got = static_cast<unsigned char>(b.host.got[i].c);
    CHECK_FALSE(b.host.got[i].parity_ok);
    CHECK(std::popcount(static_cast<unsigned>(sent ^ got)) == 1);
  }
  CHECK(b.counters.chars_corrupted == 16);
  for (const auto& e : b.log.events) CHECK(e.corrupted);
}

TEST_CASE("radio modem: a lost character takes its time on the link and never arrives", "[devices]") {
  Bench b(LinkFaultDef{.loss_probability = 1.0});
  b.modem.send(Direction::down, 'S', {.phase = Phase::request});
  b.modem.send(Direction::down, 'a', {.phase = Phase::ack, .index = 1});
  CHECK(b.modem.idle_at() == b.line.char_time() * 2);
  b.sched.run();
  CHECK(b.robot.got.empty());
  CHECK(b.counters.chars_lost == 2);
  CHECK(b.counters.chars_delivered == 0);
  CHECK(b.counters.modem_chars_down == b.counters.chars_delivered + b.counters.chars_lost);
}
