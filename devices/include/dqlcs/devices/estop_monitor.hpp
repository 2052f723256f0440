#pragma once
// The remote emergency stop (§5.1.4): a watcher trips it when the robot is about to collide,
// and it raises the command computer's high-priority interrupt.
#include "dqlcs/core/scheduler.hpp"
#include "dqlcs/devices/b12_base.hpp"
#include "dqlcs/devices/geometry.hpp"
#include "dqlcs/devices/trace.hpp"

namespace dqlcs::devices {

struct EstopDef {
  double clearance_m = 0.05;            ///< fires when the footprint comes this close to an object
  SimTime poll = SimTime::from_ms(20);  ///< how often the operator/monitor checks (ours)
};

/// The interrupt line the E-stop raises (the command computer's, §5.1.4).
class EstopInterrupt {
public:
  virtual void estop_interrupt() = 0;

protected:
  ~EstopInterrupt() = default;
};

class EstopMonitor final : public EventHandler {
public:
  EstopMonitor(Scheduler& sched, const WorldMap& map, double radius_m, const EstopDef& def, B12Base& base,
               EstopInterrupt& line, Tracer trace)
      : sched_(sched), map_(map), radius_m_(radius_m), def_(def), base_(base), line_(line), trace_(trace) {}
  /// Starts watching at now().
  void arm() { sched_.schedule_in(SimTime{}, *this, 0, 0, Priority::interrupt); }
  void on_event(std::uint32_t kind, std::uint64_t arg) override;

private:
  Scheduler& sched_;
  const WorldMap& map_;
  double radius_m_;
  const EstopDef& def_;
  B12Base& base_; ///< advanced to each check
  EstopInterrupt& line_;
  Tracer trace_;
};

} // namespace dqlcs::devices
