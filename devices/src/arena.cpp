#include "dqlcs/devices/arena.hpp"

#include <cmath>
#include <limits>

namespace dqlcs::devices {

PairContact pair_contact(const Motion& a, const Motion& b, double reach_m, double horizon_s) {
  constexpr double kTouch = 1e-9; // m: a gap this small is contact
  constexpr int kMaxSteps = 1000; // a grazing pass: look again from where the steps got to
  const double closing = std::abs(a.v_mps) + std::abs(b.v_mps); // m/s: the fastest the gap can close
  double t = 0.0;
  for (int step = 0; step < kMaxSteps; ++step) {
    const double gap = (a.at(t).position - b.at(t).position).norm() - reach_m;
    if (gap <= kTouch) return {t, true};
    if (closing == 0.0) return {std::numeric_limits<double>::infinity(), false};
    t += gap / closing;
    if (t > horizon_s) return {horizon_s, false};
  }
  return {t, false};
}

Arena::Arena(const WorldMap& map, std::vector<RobotBody> bodies)
    : map_(map), bodies_(std::move(bodies)), bases_(bodies_.size(), nullptr), watchers_(bodies_.size(), nullptr),
      views_(bodies_.size()) {}

void Arena::place(std::size_t i, const B12Base* base, ContactWatcher* watcher) {
  bases_[i] = base;
  watchers_[i] = watcher;
}

Motion Arena::motion_of(std::size_t j, SimTime now) const { return bases_[j]->motion_at(now); }

const WorldMap& Arena::view(std::size_t i, SimTime now) {
  WorldMap& v = views_[i];
  v = map_;
  for (std::size_t j = 0; j < bodies_.size(); ++j) {
    if (j == i || bases_[j] == nullptr) continue;
    const RobotBody& b = bodies_[j];
    const Vec2 at = motion_of(j, now).start.position;
    if (b.beacon_frequency)
      v.beacons.push_back({b.name, at, *b.beacon_frequency, b.radius_m, true});
    else
      v.circles.push_back({b.name, at, b.radius_m, true});
  }
  return v;
}

std::uint32_t Arena::trace_object(const WorldMap& view, std::size_t object) const {
  const std::size_t beacons = map_.beacons.size(), circles = map_.circles.size();
  const std::size_t count = beacons + circles + map_.walls.size();
  const auto robot = [&](const std::string& name) {
    std::size_t j = 0;
    while (j < bodies_.size() && bodies_[j].name != name) ++j;
    return static_cast<std::uint32_t>(count + j);
  };
  if (object < view.beacons.size())
    return object < beacons ? static_cast<std::uint32_t>(object) : robot(view.beacons[object].name);
  object -= view.beacons.size();
  if (object < view.circles.size())
    return object < circles ? static_cast<std::uint32_t>(beacons + object) : robot(view.circles[object].name);
  return static_cast<std::uint32_t>(beacons + circles + object - view.circles.size());
}

std::string group_object_name(const WorldMap& map, const std::vector<std::string>& robots, std::size_t object) {
  const std::size_t count = map.beacons.size() + map.circles.size() + map.walls.size();
  if (object < count) return object_name(map, object);
  return object - count < robots.size() ? "robot " + robots[object - count] : std::string();
}

void Arena::moved(std::size_t i) {
  for (std::size_t j = 0; j < watchers_.size(); ++j)
    if (j != i && watchers_[j] != nullptr) watchers_[j]->on_neighbour_moved();
}

} // namespace dqlcs::devices
