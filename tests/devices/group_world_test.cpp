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
using dqlcs::test::FixedAgent;
using dqlcs::test::kForward;

namespace {

/// A group in curly_facing_beacon's world: member i starts at `starts[i]`, seeded 1 + i.
GroupModel group_of(const WorldModel& world, const std::vector<Pose>& starts) {
  GroupModel g;
  g.world = world;
  for (std::size_t i = 0; i < starts.size(); ++i)
    g.members.push_back({std::string(1, static_cast<char>('a' + i)), {{"start", starts[i], 0.0, 0.0}}, 1 + i, {}});
  return g;
}

Pose at(double x, double y, double heading_deg) { return Pose{Vec2(x, y), deg(heading_deg)}; }

bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

bool same_event(const TraceEvent& a, const TraceEvent& b) {
  return a.phase == b.phase && a.start == b.start && a.end == b.end && a.character == b.character &&
      a.index == b.index && a.command == b.command && a.lost == b.lost && same(a.echo_m, b.echo_m) &&
      same(a.x_m, b.x_m) && same(a.y_m, b.y_m) && same(a.heading_rad, b.heading_rad) &&
      a.translation_mps == b.translation_mps && a.state == b.state && a.action_bits == b.action_bits;
}

} // namespace

TEST_CASE("group world: a group of one runs exactly as the robot world does", "[devices]") {
  WorldModel m = curly_facing_beacon(3.0);
  m.starts[0].jitter_m = 0.2;
  m.starts[0].jitter_rad = deg(10);
  m.timing.faults.loss_probability = 0.05; // the modem's stream is drawn too
  m.map.walls.push_back({"wall", Vec2(1.2, -2), Vec2(1.2, 2)});
  m.seed = 11;
  EventLog alone, grouped;
  RobotWorld world(m, &alone);
  GroupModel g;
  g.world = m;
  g.members.push_back({"curly", m.starts, m.seed, {}});
  GroupWorld group(g, {&grouped});
  for (std::uint32_t t = 1; t <= 3; ++t) {
    FixedAgent a1(kForward, 6), a2(kForward, 6);
    const TrialResult r1 = world.run_trial({t, 0}, a1);
    const auto r2 = group.run_trial({{{t, 0}, &a2}});
    REQUIRE(r2[0].has_value());
    CHECK(r1.outcome == r2[0]->outcome);
    CHECK(r1.cycles == r2[0]->cycles);
    CHECK(r1.duration == r2[0]->duration);
    CHECK(world.last_pose().position == group.last_pose(0).position);
    CHECK(world.last_counters().modem_chars_up == group.last_counters(0).modem_chars_up);
    CHECK(world.last_counters().events == group.last_counters(0).events);
    CHECK(world.last_estop().has_value() == group.last_estop(0).has_value());
  }
  REQUIRE(alone.events.size() == grouped.events.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < alone.events.size(); ++i) differ += !same_event(alone.events[i], grouped.events[i]);
  CHECK(differ == 0);
}

TEST_CASE("group world: two robots closing head-on touch when their gap has closed at both speeds", "[devices]") {
  const Motion a{at(0, 0, 0), 0.2, 0.0};
  const Motion b{at(3, 0, 180), 0.3, 0.0};
  const PairContact c = pair_contact(a, b, 0.5, 100.0);
  REQUIRE(c.contact);
  CHECK(c.t_s == Approx((3.0 - 0.5) / 0.5).epsilon(1e-9));
  // Side by side on parallel paths they never touch; standing apart, never either.
  CHECK_FALSE(pair_contact(a, Motion{at(0, 1, 0), 0.2, 0.0}, 0.5, 100.0).contact);
  const PairContact still = pair_contact(Motion{at(0, 0, 0), 0, 0}, Motion{at(3, 0, 0), 0, 0}, 0.5, 100.0);
  CHECK_FALSE(still.contact);
  CHECK(std::isinf(still.t_s));
  // Overlapping at the start: contact at once. Far apart: nothing up to the horizon.
  CHECK(pair_contact(a, Motion{at(0.3, 0, 0), 0, 0}, 0.5, 100.0).t_s == 0.0);
  const PairContact later = pair_contact(a, b, 0.5, 2.0);
  CHECK_FALSE(later.contact);
  CHECK(later.t_s == 2.0);
  // A robot on an arc is caught as it curves into the other's disc.
  const Motion arc{at(0, 0, 0), 0.2, 0.2}; // radius 1 m around (0, 1)
  const PairContact hit = pair_contact(arc, Motion{at(1, 1, 0), 0, 0}, 0.3, 100.0);
  REQUIRE(hit.contact);
  CHECK((arc.at(hit.t_s).position - Vec2(1, 1)).norm() == Approx(0.3).margin(1e-6));
}

TEST_CASE("group world: a robot's sonar sees another robot as a disc, and not one that is down", "[devices]") {
  WorldModel m = curly_facing_beacon(9.0);
  m.map.beacons.clear();
  // b stands 2 m ahead of a, facing away.
  GroupWorld g(group_of(m, {at(0, 0, 0), at(2.0, 0, 0)}));
  FixedAgent a(kForward, 0), b(kForward, 0);
  g.run_trial({{{1, 0}, &a}, {{1, 0}, &b}});
  REQUIRE(a.percepts.size() == 1);
  // Middle sonar at x = 0.16: b's footprint (radius 0.165) begins 1.675 m away: 5 units of 0.3048 m.
  CHECK(a.percepts[0].groups[1].range == 5);
  CHECK(b.percepts[0].groups[1].range == 7); // b looks at nothing: out of range
  FixedAgent alone(kForward, 0);
  g.run_trial({{{2, 0}, &alone}, {{2, 0}, nullptr}});
  CHECK(alone.percepts[0].groups[1].range == 7);
}

TEST_CASE("group world: a carried beacon is seen by the others' IR detectors on its channel", "[devices]") {
  WorldModel m = curly_facing_beacon(9.0);
  m.map.beacons.clear();
  GroupModel g = group_of(m, {at(0, 0, 0), at(2.0, 0, 0)});
  FixedAgent a(kForward, 0), b(kForward, 0);
  GroupWorld plain(g);
  plain.run_trial({{{1, 0}, &a}, {{1, 0}, &b}});
  CHECK_FALSE(a.percepts[0].groups[1].goal2);
  g.members[1].beacon_frequency = 2;
  GroupWorld carrying(g);
  FixedAgent a2(kForward, 0), b2(kForward, 0);
  carrying.run_trial({{{1, 0}, &a2}, {{1, 0}, &b2}});
  CHECK(a2.percepts[0].groups[1].goal2);
  CHECK_FALSE(a2.percepts[0].groups[1].goal1);
  CHECK(a2.percepts[0].groups[1].range == 5); // its housing is the robot's footprint
}

TEST_CASE("group world: driving into another robot trips the E-stop as a wall does", "[devices]") {
  WorldModel m = curly_facing_beacon(9.0);
  m.map.beacons.clear();
  // a drives at b, which stands 1.2 m ahead; both then stay.
  GroupWorld g(group_of(m, {at(0, 0, 0), at(1.2, 0, 90)}));
  FixedAgent a(kForward, 40), b(dqlcs::test::kStill, 40);
  const auto r = g.run_trial({{{1, 0}, &a}, {{1, 0}, &b}});
  REQUIRE(r[0].has_value());
  REQUIRE(r[1].has_value());
  CHECK(r[0]->outcome == Outcome::estop);
  CHECK(a.estopped);
  REQUIRE(g.last_estop(0).has_value());
  CHECK(g.last_estop(0)->object == "robot b");
  const double gap = (g.last_pose(1).position - g.last_pose(0).position).norm() - 2 * m.robot.radius_m;
  CHECK(gap > 0.0);   // stopped before contact
  CHECK(gap <= 0.05); // after coming within the E-stop clearance
  // b's E-stop sees a come within its clearance too.
  CHECK(r[1]->outcome == Outcome::estop);
  CHECK(g.last_estop(1)->object == "robot a");
}

TEST_CASE("group world: the members run concurrently and the group trial waits for the last", "[devices]") {
  WorldModel m = curly_facing_beacon(9.0);
  m.map.beacons.clear();
  GroupWorld g(group_of(m, {at(0, 0, 0), at(0, 3, 0)}));
  FixedAgent a(kForward, 2), b(kForward, 6);
  const auto r = g.run_trial({{{1, 0}, &a}, {{1, 0}, &b}});
  CHECK(r[0]->outcome == Outcome::goal);
  CHECK(r[1]->outcome == Outcome::goal);
  CHECK(r[0]->cycles == 2);
  CHECK(r[1]->cycles == 6);
  CHECK(r[0]->duration < r[1]->duration);
  // Each ran on its own cycle, from its own first request at time 0, as a robot alone would.
  RobotWorld alone(m);
  FixedAgent solo(kForward, 2);
  CHECK(alone.run_trial({1, 0}, solo).duration == r[0]->duration);
  // A member that is down sits the trial out.
  FixedAgent only(kForward, 1);
  const auto r2 = g.run_trial({{{2, 0}, nullptr}, {{2, 0}, &only}});
  CHECK_FALSE(r2[0].has_value());
  CHECK(r2[1]->cycles == 1);
}

TEST_CASE("group world: each member's streams are its own and named by it", "[devices]") {
  WorldModel m = curly_facing_beacon(9.0);
  GroupWorld g(group_of(m, {at(0, 0, 0), at(0, 3, 0)}));
  const NamedStreams s = g.random_streams();
  REQUIRE(s.size() == 11);
  CHECK(s[0].name == "a.start");
  CHECK(s[1].name == "a.modem");
  CHECK(s[2].name == "a.sonar.left");
  CHECK(s[5].name == "b.start");
  CHECK(s[0].stream->state() != s[5].stream->state());
  CHECK(s[10].name == "bus");
}

namespace {

/// A learner's side of the exchange on a hand-made list: offers `offers` frames, keeps what it takes.
struct ListExchange final : ClassifierExchange {
  explicit ListExchange(std::uint32_t module) {
    for (std::uint32_t k = 0; k < 3; ++k) list.push_back({module, Condition::exact(k, 3), 1, 2, 5.0 + k, 1, {}});
  }
  std::vector<SharedClassifier> offer(std::uint32_t m) const override {
    return {list.begin(), list.begin() + std::min<std::size_t>(m, list.size())};
  }
  MergeOutcome take(const SharedClassifier& c, MergeRule) override {
    taken.push_back(c.module);
    return MergeOutcome::merged;
  }
  std::vector<SharedClassifier> list;
  std::vector<std::uint32_t> taken;
};

} // namespace

TEST_CASE("group world: at trial end each member broadcasts its best over the bus, and the trial waits for it",
          "[devices]") {
  WorldModel m = curly_facing_beacon(9.0);
  m.map.beacons.clear();
  GroupModel gm = group_of(m, {at(0, 0, 0), at(0, 3, 0), at(0, 6, 0)});
  gm.sharing.at_trial_end = true;
  gm.sharing.best = 2;
  GroupWorld g(gm);
  FixedAgent a(kForward, 2), b(kForward, 3), c(kForward, 3);
  ListExchange xa(10), xb(11), xc(12);
  const auto r = g.run_trial({{{1, 0}, &a, &xa}, {{1, 0}, &b, &xb}, {{1, 0}, &c, &xc}});
  CHECK(g.last_bus().frames == 6);
  CHECK(g.last_bus().delivered == 6);
  CHECK(g.last_bus().bytes == 6 * 16);
  CHECK(g.last_sharing(0).offered == 2);
  CHECK(g.last_sharing(0).received == 4);
  CHECK(g.last_sharing(0).merged == 4);
  // Each took the others' frames: a's first (it ended first), then b's and c's by priority.
  CHECK(xa.taken == std::vector<std::uint32_t>{11, 11, 12, 12});
  CHECK(xb.taken == std::vector<std::uint32_t>{10, 10, 12, 12});
  // The results are the robots' own: the bus does not stretch a trial.
  CHECK(r[0]->cycles == 2);
  RobotWorld alone(m);
  FixedAgent solo(kForward, 3);
  CHECK(alone.run_trial({1, 0}, solo).duration == r[1]->duration);

  // A member that is down is off the bus: b's frames reach c alone.
  FixedAgent b2(kForward, 3), c2(kForward, 3);
  ListExchange yb(11), yc(12);
  g.run_trial({{{2, 0}, nullptr, &xa}, {{2, 0}, &b2, &yb}, {{2, 0}, &c2, &yc}});
  CHECK(yc.taken == std::vector<std::uint32_t>{11, 11});
  CHECK(g.last_sharing(0).received == 0);
  CHECK(g.last_bus().frames == 4);
}

TEST_CASE("group world: every k cycles a member broadcasts, counting its cycles across trials", "[devices]") {
  WorldModel m = curly_facing_beacon(9.0);
  GroupModel gm = group_of(m, {at(0, 0, 0), at(0, 3, 0)});
  gm.sharing.every_cycles = 4;
  gm.sharing.best = 1;
  GroupWorld g(gm);
  ListExchange xa(1), xb(2);
  FixedAgent a(kForward, 6), b(kForward, 1);
  g.run_trial({{{1, 0}, &a, &xa}, {{1, 0}, &b, &xb}});
  CHECK(g.last_sharing(0).offered == 1); // after cycle 4
  CHECK(g.last_sharing(1).offered == 0);
  FixedAgent a2(kForward, 2), b2(kForward, 1);
  g.run_trial({{{2, 0}, &a2, &xa}, {{2, 0}, &b2, &xb}});
  CHECK(g.last_sharing(0).offered == 1); // after its 8th cycle, the 2nd of this trial
  CHECK(xb.taken.size() == 2);
  // Sharing off: no bus at all.
  GroupModel off = group_of(m, {at(0, 0, 0), at(0, 3, 0)});
  GroupWorld quiet(off);
  FixedAgent a3(kForward, 6), b3(kForward, 1);
  quiet.run_trial({{{1, 0}, &a3, &xa}, {{1, 0}, &b3, &xb}});
  CHECK(quiet.last_bus().frames == 0);
}

TEST_CASE("group world: a robot that breaks down mid-trial stops dead where it is, and the others carry on",
          "[devices]") {
  WorldModel m = curly_facing_beacon(9.0);
  m.map.beacons.clear();
  // a drives at b, which stands 3 m ahead; b breaks down at 2 s, a long before a gets there.
  GroupWorld g(group_of(m, {at(0, 0, 0), at(3.0, 0, 90)}));
  FixedAgent a(kForward, 40), b(kForward, 40);
  const SimTime when = SimTime::from_seconds(2.0);
  const auto r = g.run_trial({{{1, 0}, &a}, {{1, 0}, &b, nullptr, when}});
  REQUIRE(r[1].has_value());
  CHECK(r[1]->outcome == Outcome::breakdown);
  CHECK(r[1]->duration == when); // cut short at that moment
  CHECK(r[1]->cycles < 40);
  // b stays where it stopped: a, driving on, trips its E-stop on it.
  REQUIRE(r[0].has_value());
  CHECK(r[0]->outcome == Outcome::estop);
  REQUIRE(g.last_estop(0).has_value());
  CHECK(g.last_estop(0)->object == "robot b");
  const double gap = (g.last_pose(1).position - g.last_pose(0).position).norm() - 2 * m.robot.radius_m;
  CHECK(gap > 0.0);
  CHECK(gap <= 0.05);
  // b's trip was cut short: its E-stop no longer watched, so it did not trip as a came close.
  CHECK_FALSE(g.last_estop(1).has_value());
  // A breakdown after the trial has ended changes nothing.
  FixedAgent a2(kForward, 2), b2(kForward, 2);
  const auto r2 = g.run_trial({{{2, 0}, &a2}, {{2, 0}, &b2, nullptr, SimTime::from_seconds(9000.0)}});
  CHECK(r2[1]->outcome == Outcome::goal);
}

TEST_CASE("group world: a robot that breaks down leaves the bus: it sends and hears nothing more", "[devices]") {
  WorldModel m = curly_facing_beacon(9.0);
  m.map.beacons.clear();
  GroupModel gm = group_of(m, {at(0, 0, 0), at(0, 3, 0)});
  gm.sharing.at_trial_end = true;
  gm.sharing.best = 2;
  GroupWorld g(gm);
  FixedAgent a(kForward, 6), b(kForward, 6);
  ListExchange ea(0), eb(0);
  const auto r = g.run_trial({{{1, 0}, &a, &ea, SimTime::from_seconds(1.0)}, {{1, 0}, &b, &eb}});
  CHECK(r[0]->outcome == Outcome::breakdown);
  CHECK(r[1]->outcome == Outcome::goal);
  CHECK(g.last_sharing(0).offered == 0);  // no broadcast at its cut-short trial's end
  CHECK(g.last_sharing(0).received == 0); // nor what b sent later
  CHECK(g.last_sharing(1).offered == 2);
  CHECK(g.last_bus().frames == 2);
}
