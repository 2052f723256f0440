#include "dqlcs/devices/serial_switch.hpp"
#include "world_support.hpp"

#include <catch2/catch.hpp>

using namespace dqlcs;
using namespace dqlcs::devices;

namespace {
struct Listener final : SwitchListener {
  explicit Listener(const SerialSwitch& s, const Scheduler& c) : sw(s), sched(c) {}
  void on_switched() override {
    positions.push_back(sw.position());
    times.push_back(sched.now());
  }
  const SerialSwitch& sw;
  const Scheduler& sched;
  std::vector<Port> positions;
  std::vector<SimTime> times;
};
} // namespace

TEST_CASE("serial switch: a toggle takes the toggle time and the port changes only at its end", "[devices]") {
  Scheduler sched;
  test::EventLog log;
  SerialSwitch sw(sched, SimTime::from_ms(3), Tracer(&log));
  Listener l(sw, sched);
  sw.connect(l);
  CHECK(sw.position() == Port::host);
  sw.toggle_to(Port::base, CommandKind::rotation_velocity);
  CHECK(sw.position() == Port::host); // still facing the host while it toggles
  sched.run();
  CHECK(l.positions == std::vector<Port>{Port::base});
  CHECK(l.times == std::vector<SimTime>{SimTime::from_ms(3)});
  REQUIRE(log.events.size() == 1);
  CHECK(log.events[0].phase == Phase::toggle_to_base);
  CHECK(log.events[0].command == CommandKind::rotation_velocity);
  CHECK(phase_name(log.events[0], test::kGroupNames) == "toggle to base (rotation velocity)");
}
