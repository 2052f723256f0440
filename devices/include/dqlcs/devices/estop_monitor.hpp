#pragma once
// The remote emergency stop (§5.1.4): a watcher trips it when the robot is about to collide,
// and it raises the command computer's high-priority interrupt. It trips at the exact time the
// footprint comes within the clearance of an object: whenever the base's velocities change, the
// time of first contact is solved on the new path (motion.hpp) and one event is scheduled for
// it; an event made stale by a later change is recognised by its generation and ignored. In an
// arena of several robots (arena.hpp) it also watches the robots near it: their contact is
// solved when this robot or one of them changes course, and again when the arena's epoch ends.
// Every contact is solved from where the stretches of constant velocity began, so it comes out
// the same whenever, and however often, it is solved.
#include "dqlcs/core/scheduler.hpp"
#include "dqlcs/devices/arena.hpp"
#include "dqlcs/devices/b12_base.hpp"
#include "dqlcs/devices/base_link.hpp"
#include "dqlcs/devices/geometry.hpp"
#include "dqlcs/devices/trace.hpp"

#include <optional>
#include <string>

namespace dqlcs::devices {

struct EstopDef {
  double clearance_m = 0.05; ///< fires when the footprint comes this close to an object (ours)
};

/// What an E-stop came close to, and where (§5.1.4): why a trial ended.
struct EstopContact {
  std::string object;        ///< "wall north", "obstacle post", "beacon goal" (geometry.hpp object_name)
  Vec2 point = Vec2::Zero(); ///< the object's point nearest the robot when it tripped
  Pose robot;                ///< the robot then
};

/// The interrupt line the E-stop raises (the command computer's, §5.1.4).
class EstopInterrupt {
public:
  virtual void estop_interrupt() = 0;

protected:
  ~EstopInterrupt() = default;
};

class EstopMonitor final : public EventHandler, public MotionListener, public ContactWatcher {
public:
  EstopMonitor(Scheduler& sched, const WorldMap& map, double radius_m, const EstopDef& def, B12Base& base,
               EstopInterrupt& line, Tracer trace)
      : sched_(sched), map_(map), radius_m_(radius_m), def_(def), base_(base), line_(line), trace_(trace) {}
  /// Starts watching at now() (the base standing where the trial starts it).
  void arm() { on_motion_changed(); }
  /// Robot `self` of `arena`: it watches the other robots too, and tells them when it moves.
  void join(Arena& arena, std::size_t self) {
    arena_ = &arena;
    self_ = self;
  }
  void on_motion_changed() override;
  void on_neighbour_moved() override { solve(); }
  void on_event(std::uint32_t kind, std::uint64_t arg) override;
  /// The robot broke down: it watches no more (its pending contacts are stale), and tells the
  /// other robots that it has stopped.
  void power_off();
  /// Where it tripped, once it has.
  [[nodiscard]] const std::optional<EstopContact>& contact() const { return contact_; }

private:
  enum Event : std::uint32_t { trip = 0, look_again = 1 };
  /// Solves the first contact on the current paths and schedules it (or a look again).
  void solve();
  /// What the robot sees at now(): the map, and the other robots in an arena.
  [[nodiscard]] const WorldMap& seen();

  Scheduler& sched_;
  const WorldMap& map_;
  Arena* arena_ = nullptr;
  std::size_t self_ = 0;
  double radius_m_;
  const EstopDef& def_;
  B12Base& base_;
  std::uint64_t generation_ = 0; ///< of the latest solved contact; older events are stale
  std::optional<EstopContact> contact_;
  bool powered_ = true;
  EstopInterrupt& line_;
  Tracer trace_;
};

} // namespace dqlcs::devices
