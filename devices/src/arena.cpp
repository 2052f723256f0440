#include "dqlcs/devices/arena.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <utility>

namespace dqlcs::devices {

namespace {
/// A stretch on a circular arc (both velocities non-zero); otherwise the footprint runs a line or stands.
bool on_arc(const Motion& m) { return m.v_mps != 0.0 && m.w_radps != 0.0; }
Vec2 velocity(const Motion& m) {
  return m.v_mps == 0.0 ? Vec2::Zero()
                        : Vec2(m.v_mps * std::cos(m.start.heading_rad), m.v_mps * std::sin(m.start.heading_rad));
}
} // namespace

PairContact pair_contact(const Motion& a, const Motion& b, double reach_m, double horizon_s) {
  constexpr double kTouch = 1e-9; // m: a gap this small is contact
  const auto within = [&](double t) { return t <= horizon_s ? PairContact{t, true} : PairContact{horizon_s, false}; };
  if (!on_arc(a) && !on_arc(b)) { // lines or standing: |p + v t| = reach, the earlier root
    const Vec2 p = a.start.position - b.start.position;
    if (p.norm() - reach_m <= kTouch) return {0.0, true};
    const Vec2 v = velocity(a) - velocity(b);
    const double vv = v.squaredNorm(), pv = p.dot(v);
    const double disc = pv * pv - vv * (p.squaredNorm() - reach_m * reach_m);
    if (vv == 0.0 || pv >= 0.0 || disc < 0.0) return {std::numeric_limits<double>::infinity(), false};
    return within((-pv - std::sqrt(disc)) / vv);
  }
  // On an arc, by conservative advancement: the gap closes no faster than the sum of the speeds.
  constexpr int kMaxSteps = 1000; // a grazing pass: look again from where the steps got to
  const double closing = std::abs(a.v_mps) + std::abs(b.v_mps); // m/s
  double t = 0.0;
  for (int step = 0; step < kMaxSteps; ++step) {
    const double gap = (a.at(t).position - b.at(t).position).norm() - reach_m;
    if (gap <= kTouch) return {t, true};
    t += gap / closing;
    if (t > horizon_s) return {horizon_s, false};
  }
  return {t, false};
}

Arena::Arena(const WorldMap& map, std::vector<RobotBody> bodies, ArenaDef def)
    : map_(map), def_(def), bodies_(std::move(bodies)), bases_(bodies_.size(), nullptr),
      watchers_(bodies_.size(), nullptr), clearance_m_(bodies_.size(), 0.0), views_(bodies_.size(), map),
      zones_(bodies_.size()), left_(bodies_.size()), cells_of_(bodies_.size()), stamp_(bodies_.size(), 0) {
  assert(def_.cell_m > 0.0 && def_.epoch > SimTime{});
}

void Arena::place(std::size_t i, const B12Base* base, ContactWatcher* watcher, double clearance_m) {
  if (present(i)) --present_;
  if (base != nullptr) ++present_;
  bases_[i] = base;
  watchers_[i] = watcher;
  clearance_m_[i] = clearance_m;
  erase(i);
  epoch_ = -1; // every zone drawn afresh at the next look-up
}

Motion Arena::motion_of(std::size_t j, SimTime now) const { return bases_[j]->motion_at(now); }

SimTime Arena::epoch_end(SimTime now) const {
  return SimTime::from_ns((now.ns() / def_.epoch.ns() + 1) * def_.epoch.ns());
}

std::int64_t Arena::cell(double x) const {
  constexpr double kFar = 1e9; // cells: a robot this far out shares the edge cell
  return static_cast<std::int64_t>(std::clamp(std::floor(x / def_.cell_m), -kFar, kFar));
}

namespace {
std::uint64_t cell_key(std::int64_t cx, std::int64_t cy) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(cx)) << 32U) | static_cast<std::uint32_t>(cy);
}
} // namespace

void Arena::erase(std::size_t i) {
  for (const std::uint64_t key : cells_of_[i]) {
    auto& robots = cells_[key];
    robots.erase(std::find(robots.begin(), robots.end(), i));
  }
  cells_of_[i].clear();
  zones_[i].reset();
}

void Arena::draw(std::size_t i, SimTime now) {
  erase(i);
  constexpr double kSlack = 1e-6; // m: rounding in the positions, many times over
  const double reach = std::abs(bases_[i]->translation_velocity()) * (epoch_end(now) - now).seconds();
  const Zone z{motion_of(i, now).start.position, bodies_[i].radius_m + reach + kSlack};
  zones_[i] = z;
  for (std::int64_t cx = cell(z.center.x() - z.radius_m); cx <= cell(z.center.x() + z.radius_m); ++cx)
    for (std::int64_t cy = cell(z.center.y() - z.radius_m); cy <= cell(z.center.y() + z.radius_m); ++cy) {
      cells_of_[i].push_back(cell_key(cx, cy));
      cells_[cell_key(cx, cy)].push_back(i);
    }
}

void Arena::refresh(SimTime now) {
  const std::int64_t e = now.ns() / def_.epoch.ns();
  if (e == epoch_) return;
  epoch_ = e;
  for (std::size_t i = 0; i < bases_.size(); ++i)
    if (present(i)) draw(i, now);
}

template <class Meets>
const std::vector<std::size_t>& Arena::near(std::size_t i, Vec2 lo, Vec2 hi, Meets&& meets) {
  ++lookup_;
  found_.clear();
  const auto visit = [&](const std::vector<std::size_t>& robots) {
    for (const std::size_t j : robots) {
      if (j == i || stamp_[j] == lookup_) continue;
      stamp_[j] = lookup_;
      if (meets(zones_[j]->center, zones_[j]->radius_m)) found_.push_back(j);
    }
  };
  const std::int64_t x0 = cell(lo.x()), x1 = cell(hi.x()), y0 = cell(lo.y()), y1 = cell(hi.y());
  if (static_cast<double>(x1 - x0 + 1) * static_cast<double>(y1 - y0 + 1) > static_cast<double>(cells_.size())) {
    for (const auto& [key, robots] : cells_) visit(robots); // a box wider than the robots' cells
  } else {
    for (std::int64_t cx = x0; cx <= x1; ++cx)
      for (std::int64_t cy = y0; cy <= y1; ++cy)
        if (const auto it = cells_.find(cell_key(cx, cy)); it != cells_.end()) visit(it->second);
  }
  std::sort(found_.begin(), found_.end());
  return found_;
}

const WorldMap& Arena::view(std::size_t i, SimTime now, std::span<const Sector> seen) {
  refresh(now);
  WorldMap& v = views_[i];
  v.beacons.resize(map_.beacons.size()); // the map's own objects come first and stay
  v.circles.resize(map_.circles.size());
  if (seen.empty()) return v;
  Vec2 lo = seen.front().bounds().first, hi = seen.front().bounds().second;
  for (const Sector& s : seen) {
    const auto [l, h] = s.bounds();
    lo = lo.cwiseMin(l);
    hi = hi.cwiseMax(h);
  }
  const auto& robots = near(i, lo, hi, [&](const Vec2& c, double r) {
    return std::any_of(seen.begin(), seen.end(), [&](const Sector& s) { return s.may_meet(c, r); });
  });
  for (const std::size_t j : robots) {
    const RobotBody& b = bodies_[j];
    const Vec2 at = motion_of(j, now).start.position;
    if (b.beacon_frequency)
      v.beacons.push_back({b.name, at, *b.beacon_frequency, b.radius_m, true});
    else
      v.circles.push_back({b.name, at, b.radius_m, true});
  }
  return v;
}

const std::vector<std::size_t>& Arena::contact_candidates(std::size_t i, SimTime now) {
  refresh(now);
  if (!zones_[i]) {
    found_.clear();
    return found_;
  }
  const Zone z = *zones_[i];
  const double reach = z.radius_m + clearance_m_[i];
  return near(i, z.center.array() - reach, z.center.array() + reach,
              [&](const Vec2& c, double r) { return (c - z.center).norm() <= reach + r; });
}

void Arena::moved(std::size_t i, SimTime now) {
  left_[i] = zones_[i];
  refresh(now);
  if (present(i)) draw(i, now);
}

void Arena::tell_neighbours(std::size_t i) {
  const std::optional<Zone> before = std::exchange(left_[i], std::nullopt);
  const std::optional<Zone>& after = zones_[i];
  if (!before && !after) return;
  const double widest = *std::max_element(clearance_m_.begin(), clearance_m_.end());
  Vec2 lo(std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto* z : {&before, &after})
    if (*z) {
      lo = lo.cwiseMin(Vec2((*z)->center.array() - ((*z)->radius_m + widest)));
      hi = hi.cwiseMax(Vec2((*z)->center.array() + ((*z)->radius_m + widest)));
    }
  told_ = near(i, lo, hi, [&](const Vec2& c, double r) {
    const auto meets = [&](const std::optional<Zone>& z) {
      return z && (c - z->center).norm() <= z->radius_m + r + widest;
    };
    return meets(before) || meets(after);
  });
  for (const std::size_t j : told_)
    if (watchers_[j] != nullptr) watchers_[j]->on_neighbour_moved();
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

} // namespace dqlcs::devices
