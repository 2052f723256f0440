#include "dqlcs/devices/estop_monitor.hpp"

#include "dqlcs/devices/motion.hpp"

#include <algorithm>
#include <cmath>

namespace dqlcs::devices {

void EstopMonitor::on_motion_changed() {
  solve();
  if (arena_ != nullptr) arena_->moved(self_);
}

void EstopMonitor::power_off() {
  powered_ = false;
  ++generation_;
  if (arena_ != nullptr) arena_->moved(self_);
}

void EstopMonitor::solve() {
  ++generation_;
  if (contact_ || !powered_) return; // latched until the trial ends, or dead
  base_.advance_to(sched_.now());
  const Motion mine = base_.motion();
  std::optional<double> t = first_contact(map_, mine, radius_m_, def_.clearance_m);
  constexpr double kNever = 1e8; // seconds: beyond any trial (SimTime holds ~292 years)
  std::optional<double> look_again_s;
  if (arena_ != nullptr) {
    constexpr double kHorizon = 10.0; // s: robot-robot contact is searched this far ahead at a time
    for (std::size_t j = 0; j < arena_->size(); ++j) {
      if (j == self_ || !arena_->present(j)) continue;
      const PairContact c = pair_contact(mine, arena_->motion_of(j, sched_.now()),
                                         radius_m_ + arena_->body(j).radius_m + def_.clearance_m, kHorizon);
      if (c.contact && (!t || c.t_s < *t)) t = c.t_s;
      if (!c.contact && c.t_s <= kNever && (!look_again_s || c.t_s < *look_again_s)) look_again_s = c.t_s;
    }
  }
  // The first whole nanosecond at or after contact: the footprint is within the clearance then.
  const auto at = [](double s) { return SimTime::from_ns(static_cast<std::int64_t>(std::ceil(s * 1e9))); };
  if (t && *t <= kNever) {
    sched_.schedule_in(at(*t), *this, trip, generation_, Priority::interrupt);
  } else if (look_again_s) {
    sched_.schedule_in(std::max(at(*look_again_s), SimTime::from_ns(1)), *this, look_again, generation_,
                       Priority::interrupt);
  }
}

const WorldMap& EstopMonitor::seen() { return arena_ != nullptr ? arena_->view(self_, sched_.now()) : map_; }

void EstopMonitor::on_event(std::uint32_t kind, std::uint64_t generation) {
  if (generation != generation_) return; // the base changed course since this contact was solved
  if (kind == look_again) {
    solve();
    return;
  }
  base_.advance_to(sched_.now());
  const Pose& p = base_.pose();
  const WorldMap& map = seen();
  const std::size_t object = nearest_object(map, p.position, radius_m_);
  contact_ = EstopContact{object_name(map, object), nearest_point(map, object, p.position), p};
  trace_.record({.phase = Phase::estop,
                 .start = sched_.now(),
                 .end = sched_.now(),
                 .x_m = p.position.x(),
                 .y_m = p.position.y(),
                 .heading_rad = p.heading_rad,
                 .object = arena_ != nullptr ? arena_->trace_object(map, object) : static_cast<std::uint32_t>(object)});
  line_.estop_interrupt();
}

} // namespace dqlcs::devices
