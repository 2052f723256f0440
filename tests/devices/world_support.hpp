#pragma once
// Shared by the devices tests: a small Curly facing a beacon, a scripted agent, and a trace sink
// that keeps the typed events.
#include "dqlcs/devices/robot_world.hpp"

#include <algorithm>
#include <string>
#include <vector>

namespace dqlcs::test {

/// Keeps every event in the order it was recorded.
struct EventLog final : devices::TraceSink {
  void record(const devices::TraceEvent& e) override { events.push_back(e); }
  /// The events by start time (emission order among equal starts).
  [[nodiscard]] std::vector<devices::TraceEvent> by_start() const {
    std::vector<devices::TraceEvent> v = events;
    std::stable_sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.start < b.start; });
    return v;
  }
  [[nodiscard]] std::vector<devices::TraceEvent> of(devices::Phase p) const {
    std::vector<devices::TraceEvent> v;
    for (const auto& e : events)
      if (e.phase == p) v.push_back(e);
    return v;
  }
  std::vector<devices::TraceEvent> events;
};

/// Acts `cycles` times with one fixed motor command and the given stall counters, then reports the goal.
struct FixedAgent final : Agent {
  FixedAgent(MotorCommand c, std::uint32_t n, std::vector<std::uint32_t> stalls = {})
      : command(c), cycles_wanted(n), stall(std::move(stalls)) {}
  void begin_trial(const TrialContext&) override { taken = 0; }
  Decision on_percept(const Percept& p) override {
    percepts.push_back(p);
    Decision d;
    if (taken == cycles_wanted) {
      d.kind = Decision::Kind::goal;
      return d;
    }
    d.action.commands[0] = command;
    d.action.count = 1;
    d.stall_counter = taken < stall.size() ? stall[taken] : 0;
    ++taken;
    return d;
  }
  void on_estop() override { estopped = true; }
  [[nodiscard]] std::uint32_t cycles() const override { return taken; }
  [[nodiscard]] double trial_cost() const override { return 0.0; }

  MotorCommand command;
  std::uint32_t cycles_wanted;
  std::vector<std::uint32_t> stall;
  std::uint32_t taken = 0;
  bool estopped = false;
  std::vector<Percept> percepts;
};

/// Curly's three groups (left, middle, right) at the origin, facing +x, a beacon at (beacon_x, 0).
inline devices::WorldModel curly_facing_beacon(double beacon_x) {
  using namespace devices;
  WorldModel m;
  m.map.beacons.push_back({"goal", Vec2(beacon_x, 0.0), 2, 0.1});
  SensorGroupDef left, middle, right;
  left.name = "left";
  left.offset_m = Vec2(0.15, 0.06);
  left.angle_rad = deg(35);
  middle.name = "middle";
  middle.offset_m = Vec2(0.16, 0.0);
  right.name = "right";
  right.offset_m = Vec2(0.15, -0.06);
  right.angle_rad = deg(-35);
  m.robot.radius_m = 0.165;
  m.robot.groups = {left, middle, right};
  m.starts.push_back({"start", Pose{}, 0.0, 0.0});
  return m;
}

inline const std::vector<std::string> kGroupNames = {"left", "middle", "right"};

inline const MotorCommand kStill{Axis::translation, true, 0};
inline const MotorCommand kForward{Axis::translation, true, 0x00DC}; // 0.22 m/s

} // namespace dqlcs::test

namespace dqlcs::test {

/// Picks a random translation or rotation each cycle (its own RNG stream) and reports the goal
/// after `cycles` cycles: traffic for the link, with no learning in the way. With `arcs`, every
/// third cycle also moves the other axis, so the base drives an arc (the same draws either way).
struct WanderingAgent final : Agent {
  WanderingAgent(std::uint64_t seed, std::uint32_t n, bool arcs = false)
      : rng(seed, "wander"), cycles_wanted(n), arcs_too(arcs) {}
  void begin_trial(const TrialContext&) override { taken = 0; }
  Decision on_percept(const Percept&) override {
    Decision d;
    if (taken == cycles_wanted) {
      d.kind = Decision::Kind::goal;
      return d;
    }
    const bool translate = rng.bernoulli(0.5);
    d.action.commands[0] = MotorCommand{translate ? Axis::translation : Axis::rotation, rng.bernoulli(0.5),
                                        static_cast<std::uint16_t>(rng.below(translate ? 150 : 300))};
    d.action.count = 1;
    if (arcs_too && taken % 3 == 2) {
      d.action.commands[1] = MotorCommand{translate ? Axis::rotation : Axis::translation, taken % 2 == 0,
                                          static_cast<std::uint16_t>(translate ? 0x0190 : 0x00DC)};
      d.action.count = 2;
    }
    ++taken;
    return d;
  }
  void on_estop() override {}
  [[nodiscard]] std::uint32_t cycles() const override { return taken; }
  [[nodiscard]] double trial_cost() const override { return 0.0; }

  RngStream rng;
  std::uint32_t cycles_wanted;
  bool arcs_too;
  std::uint32_t taken = 0;
};

/// Runs `trials` trials of `agent` in `w`, summing the counters; returns the outcomes.
inline std::vector<Outcome> run_trials(devices::RobotWorld& w, Agent& agent, std::uint32_t trials,
                                       devices::LinkCounters& total) {
  std::vector<Outcome> outcomes;
  for (std::uint32_t t = 1; t <= trials; ++t) {
    outcomes.push_back(w.run_trial({t, 0}, agent).outcome);
    total += w.last_counters();
  }
  return outcomes;
}

} // namespace dqlcs::test
