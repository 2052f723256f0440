#include "dqlcs/devices/arena.hpp"
#include "dqlcs/devices/estop_monitor.hpp"
#include "dqlcs/devices/group_world.hpp"
#include "world_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

using namespace dqlcs;
using namespace dqlcs::devices;
using dqlcs::test::curly_facing_beacon;
using dqlcs::test::EventLog;

namespace {

Pose at(double x, double y, double heading_deg) { return Pose{Vec2(x, y), deg(heading_deg)}; }

/// Records when the E-stop's interrupt line was raised.
struct Line final : EstopInterrupt {
  explicit Line(const Scheduler& s) : sched(s) {}
  void estop_interrupt() override { raised.push_back(sched.now()); }
  const Scheduler& sched;
  std::vector<SimTime> raised;
};

bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

} // namespace

TEST_CASE("arena: a pair on straight lines touches at the earlier root, and not before", "[devices]") {
  // Paths crossing at angles: the contact is where the centres are `reach` apart, closing.
  for (int k = 0; k < 24; ++k) {
    const Motion a{at(0, 0, 15.0 * k), 0.2, 0.0};
    const Motion b{at(2.0, 0.5 * (k % 5) - 1.0, 180.0 - 7.0 * k), 0.05 * (k % 4), 0.0};
    const PairContact c = pair_contact(a, b, 0.4, 1e6);
    const auto gap = [&](double t) { return (a.at(t).position - b.at(t).position).norm(); };
    if (!c.contact) {
      for (double t = 0.0; t < 100.0; t += 0.01) REQUIRE(gap(t) > 0.4);
      continue;
    }
    CHECK(gap(c.t_s) == Approx(0.4).margin(1e-9));
    CHECK(gap(c.t_s * (1.0 - 1e-6)) > 0.4);
  }
}

TEST_CASE("arena: a robot more than ten seconds ahead trips the E-stop before a wall beyond it", "[devices]") {
  // a drives at 0.22 m/s at b, standing 3.5 m ahead: the footprints come within 0.05 m after
  // (3.5 - 2·0.165 - 0.05) / 0.22 = 14.18 s, with no course change on the way; the wall beyond
  // b would stop it at 35.6 s. (The E-stop once searched other robots 10 s ahead and missed b.)
  WorldMap map;
  map.walls.push_back({"far", Vec2(8, -5), Vec2(8, 5)});
  Scheduler sched;
  B12Base a(B12Def{}, at(0, 0, 0), SimTime{}), b(B12Def{}, at(3.5, 0, 0), SimTime{});
  Arena arena(map, {{"a", 0.165, {}}, {"b", 0.165, {}}});
  const EstopDef def{0.05};
  Line line_a(sched), line_b(sched);
  EstopMonitor ea(sched, map, 0.165, def, a, line_a, Tracer()), eb(sched, map, 0.165, def, b, line_b, Tracer());
  arena.place(0, &a, &ea, def.clearance_m);
  arena.place(1, &b, &eb, def.clearance_m);
  ea.join(arena, 0);
  eb.join(arena, 1);
  ea.arm();
  eb.arm();
  REQUIRE(a.execute("TV 00DC", SimTime{}) == B12Base::Result::ok);
  ea.on_motion_changed();
  sched.run_until(SimTime::from_seconds(60));
  REQUIRE(line_a.raised.size() == 1);
  CHECK(line_a.raised[0].seconds() == Approx((3.5 - 2 * 0.165 - 0.05) / 0.22).margin(1e-8));
  REQUIRE(ea.contact().has_value());
  CHECK(ea.contact()->object == "robot b");
  // b stands, and a comes within b's clearance at the same instant.
  REQUIRE(line_b.raised.size() == 1);
  CHECK(line_b.raised[0] == line_a.raised[0]);
}

TEST_CASE("arena: the neighbour structure's cell and epoch change nothing a group does", "[devices]") {
  // Nine robots close together drive, turn, drive arcs, meet and trip: every traced event of
  // every robot is the same whatever the grid's cells and the zones' epoch.
  WorldModel m = curly_facing_beacon(4.0);
  m.map.walls.push_back({"east", Vec2(3, -3), Vec2(3, 3)});
  m.map.walls.push_back({"south", Vec2(-3, -3), Vec2(3, -3)});
  GroupModel g;
  g.world = m;
  for (int i = 0; i < 9; ++i)
    g.members.push_back({std::string(1, static_cast<char>('a' + i)),
                         {{"start", at(-1.0 + 0.9 * (i % 3), -1.0 + 0.9 * (i / 3), 40.0 * i), 0.1, deg(20)}},
                         static_cast<std::uint64_t>(1 + i),
                         {}});
  const auto run = [&](ArenaDef def) {
    g.arena = def;
    std::vector<EventLog> logs(9);
    std::vector<TraceSink*> sinks;
    for (auto& l : logs) sinks.push_back(&l);
    GroupWorld world(g, sinks);
    std::vector<std::string> outcomes;
    for (std::uint32_t t = 1; t <= 4; ++t) {
      std::vector<test::WanderingAgent> agents;
      for (std::uint64_t i = 0; i < 9; ++i) agents.emplace_back(100 * t + i, 12, true);
      std::vector<MemberTurn> turns;
      for (auto& a : agents) turns.push_back({{t, 0}, &a});
      for (const auto& r : world.run_trial(turns))
        outcomes.push_back(std::to_string(static_cast<int>(r->outcome)) + "/" + std::to_string(r->cycles) + "/" +
                           std::to_string(r->duration.ns()));
    }
    return std::make_pair(outcomes, logs);
  };
  const auto [outcomes, logs] = run(ArenaDef{});
  std::size_t estops = 0;
  for (const auto& o : outcomes) estops += o.rfind(std::to_string(static_cast<int>(Outcome::estop)) + "/", 0) == 0;
  CHECK(estops > 0); // the robots do meet
  CHECK(estops < outcomes.size());
  for (const ArenaDef def : {ArenaDef{0.25, SimTime::from_ms(50)}, ArenaDef{100.0, SimTime::from_seconds(1000)},
                             ArenaDef{0.7, SimTime::from_ms(3300)}}) {
    const auto [other, other_logs] = run(def);
    CHECK(other == outcomes);
    for (std::size_t i = 0; i < logs.size(); ++i) {
      REQUIRE(logs[i].events.size() == other_logs[i].events.size());
      std::size_t differ = 0;
      for (std::size_t k = 0; k < logs[i].events.size(); ++k) {
        const TraceEvent &x = logs[i].events[k], &y = other_logs[i].events[k];
        differ +=
            !(x.phase == y.phase && x.start == y.start && x.end == y.end && same(x.echo_m, y.echo_m) &&
              same(x.x_m, y.x_m) && same(x.y_m, y.y_m) && same(x.heading_rad, y.heading_rad) && x.object == y.object);
      }
      CHECK(differ == 0);
    }
  }
}
