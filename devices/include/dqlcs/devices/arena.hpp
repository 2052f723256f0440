#pragma once
// Several robots in one arena (§4.2.1, Gaff's DLCS): to the others, each robot is a disc that
// reflects sonar, trips bumpers, blocks an IR detector's line of sight and trips the E-stop as a
// wall does, and an IR beacon when it carries one. A robot's sensors and E-stop see the arena's
// map with every other robot that could matter where that robot is at that instant; a neighbour
// structure (ArenaDef) finds those without looking at the rest. Geometry stays here: the
// learners never see it.
#include "dqlcs/core/sim_time.hpp"
#include "dqlcs/devices/b12_base.hpp"
#include "dqlcs/devices/geometry.hpp"
#include "dqlcs/devices/motion.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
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
/// at the same instant) have centres within `reach_m`, searched up to `horizon_s`. Lines and
/// standing robots in closed form (the earlier root of |Δp + Δv·t| = reach); a robot on an arc by
/// conservative advancement: the gap between the discs closes no faster than the sum of their
/// translation speeds, so each step of gap / that sum cannot pass the contact. Within 1 nm it
/// counts as contact.
[[nodiscard]] PairContact pair_contact(const Motion& a, const Motion& b, double reach_m, double horizon_s);

/// Watches robot–robot contact for one robot's E-stop (estop_monitor.hpp).
class ContactWatcher {
public:
  /// Another robot near enough to matter changed course: solve again.
  virtual void on_neighbour_moved() = 0;

protected:
  ~ContactWatcher() = default;
};

/// The arena's neighbour structure: which robots a sensor reading or an E-stop must consider.
/// Every robot has a zone, a disc that holds its footprint from when the zone was drawn to the
/// end of the epoch; zones are drawn again when the robot changes course and when an epoch
/// begins, and sit in a grid of square cells. Results do not depend on these two numbers
/// (arena_test checks): a reading or a contact is computed exactly over every robot whose
/// zone could matter; they only decide how few others are looked at.
struct ArenaDef {
  double cell_m = 2.0;                    ///< side of a grid cell
  SimTime epoch = SimTime::from_ms(1000); ///< zones reach this far ahead, at most
};

class Arena {
public:
  Arena(const WorldMap& map, std::vector<RobotBody> bodies, ArenaDef def = {});

  /// Robot `i` is in the arena on `base` (nullptr: it is not, e.g. broken down); `watcher`, if
  /// any, is told when a robot near it changes course, and comes within `clearance_m` of the
  /// others' footprints before its E-stop trips.
  void place(std::size_t i, const B12Base* base, ContactWatcher* watcher, double clearance_m = 0.0);
  [[nodiscard]] std::size_t size() const { return bodies_.size(); }
  [[nodiscard]] const RobotBody& body(std::size_t i) const { return bodies_[i]; }
  [[nodiscard]] bool present(std::size_t i) const { return bases_[i] != nullptr; }
  [[nodiscard]] const B12Base& base(std::size_t i) const { return *bases_[i]; }
  /// Whether a robot other than `i` is in the arena.
  [[nodiscard]] bool others_present(std::size_t i) const { return present_ > (present(i) ? 1U : 0U); }
  /// The map without the robots.
  [[nodiscard]] const WorldMap& map() const { return map_; }
  /// The map as robot `i` sees it at `now` within `seen`: the arena's, and every other robot
  /// that could lie in one of the sectors (in the order of their numbers).
  [[nodiscard]] const WorldMap& view(std::size_t i, SimTime now, std::span<const Sector> seen);
  /// Robot `j`'s motion from `now` on (its pose then, its velocities).
  [[nodiscard]] Motion motion_of(std::size_t j, SimTime now) const;
  /// The end of the epoch `now` lies in: a robot-robot contact later than it is looked for again then.
  [[nodiscard]] SimTime epoch_end(SimTime now) const;
  /// The robots robot `i` could touch, within its clearance, before epoch_end(now), in order.
  [[nodiscard]] const std::vector<std::size_t>& contact_candidates(std::size_t i, SimTime now);
  /// Robot `i` changed course at `now`: its zone is drawn again (tell_neighbours then wakes the
  /// watchers near the old zone or the new).
  void moved(std::size_t i, SimTime now);
  /// Tells, in the order of their numbers, every other watcher whose zone comes within its
  /// clearance of robot `i`'s zone before or after its last course change.
  void tell_neighbours(std::size_t i);
  /// An object of robot `i`'s view (nearest_object's index in `view(i, ...)`), numbered as the
  /// trace numbers it: a map object by its index in map(), another robot j as map()'s object
  /// count + j (group_object_name names both).
  [[nodiscard]] std::uint32_t trace_object(const WorldMap& view, std::size_t object) const;

private:
  struct Zone {
    Vec2 center = Vec2::Zero();
    double radius_m = 0.0;
  };
  /// Every zone drawn afresh when `now` has left the epoch they were drawn for.
  void refresh(SimTime now);
  void draw(std::size_t i, SimTime now);
  void erase(std::size_t i);
  /// The present robots other than `i` whose zone `meets` (a disc: centre, radius) may accept,
  /// looked for in the cells of the box [lo, hi]; sorted.
  template <class Meets>
  const std::vector<std::size_t>& near(std::size_t i, Vec2 lo, Vec2 hi, Meets&& meets);
  [[nodiscard]] std::int64_t cell(double x) const;

  const WorldMap& map_;
  ArenaDef def_;
  std::vector<RobotBody> bodies_;
  std::vector<const B12Base*> bases_;
  std::vector<ContactWatcher*> watchers_;
  std::vector<double> clearance_m_;
  std::size_t present_ = 0;
  std::vector<WorldMap> views_; ///< per robot: the map, then the robots appended by view()
  std::int64_t epoch_ = -1;     ///< the epoch the zones are drawn for
  std::vector<std::optional<Zone>> zones_;
  std::vector<std::optional<Zone>> left_; ///< the zone a course change replaced, until tell_neighbours
  std::vector<std::vector<std::uint64_t>> cells_of_;
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells_; ///< cell key -> robots whose zone's box covers it
  std::vector<std::uint64_t> stamp_;                                  ///< per robot: the look-up that last found it
  std::uint64_t lookup_ = 0;
  std::vector<std::size_t> found_;
  std::vector<std::size_t> told_; ///< tell_neighbours' watchers: found_ is reused as they solve
};

/// What Arena::trace_object's number names: object_name in `map`, or "robot <name>" of `robots`.
std::string group_object_name(const WorldMap& map, const std::vector<std::string>& robots, std::size_t object);

} // namespace dqlcs::devices
