#include "dqlcs/devices/estop_monitor.hpp"

#include "dqlcs/devices/motion.hpp"

#include <cmath>

namespace dqlcs::devices {

void EstopMonitor::on_motion_changed() {
  ++generation_;
  if (contact_) return; // latched until the trial ends
  base_.advance_to(sched_.now());
  const std::optional<double> t = first_contact(map_, base_.motion(), radius_m_, def_.clearance_m);
  constexpr double kNever = 1e8; // seconds: beyond any trial (SimTime holds ~292 years)
  if (!t || *t > kNever) return;
  // The first whole nanosecond at or after contact: the footprint is within the clearance then.
  const auto ns = static_cast<std::int64_t>(std::ceil(*t * 1e9));
  sched_.schedule_in(SimTime::from_ns(ns), *this, 0, generation_, Priority::interrupt);
}

void EstopMonitor::on_event(std::uint32_t, std::uint64_t generation) {
  if (generation != generation_) return; // the base changed course since this contact was solved
  base_.advance_to(sched_.now());
  const Pose& p = base_.pose();
  const std::size_t object = nearest_object(map_, p.position, radius_m_);
  contact_ = EstopContact{object_name(map_, object), nearest_point(map_, object, p.position), p};
  trace_.record({.phase = Phase::estop,
                 .start = sched_.now(),
                 .end = sched_.now(),
                 .x_m = p.position.x(),
                 .y_m = p.position.y(),
                 .heading_rad = p.heading_rad,
                 .object = static_cast<std::uint32_t>(object)});
  line_.estop_interrupt();
}

} // namespace dqlcs::devices
