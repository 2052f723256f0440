#pragma once
// Several robots in one arena (§4.2.1, Gaff's DLCS): to the others, each robot is a disc that
// reflects sonar, trips bumpers, blocks an IR detector's line of sight and trips the E-stop as a
// wall does, and an IR beacon when it carries one. A robot's sensors and E-stop see the arena's
// map with every other robot in it where that robot is at that instant. Geometry stays here:
// the learners never see it.
#include "dqlcs/core/sim_time.hpp"
#include "dqlcs/devices/b12_base.hpp"
#include "dqlcs/devices/geometry.hpp"
#include "dqlcs/devices/motion.hpp"

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace dqlcs::devices {

/// What the other robots see of one robot.
struct RobotBody {
  std::string name;                    ///< E-stop causes name it "robot <name>"
  double radius_m = 0.23;              ///< its footprint
  std::optional<int> beacon_frequency; ///< carries an IR beacon on this channel; its housing is the footprint
};

/// When two robots' footprints first come within reach of each other (centres `reach_m` apart).
struct PairContact {
  double t_s = 0.0;     ///< seconds into both motions: the contact, or where to look again
  bool contact = false; ///< false: none up to t_s (the horizon, or a grazing pass not yet decided)
};

/// The first t >= 0 at which robots moving on `a` and on `b` (each a disc; both motions start
/// at the same instant) have centres within `reach_m`, searched up to `horizon_s`. Solved by
/// conservative advancement: the gap between the discs closes no faster than the sum of their
/// translation speeds, so each step of gap / that sum cannot pass the contact. Within 1 nm it
/// counts as contact.
[[nodiscard]] PairContact pair_contact(const Motion& a, const Motion& b, double reach_m, double horizon_s);

/// Watches robot–robot contact for one robot's E-stop (estop_monitor.hpp).
class ContactWatcher {
public:
  /// Another robot changed course: solve again.
  virtual void on_neighbour_moved() = 0;

protected:
  ~ContactWatcher() = default;
};

class Arena {
public:
  Arena(const WorldMap& map, std::vector<RobotBody> bodies);

  /// Robot `i` is in the arena on `base` (nullptr: it is not, e.g. broken down); `watcher`, if
  /// any, is told when another robot changes course.
  void place(std::size_t i, const B12Base* base, ContactWatcher* watcher);
  [[nodiscard]] std::size_t size() const { return bodies_.size(); }
  [[nodiscard]] const RobotBody& body(std::size_t i) const { return bodies_[i]; }
  [[nodiscard]] bool present(std::size_t i) const { return bases_[i] != nullptr; }
  /// The map without the robots.
  [[nodiscard]] const WorldMap& map() const { return map_; }
  /// The map as robot `i` sees it at `now`: the arena's, and every other robot in it.
  [[nodiscard]] const WorldMap& view(std::size_t i, SimTime now);
  /// Robot `j`'s motion from `now` on (its pose then, its velocities).
  [[nodiscard]] Motion motion_of(std::size_t j, SimTime now) const;
  /// Robot `i` changed course: every other robot's watcher solves again.
  void moved(std::size_t i);
  /// An object of robot `i`'s view (nearest_object's index in `view(i, ...)`), numbered as the
  /// trace numbers it: a map object by its index in map(), another robot j as map()'s object
  /// count + j (group_object_name names both).
  [[nodiscard]] std::uint32_t trace_object(const WorldMap& view, std::size_t object) const;

private:
  const WorldMap& map_;
  std::vector<RobotBody> bodies_;
  std::vector<const B12Base*> bases_;
  std::vector<ContactWatcher*> watchers_;
  std::vector<WorldMap> views_; ///< per robot, rebuilt by view()
};

/// What Arena::trace_object's number names: object_name in `map`, or "robot <name>" of `robots`.
std::string group_object_name(const WorldMap& map, const std::vector<std::string>& robots, std::size_t object);

} // namespace dqlcs::devices
